#include "tools/svg_plot.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

namespace certigeo::cli {

namespace {

constexpr double kWidth = 800, kHeight = 500;
constexpr double kLeft = 70, kRight = 190, kTop = 40, kBottom = 60;  // margins (legend right)
const char* const kColours[] = {"#1f77b4", "#d62728", "#2ca02c", "#ff7f0e",
                                "#9467bd", "#8c564b", "#e377c2", "#17becf"};

std::string Escape(const std::string& s) {
  std::string out;
  for (const char c : s) {
    if (c == '<') out += "&lt;";
    else if (c == '>') out += "&gt;";
    else if (c == '&') out += "&amp;";
    else out += c;
  }
  return out;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void Add(double v) { lo = std::min(lo, v); hi = std::max(hi, v); }
  void Finish() {
    if (!std::isfinite(lo)) { lo = 0; hi = 1; }
    if (hi - lo < 1e-12 * std::max(1.0, std::abs(hi))) { lo -= 0.5; hi += 0.5; }
  }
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

std::string Num(double v) {
  std::ostringstream o;
  o.precision(4);
  o << v;
  return o.str();
}

}  // namespace

std::string RenderLinePlotSvg(const PlotSpec& spec) {
  auto yv = [&](double y) { return spec.y_log ? std::log10(y) : y; };
  auto usable = [&](double x, double y) {
    return std::isfinite(x) && std::isfinite(y) && (!spec.y_log || y > 0);
  };
  Range rx, ry;
  for (const PlotSeries& s : spec.series) {
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      rx.Add(s.x[i]);
      ry.Add(yv(s.y[i]));
    }
  }
  rx.Finish();
  ry.Finish();
  const double pw = kWidth - kLeft - kRight, ph = kHeight - kTop - kBottom;
  auto px = [&](double x) { return kLeft + (x - rx.lo) / (rx.hi - rx.lo) * pw; };
  auto py = [&](double y) { return kTop + ph - (y - ry.lo) / (ry.hi - ry.lo) * ph; };

  std::ostringstream o;
  o << "<svg xmlns=\"http://www.w3.org/2000/svg\" width=\"" << kWidth << "\" height=\"" << kHeight
    << "\" font-family=\"sans-serif\" font-size=\"12\">\n"
    << "<rect width=\"100%\" height=\"100%\" fill=\"white\"/>\n"
    << "<text x=\"" << kWidth / 2 << "\" y=\"22\" text-anchor=\"middle\" font-size=\"15\">"
    << Escape(spec.title) << "</text>\n"
    << "<rect x=\"" << kLeft << "\" y=\"" << kTop << "\" width=\"" << pw << "\" height=\"" << ph
    << "\" fill=\"none\" stroke=\"black\"/>\n";
  const double sx = TickStep(rx.hi - rx.lo, 8), sy = TickStep(ry.hi - ry.lo, 6);
  for (double t = std::ceil(rx.lo / sx) * sx; t <= rx.hi + 1e-9 * sx; t += sx) {
    o << "<line x1=\"" << px(t) << "\" y1=\"" << kTop + ph << "\" x2=\"" << px(t) << "\" y2=\""
      << kTop + ph + 5 << "\" stroke=\"black\"/><text x=\"" << px(t) << "\" y=\"" << kTop + ph + 18
      << "\" text-anchor=\"middle\">" << Num(t) << "</text>\n";
  }
  for (double t = std::ceil(ry.lo / sy) * sy; t <= ry.hi + 1e-9 * sy; t += sy) {
    o << "<line x1=\"" << kLeft - 5 << "\" y1=\"" << py(t) << "\" x2=\"" << kLeft + pw << "\" y2=\""
      << py(t) << "\" stroke=\"#ddd\"/><text x=\"" << kLeft - 8 << "\" y=\"" << py(t) + 4
      << "\" text-anchor=\"end\">" << (spec.y_log ? Num(std::pow(10.0, t)) : Num(t))
      << "</text>\n";
  }
  o << "<text x=\"" << kLeft + pw / 2 << "\" y=\"" << kHeight - 15 << "\" text-anchor=\"middle\">"
    << Escape(spec.x_label) << "</text>\n"
    << "<text transform=\"translate(18," << kTop + ph / 2
    << ") rotate(-90)\" text-anchor=\"middle\">" << Escape(spec.y_label) << "</text>\n";
  for (size_t k = 0; k < spec.series.size(); ++k) {
    const PlotSeries& s = spec.series[k];
    const char* colour = kColours[k % (sizeof(kColours) / sizeof(kColours[0]))];
    std::ostringstream path;
    for (size_t i = 0; i < std::min(s.x.size(), s.y.size()); ++i) {
      if (!usable(s.x[i], s.y[i])) continue;
      const double X = px(s.x[i]), Y = py(yv(s.y[i]));
      path << (path.tellp() == 0 ? "M" : " L") << X << " " << Y;
      o << "<circle cx=\"" << X << "\" cy=\"" << Y << "\" r=\"3\" fill=\"" << colour << "\"/>\n";
    }
    if (path.tellp() > 0) {
      o << "<path d=\"" << path.str() << "\" fill=\"none\" stroke=\"" << colour
        << "\" stroke-width=\"2\"/>\n";
    }
    const double ly = kTop + 10 + 20.0 * static_cast<double>(k);
    o << "<line x1=\"" << kWidth - kRight + 15 << "\" y1=\"" << ly << "\" x2=\""
      << kWidth - kRight + 40 << "\" y2=\"" << ly << "\" stroke=\"" << colour
      << "\" stroke-width=\"2\"/><text x=\"" << kWidth - kRight + 45 << "\" y=\"" << ly + 4
      << "\">" << Escape(s.label) << "</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

bool WriteLinePlotSvg(const PlotSpec& spec, const std::string& path, std::string* why) {
  std::ofstream out(path);
  if (!out) {
    if (why) *why = "cannot open " + path + " for writing";
    return false;
  }
  out << RenderLinePlotSvg(spec);
  if (!out) {
    if (why) *why = "write to " + path + " failed";
    return false;
  }
  return true;
}

}  // namespace certigeo::cli
