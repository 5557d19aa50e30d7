#include "tools/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numeric>
#include <sstream>

namespace certigeo::cli {

namespace {

constexpr double kWidth = 800, kHeight = 500;
constexpr double kLeft = 70, kRight = 200, kTop = 40, kBottom = 60;  // margins (legend right)
constexpr double kMarkerSize = 3.5;
constexpr double kPad = 0.03;  // fraction of the data span added on each side
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};
constexpr std::size_t kNumColours = sizeof(kColours) / sizeof(kColours[0]);

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) {
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  // Empty -> [0, 1]; a single value -> a unit-wide (or 10%-wide) interval around it; then pad.
  void Finish() {
    if (!std::isfinite(lo) || !std::isfinite(hi)) {
      lo = 0;
      hi = 1;
    }
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) {
      const double half = std::max(0.5, 0.05 * std::abs(hi));
      lo -= half;
      hi += half;
    }
    const double pad = kPad * (hi - lo);
    lo -= pad;
    hi += pad;
  }
  double span() const { return hi - lo; }
};

// "Nice" tick step (1, 2 or 5 times a power of ten) giving about `target` ticks.
double TickStep(double span, int target) {
  const double raw = span / target;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (const double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10 * p;
}

std::string Num(double v, int precision = 4) {
  std::ostringstream o;
  o.precision(precision);
  o << v + 0.0;  // + 0.0 turns -0 into 0
  return o.str();
}

/// Tick positions in axis space (log10 of the value on a log axis) within [lo, hi].
std::vector<double> Ticks(double lo, double hi, bool log_axis) {
  std::vector<double> t;
  if (log_axis) {
    const int d0 = static_cast<int>(std::floor(lo)), d1 = static_cast<int>(std::ceil(hi));
    auto collect = [&](std::initializer_list<double> mantissas) {
      t.clear();
      for (int d = d0; d <= d1; ++d)
        for (const double m : mantissas) {
          const double v = std::log10(m) + d;
          if (v >= lo - 1e-12 && v <= hi + 1e-12) t.push_back(v);
        }
    };
    collect({1.0});
    if (t.size() < 3) collect({1.0, 2.0, 5.0});
    if (t.size() < 3) collect({1, 2, 3, 4, 5, 6, 7, 8, 9});
    return t;
  }
  const double step = TickStep(hi - lo, 8);
  const auto k0 = static_cast<long long>(std::ceil(lo / step - 1e-9));
  const auto k1 = static_cast<long long>(std::floor(hi / step + 1e-9));
  for (long long k = k0; k <= k1 && t.size() < 100; ++k) t.push_back(static_cast<double>(k) * step);
  return t;
}

// One marker element; with a non-empty `tooltip` it gets a <title> child (shown on hover).
std::string MarkerSvg(Marker m, double x, double y, const std::string& colour, bool filled,
                      const char* cls, const std::string& tooltip = "") {
  std::ostringstream o;
  std::string end = "/>";
  if (!tooltip.empty()) {
    end = "><title>";
    end += tooltip;
    end += "</title>";
  }
  const double r = kMarkerSize;
  std::string paint = filled ? "fill=\"" : "fill=\"white\" stroke=\"";
  paint += colour;
  paint += filled ? "\"" : "\" stroke-width=\"1.5\"";
  const std::string klass = cls[0] ? std::string(" class=\"") + cls + "\"" : std::string();
  switch (m) {
    case Marker::Circle:
      o << "<circle" << klass << " cx=\"" << x << "\" cy=\"" << y << "\" r=\"" << r << "\" "
        << paint << end << (tooltip.empty() ? "" : "</circle>");
      break;
    case Marker::Square:
      o << "<rect" << klass << " x=\"" << x - r << "\" y=\"" << y - r << "\" width=\"" << 2 * r
        << "\" height=\"" << 2 * r << "\" " << paint << end << (tooltip.empty() ? "" : "</rect>");
      break;
    case Marker::Triangle:
      o << "<polygon" << klass << " points=\"" << x << "," << y - 1.2 * r << " " << x + 1.1 * r
        << "," << y + 0.8 * r << " " << x - 1.1 * r << "," << y + 0.8 * r << "\" " << paint << end
        << (tooltip.empty() ? "" : "</polygon>");
      break;
    case Marker::Diamond:
      o << "<polygon" << klass << " points=\"" << x << "," << y - 1.3 * r << " " << x + 1.3 * r
        << "," << y << " " << x << "," << y + 1.3 * r << " " << x - 1.3 * r << "," << y << "\" "
        << paint << end << (tooltip.empty() ? "" : "</polygon>");
      break;
    case Marker::Cross:
      o << "<path" << klass << " d=\"M" << x - r << " " << y - r << " L" << x + r << " " << y + r
        << " M" << x - r << " " << y + r << " L" << x + r << " " << y - r << "\" stroke=\""
        << colour << "\" stroke-width=\"2\" fill=\"none\"" << end
        << (tooltip.empty() ? "" : "</path>");
      break;
    case Marker::None:
      break;
  }
  return o.str();
}

}  // namespace

std::string XmlEscape(const std::string& s) {
  std::string out;
  out.reserve(s.size());
  for (const char c : s) {
    switch (c) {
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '&': out += "&amp;"; break;
      case '"': out += "&quot;"; break;
      case '\'': out += "&apos;"; break;
      default: out += c;
    }
  }
  return out;
}

std::string RenderLinePlotSvg(const PlotSpec& spec) {
  auto xv = [&](double x) { return spec.x_log ? std::log10(x) : x; };
  auto yv = [&](double y) { return spec.y_log ? std::log10(y) : y; };
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!spec.x_log || x > 0) && (!spec.y_log || y > 0);
  };
  Range rx, ry;
  for (const PlotSeries& s : spec.series) {
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      rx.Add(xv(s.x[i]));
      ry.Add(yv(s.y[i]));
    }
  }
  auto segment_ok = [&](const PlotSegments& g, std::size_t i) {
    return usable(g.x0[i], g.y0[i]) && usable(g.x1[i], g.y1[i]);
  };
  auto segment_count = [](const PlotSegments& g) {
    return std::min({g.x0.size(), g.y0.size(), g.x1.size(), g.y1.size()});
  };
  for (const PlotSegments& g : spec.segments) {
    for (std::size_t i = 0; i < segment_count(g); ++i) {
      if (!segment_ok(g, i)) continue;
      rx.Add(xv(g.x0[i]));
      rx.Add(xv(g.x1[i]));
      ry.Add(yv(g.y0[i]));
      ry.Add(yv(g.y1[i]));
    }
  }
  for (const std::optional<double>& b : {spec.y_min, spec.y_max}) {
    if (b && std::isfinite(*b) && (!spec.y_log || *b > 0)) ry.Add(yv(*b));
  }
  rx.Finish();
  ry.Finish();
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  if (spec.equal_aspect) {
    // Widen the tighter axis around its centre so both have the same units per pixel.
    const double u = std::max(rx.span() / pw, ry.span() / ph);
    const double cx = 0.5 * (rx.lo + rx.hi), cy = 0.5 * (ry.lo + ry.hi);
    rx.lo = cx - 0.5 * u * pw;
    rx.hi = cx + 0.5 * u * pw;
    ry.lo = cy - 0.5 * u * ph;
    ry.hi = cy + 0.5 * u * ph;
  }
  auto px = [&](double x) { return kLeft + (x - rx.lo) / rx.span() * pw; };
  auto py = [&](double y) { return kTop + ph - (y - ry.lo) / ry.span() * ph; };
  auto colour_of = [&](const PlotSeries& s, std::size_t k) {
    return s.colour.empty() ? std::string(kColours[k % kNumColours]) : s.colour;
  };

  std::ostringstream o;
  o << "<?xml version=\"1.0\" encoding=\"UTF-8\"?>\n"
    << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
    << "\" viewBox=\"0 0 " << kWidth << " " << kHeight
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kWidth / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << XmlEscape(spec.title) << "</text>\n";
  // Ticks and grid lines.
  for (const double t : Ticks(rx.lo, rx.hi, spec.x_log)) {
    o << "<line x1=\"" << px(t) << "\" y1=\"" << kTop << "\" x2=\"" << px(t) << "\" y2=\""
      << kTop + ph + 5 << "\" stroke=\"#eee\"/><line x1=\"" << px(t) << "\" y1=\"" << kTop + ph
      << "\" x2=\"" << px(t) << "\" y2=\"" << kTop + ph + 5 << "\" stroke=\"black\"/><text x=\""
      << px(t) << "\" y=\"" << kTop + ph + 18 << "\" text-anchor=\"middle\">"
      << (spec.x_log ? Num(std::pow(10.0, t)) : Num(t)) << "</text>\n";
  }
  for (const double t : Ticks(ry.lo, ry.hi, spec.y_log)) {
    o << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << py(t) << "\" x2=\"" << kLeft + pw
      << "\" y2=\"" << py(t) << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 8 << "\" y=\""
      << py(t) + 4 << "\" text-anchor=\"end\">" << (spec.y_log ? Num(std::pow(10.0, t)) : Num(t))
      << "</text>\n";
  }
  o << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n"
    << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kHeight - 15 << "\" text-anchor=\"middle\">"
    << XmlEscape(spec.x_label) << "</text>\n"
    << "<text transform=\"translate(18," << kTop + ph / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << XmlEscape(spec.y_label) << "</text>\n";

  for (const PlotSegments& g : spec.segments) {
    o << "<g class=\"segments\" data-label=\"" << XmlEscape(g.label) << "\" stroke=\""
      << XmlEscape(g.colour) << "\" stroke-width=\"1.2\""
      << (g.dashed ? " stroke-dasharray=\"4 3\"" : "") << ">\n";
    for (std::size_t i = 0; i < segment_count(g); ++i) {
      if (!segment_ok(g, i)) continue;
      o << "<line class=\"segment\" x1=\"" << px(xv(g.x0[i])) << "\" y1=\"" << py(yv(g.y0[i]))
        << "\" x2=\"" << px(xv(g.x1[i])) << "\" y2=\"" << py(yv(g.y1[i])) << "\"/>\n";
    }
    o << "</g>\n";
  }
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    const std::string colour = XmlEscape(colour_of(s, k));
    std::ostringstream path, marks;
    for (std::size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      const double X = px(xv(s.x[i])), Y = py(yv(s.y[i]));
      path << (path.tellp() == 0 ? "M" : " L") << X << " " << Y;
      if (s.marker != Marker::None) {
        const std::string tip = XmlEscape(s.label) + (s.label.empty() ? "" : ": ") + "x=" +
                                Num(s.x[i], 7) + ", y=" + Num(s.y[i], 7);
        marks << MarkerSvg(s.marker, X, Y, colour, s.filled, "point", tip) << "\n";
      }
    }
    o << "<g class=\"series\" data-label=\"" << XmlEscape(s.label) << "\">\n";
    if (s.line && path.tellp() > 0) {
      o << "<path class=\"line\" d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << colour
        << "\" stroke-width=\"2\"" << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>\n";
    }
    o << marks.str() << "</g>\n";
  }

  // Legend: segment sets first (they are drawn underneath), then the series.
  o << "<g class=\"legend\">\n";
  double ly = kTop + 10;
  const double lx0 = kWidth - kRight + 12, lx1 = lx0 + 26;
  for (const PlotSegments& g : spec.segments) {
    if (g.label.empty()) continue;
    o << "<line x1=\"" << lx0 << "\" y1=\"" << ly << "\" x2=\"" << lx1 << "\" y2=\"" << ly
      << "\" stroke=\"" << XmlEscape(g.colour) << "\" stroke-width=\"1.2\""
      << (g.dashed ? " stroke-dasharray=\"4 3\"" : "") << "/><text x=\"" << lx1 + 5 << "\" y=\""
      << ly + 4 << "\">" << XmlEscape(g.label) << "</text>\n";
    ly += 18;
  }
  for (std::size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    if (s.label.empty()) continue;
    const std::string colour = XmlEscape(colour_of(s, k));
    if (s.line) {
      o << "<line x1=\"" << lx0 << "\" y1=\"" << ly << "\" x2=\"" << lx1 << "\" y2=\"" << ly
        << "\" stroke=\"" << colour << "\" stroke-width=\"2\""
        << (s.dashed ? " stroke-dasharray=\"6 4\"" : "") << "/>";
    }
    o << MarkerSvg(s.marker, 0.5 * (lx0 + lx1), ly, colour, s.filled, "") << "<text x=\""
      << lx1 + 5 << "\" y=\"" << ly + 4 << "\">" << XmlEscape(s.label) << "</text>\n";
    ly += 18;
  }
  o << "</g>\n</svg>\n";
  return o.str();
}

bool WriteLinePlotSvg(const PlotSpec& spec, const std::string& path, std::string* why) {
  std::ofstream out(path);
  if (!out) {
    if (why) *why = "cannot open " + path + " for writing";
    return false;
  }
  out << RenderLinePlotSvg(spec);
  out.flush();
  if (!out) {
    if (why) *why = "write to " + path + " failed";
    return false;
  }
  return true;
}

PlotSeries& SeriesNamed(PlotSpec* spec, const std::string& label) {
  for (PlotSeries& s : spec->series)
    if (s.label == label) return s;
  spec->series.emplace_back();
  spec->series.back().label = label;
  return spec->series.back();
}

void SortPointsByX(PlotSpec* spec) {
  for (PlotSeries& s : spec->series) {
    const std::size_t n = std::min(s.x.size(), s.y.size());
    std::vector<std::size_t> order(n);
    std::iota(order.begin(), order.end(), std::size_t{0});
    // NaN sorts last (a plain < on NaN is not a strict weak order).
    auto key = [&](std::size_t i) {
      return std::isnan(s.x[i]) ? std::numeric_limits<double>::infinity() : s.x[i];
    };
    std::stable_sort(order.begin(), order.end(),
                     [&](std::size_t a, std::size_t b) { return key(a) < key(b); });
    std::vector<double> x(n), y(n);
    for (std::size_t i = 0; i < n; ++i) {
      x[i] = s.x[order[i]];
      y[i] = s.y[order[i]];
    }
    s.x = std::move(x);
    s.y = std::move(y);
  }
}

}  // namespace certigeo::cli
