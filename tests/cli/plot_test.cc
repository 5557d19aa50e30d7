// SVG plots: unit tests of tools/svg_plot and the --plot outputs of the real binary (bench
// triangulation --sweep, bench similarity / absolute-pose / relative-pose, register-gps top
// view).  Every SVG is checked to be well-formed XML with the expected series and point counts.
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.h"
#include "tools/svg_plot.h"  // compiled into this test (tests/CMakeLists.txt)

namespace {

namespace fs = std::filesystem;
using certigeo::cli::Marker;
using certigeo::cli::PlotSegments;
using certigeo::cli::PlotSeries;
using certigeo::cli::PlotSpec;
using certigeo::testing::CliOut;
using certigeo::testing::RunCli;

// ---- A small well-formedness checker (elements, attributes, entities, one root) -------------

bool TextOk(const std::string& d, std::size_t a, std::size_t b) {
  for (std::size_t k = a; k < b; ++k) {
    if (d[k] == '<') return false;
    if (d[k] != '&') continue;
    const std::size_t e = d.find(';', k);
    if (e == std::string::npos || e >= b) return false;
    const std::string ent = d.substr(k + 1, e - k - 1);
    bool ok = ent == "lt" || ent == "gt" || ent == "amp" || ent == "quot" || ent == "apos";
    if (!ok && ent.size() > 1 && ent[0] == '#') {
      ok = true;
      for (std::size_t c = 1; c < ent.size(); ++c) ok = ok && std::isdigit(static_cast<unsigned char>(ent[c]));
    }
    if (!ok) return false;
    k = e;
  }
  return true;
}

bool NameChar(char c) {
  return std::isalnum(static_cast<unsigned char>(c)) || c == '-' || c == '_' || c == ':' || c == '.';
}

/// True when `d` is well-formed XML with a single <svg> root; else false with the reason.
bool WellFormedSvg(const std::string& d, std::string* why) {
  std::vector<std::string> stack;
  int roots = 0;
  std::size_t i = 0;
  auto fail = [&](const std::string& m) {
    *why = m + " at offset " + std::to_string(i);
    return false;
  };
  while (i < d.size()) {
    if (d[i] != '<') {
      std::size_t j = d.find('<', i);
      if (j == std::string::npos) j = d.size();
      if (!TextOk(d, i, j)) return fail("bad character data");
      if (stack.empty())
        for (std::size_t k = i; k < j; ++k)
          if (!std::isspace(static_cast<unsigned char>(d[k]))) return fail("text outside the root");
      i = j;
      continue;
    }
    if (d.compare(i, 5, "<?xml") == 0) {
      if (i != 0) return fail("XML declaration not at the start");
      const std::size_t e = d.find("?>", i);
      if (e == std::string::npos) return fail("unterminated declaration");
      i = e + 2;
      continue;
    }
    if (d.compare(i, 4, "<!--") == 0) {
      const std::size_t e = d.find("-->", i);
      if (e == std::string::npos) return fail("unterminated comment");
      i = e + 3;
      continue;
    }
    if (i + 1 < d.size() && d[i + 1] == '/') {
      const std::size_t e = d.find('>', i);
      if (e == std::string::npos) return fail("unterminated end tag");
      const std::string name = d.substr(i + 2, e - i - 2);
      if (stack.empty() || stack.back() != name) return fail("mismatched </" + name + ">");
      stack.pop_back();
      i = e + 1;
      continue;
    }
    std::size_t j = i + 1;
    while (j < d.size() && NameChar(d[j])) ++j;
    const std::string name = d.substr(i + 1, j - i - 1);
    if (name.empty()) return fail("empty element name");
    std::set<std::string> attributes;
    bool self_closing = false;
    for (;;) {
      const std::size_t before = j;
      while (j < d.size() && std::isspace(static_cast<unsigned char>(d[j]))) ++j;
      if (j >= d.size()) return fail("unterminated start tag");
      if (d.compare(j, 2, "/>") == 0) {
        self_closing = true;
        j += 2;
        break;
      }
      if (d[j] == '>') {
        ++j;
        break;
      }
      if (j == before) return fail("no space before an attribute of <" + name + ">");
      const std::size_t a = j;
      while (j < d.size() && NameChar(d[j])) ++j;
      const std::string attribute = d.substr(a, j - a);
      if (attribute.empty() || j + 1 >= d.size() || d[j] != '=' || d[j + 1] != '"')
        return fail("malformed attribute in <" + name + ">");
      const std::size_t e = d.find('"', j + 2);
      if (e == std::string::npos || !TextOk(d, j + 2, e)) return fail("bad value of " + attribute);
      if (!attributes.insert(attribute).second) return fail("duplicate attribute " + attribute);
      j = e + 1;
    }
    if (stack.empty()) {
      ++roots;
      if (roots > 1 || name != "svg") return fail("root must be one <svg>");
    }
    if (!self_closing) stack.push_back(name);
    i = j;
  }
  if (!stack.empty()) return fail("unclosed <" + stack.back() + ">");
  if (roots != 1) return fail("no root element");
  return true;
}

// ---- Reading the document structure svg_plot.h promises ---------------------------------------

struct SeriesInfo {
  std::string label;
  int points = 0, lines = 0;
  std::vector<std::pair<double, double>> values;  // from the point tooltips "label: x=.., y=.."
};

std::string Unescape(std::string s) {
  for (const auto& [ent, c] : std::vector<std::pair<std::string, std::string>>{
           {"&lt;", "<"}, {"&gt;", ">"}, {"&quot;", "\""}, {"&apos;", "'"}, {"&amp;", "&"}}) {
    for (std::size_t p; (p = s.find(ent)) != std::string::npos;) s.replace(p, ent.size(), c);
  }
  return s;
}

int Count(const std::string& s, const std::string& what) {
  int n = 0;
  for (std::size_t p = s.find(what); p != std::string::npos; p = s.find(what, p + what.size())) ++n;
  return n;
}

/// The <g class="<cls>" data-label="..."> groups (they never nest) in document order.
std::vector<std::pair<std::string, std::string>> Groups(const std::string& svg, const std::string& cls) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string open = "<g class=\"" + cls + "\" data-label=\"";
  for (std::size_t p = svg.find(open); p != std::string::npos; p = svg.find(open, p + 1)) {
    const std::size_t q = svg.find('"', p + open.size());
    const std::size_t end = svg.find("</g>", q);
    out.push_back({Unescape(svg.substr(p + open.size(), q - p - open.size())), svg.substr(q, end - q)});
  }
  return out;
}

std::vector<SeriesInfo> Series(const std::string& svg) {
  std::vector<SeriesInfo> out;
  const std::regex tip("<title>([^<]*)</title>");
  for (const auto& [label, body] : Groups(svg, "series")) {
    SeriesInfo s;
    s.label = label;
    s.points = Count(body, "class=\"point\"");
    s.lines = Count(body, "class=\"line\"");
    for (auto it = std::sregex_iterator(body.begin(), body.end(), tip); it != std::sregex_iterator(); ++it) {
      const std::string t = Unescape((*it)[1].str());
      const std::size_t at = t.rfind("x=");
      double x = NAN, y = NAN;
      if (at != std::string::npos && std::sscanf(t.c_str() + at, "x=%lf, y=%lf", &x, &y) == 2)
        s.values.push_back({x, y});
    }
    out.push_back(s);
  }
  return out;
}

std::map<std::string, SeriesInfo> ByLabel(const std::vector<SeriesInfo>& v) {
  std::map<std::string, SeriesInfo> m;
  for (const SeriesInfo& s : v) m[s.label] = s;
  return m;
}

std::string ReadFile(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

/// Well-formed, no NaN/inf coordinate, and returns the series.
std::vector<SeriesInfo> CheckSvgFile(const fs::path& p) {
  EXPECT_TRUE(fs::exists(p)) << p;
  const std::string svg = ReadFile(p);
  std::string why;
  EXPECT_TRUE(WellFormedSvg(svg, &why)) << p << ": " << why;
  EXPECT_FALSE(std::regex_search(svg, std::regex("=\"[^\"]*(nan|inf)", std::regex::icase))) << p;
  return Series(svg);
}

fs::path Tmp(const std::string& name) {
  return fs::temp_directory_path() / ("certigeo_plot_test_" + name);
}

// ---- svg_plot unit tests ----------------------------------------------------------------------

TEST(SvgPlot, TheCheckerRejectsBrokenDocuments) {
  std::string why;
  EXPECT_TRUE(WellFormedSvg("<svg a=\"1\"><g><text>x &amp; y</text></g></svg>", &why)) << why;
  EXPECT_FALSE(WellFormedSvg("<svg><g></svg>", &why));
  EXPECT_FALSE(WellFormedSvg("<svg><text>a < b</text></svg>", &why));
  EXPECT_FALSE(WellFormedSvg("<svg><text>a & b</text></svg>", &why));
  EXPECT_FALSE(WellFormedSvg("<svg a=\"1\" a=\"2\"/>", &why));
  EXPECT_FALSE(WellFormedSvg("<svg/><svg/>", &why));
  EXPECT_FALSE(WellFormedSvg("<svg x=\"a\"b=\"c\"/>", &why));
}

TEST(SvgPlot, EscapesTextAndSkipsUnusablePoints) {
  PlotSpec spec;
  spec.title = "a <b> & \"c\" 'd'";
  spec.x_label = "x & y";
  spec.y_label = "<y>";
  PlotSeries s;
  s.label = "R&D <1>";
  s.x = {0, 1, 2, NAN, 4, 5};
  s.y = {1, INFINITY, 3, 4, -5, 6};
  spec.series.push_back(s);
  spec.series.push_back({});  // empty, unlabelled
  const std::string svg = certigeo::cli::RenderLinePlotSvg(spec);
  std::string why;
  ASSERT_TRUE(WellFormedSvg(svg, &why)) << why;
  EXPECT_NE(svg.find("a &lt;b&gt; &amp; &quot;c&quot; &apos;d&apos;"), std::string::npos);
  EXPECT_EQ(svg.find("R&D"), std::string::npos);
  const auto series = Series(svg);
  ASSERT_EQ(series.size(), 2u);
  EXPECT_EQ(series[0].label, "R&D <1>");
  EXPECT_EQ(series[0].points, 4);  // the inf and NaN points are skipped; -5 is fine on a linear axis
  EXPECT_EQ(series[0].lines, 1);
  EXPECT_EQ(series[1].points, 0);
  EXPECT_EQ(series[1].lines, 0);
  EXPECT_FALSE(std::regex_search(svg, std::regex("=\"[^\"]*(nan|inf)", std::regex::icase)));

  spec.y_log = true;  // now -5 is skipped as well
  EXPECT_EQ(Series(certigeo::cli::RenderLinePlotSvg(spec))[0].points, 3);
}

TEST(SvgPlot, EmptyPlotIsStillAValidDocument) {
  std::string why;
  EXPECT_TRUE(WellFormedSvg(certigeo::cli::RenderLinePlotSvg(PlotSpec{}), &why)) << why;
}

TEST(SvgPlot, LogAxisTicksAtDecades) {
  PlotSpec spec;
  spec.y_log = true;
  spec.series.push_back({"t", {1, 2, 3}, {0.001, 0.1, 10}});
  const std::string svg = certigeo::cli::RenderLinePlotSvg(spec);
  for (const char* tick : {">0.001<", ">0.01<", ">0.1<", ">1<", ">10<"})
    EXPECT_NE(svg.find(tick), std::string::npos) << tick;
  EXPECT_EQ(svg.find(">0.05<"), std::string::npos);  // decades only over four decades
}

TEST(SvgPlot, ScatterMarkersSegmentsAndEqualAspect) {
  PlotSpec spec;
  spec.equal_aspect = true;
  PlotSeries a;
  a.label = "a";
  a.line = false;
  a.x = {0, 100};
  a.y = {0, 10};
  for (Marker m : {Marker::Circle, Marker::Square, Marker::Triangle, Marker::Diamond, Marker::Cross}) {
    a.marker = m;
    a.filled = m != Marker::Square;
    spec.series.push_back(a);
  }
  PlotSegments g;
  g.label = "seg";
  g.x0 = {0, 0, NAN};
  g.y0 = {0, 0, 0};
  g.x1 = {100, 50, 1};
  g.y1 = {10, 5, 1};
  spec.segments.push_back(g);
  const std::string svg = certigeo::cli::RenderLinePlotSvg(spec);
  std::string why;
  ASSERT_TRUE(WellFormedSvg(svg, &why)) << why;
  for (const SeriesInfo& s : Series(svg)) {
    EXPECT_EQ(s.points, 2);
    EXPECT_EQ(s.lines, 0);
  }
  const auto groups = Groups(svg, "segments");
  ASSERT_EQ(groups.size(), 1u);
  EXPECT_EQ(Count(groups[0].second, "class=\"segment\""), 2);  // the NaN one is skipped
  // Equal aspect: the first segment (100 x 10 data units) spans pixels in the same ratio.
  std::smatch m;
  ASSERT_TRUE(std::regex_search(groups[0].second, m,
                                std::regex("x1=\"([-0-9.e]+)\" y1=\"([-0-9.e]+)\" x2=\"([-0-9.e]+)\" "
                                           "y2=\"([-0-9.e]+)\"")));
  const double dx = std::stod(m[3]) - std::stod(m[1]), dy = std::stod(m[2]) - std::stod(m[4]);
  EXPECT_NEAR(dx / dy, 10.0, 0.05);
  EXPECT_NE(svg.find(">seg<"), std::string::npos);  // segment sets are in the legend
}

TEST(SvgPlot, SeriesNamedAndSortPointsByX) {
  PlotSpec spec;
  certigeo::cli::SeriesNamed(&spec, "b").x = {3, NAN, 1, 2};
  certigeo::cli::SeriesNamed(&spec, "b").y = {30, 0, 10, 20};
  certigeo::cli::SeriesNamed(&spec, "a");
  ASSERT_EQ(spec.series.size(), 2u);
  certigeo::cli::SortPointsByX(&spec);
  EXPECT_EQ(spec.series[0].y, (std::vector<double>{10, 20, 30, 0}));
  EXPECT_TRUE(std::isnan(spec.series[0].x[3]));
}

TEST(SvgPlot, WriteFailsWithAMessage) {
  std::string why;
  EXPECT_FALSE(certigeo::cli::WriteLinePlotSvg(PlotSpec{}, "/nonexistent_dir_xyz/p.svg", &why));
  EXPECT_NE(why.find("/nonexistent_dir_xyz/p.svg"), std::string::npos);
}

// ---- The binary's plots -----------------------------------------------------------------------

TEST(CliPlots, TriangulationSweepPlotsFractionTightPerRelaxation) {
  const fs::path plot = Tmp("tri.svg");
  fs::remove(plot);
  const CliOut r = RunCli("bench triangulation --sweep --views 3,4 --sigmas 2,60 --trials 2 "
                          "--relaxations t,tf,rt,rtf --threads 2 --json --plot " + plot.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const std::string out = r.out.substr(r.out.find('{'));
  const auto j = nlohmann::json::parse(out);
  // n = 3: outliers 0, 1; n = 4: 0, 1, 2; two sigmas; four relaxations.
  ASSERT_EQ(j["cells"].size(), (2u + 3u) * 2u * 4u);
  std::map<std::string, std::map<double, std::pair<int, int>>> expected;  // label -> sigma -> (tight, runs)
  for (const auto& c : j["cells"]) {
    EXPECT_EQ(c["runs"], 2);
    std::string label = c["relaxation"].get<std::string>();
    for (char& ch : label) ch = static_cast<char>(std::toupper(static_cast<unsigned char>(ch)));
    label += " n=" + std::to_string(c["n"].get<int>());
    auto& e = expected[label][c["sigma"].get<double>()];
    e.first += c["tight"].get<int>();
    e.second += c["runs"].get<int>();
  }
  const auto series = ByLabel(CheckSvgFile(plot));
  ASSERT_EQ(series.size(), 8u);
  for (const auto& [label, by_sigma] : expected) {
    ASSERT_TRUE(series.count(label)) << label;
    const SeriesInfo& s = series.at(label);
    EXPECT_EQ(s.points, 2) << label;
    EXPECT_EQ(s.lines, 1) << label;
    ASSERT_EQ(s.values.size(), 2u) << label;
    for (const auto& [x, y] : s.values) {
      ASSERT_TRUE(by_sigma.count(x)) << label << " sigma " << x;
      const auto [tight, runs] = by_sigma.at(x);
      EXPECT_NEAR(y, static_cast<double>(tight) / runs, 1e-3) << label << " sigma " << x;
    }
  }
  // The robust fractional relaxation is tight at low noise on these small problems.
  EXPECT_GT(expected["RTF n=3"][2.0].first, 0);
  fs::remove(plot);
}

TEST(CliPlots, TriangulationSweepRejectsBadInput) {
  EXPECT_EQ(RunCli("bench triangulation --sweep --relaxations rt,xyz --trials 1").exit_code, 2);
  EXPECT_EQ(RunCli("bench triangulation --sweep --views 1 --trials 1").exit_code, 2);
  EXPECT_EQ(RunCli("bench triangulation --sweep --sigmas -1 --trials 1").exit_code, 2);
}

TEST(CliPlots, SimilarityTimeVsN) {
  const fs::path plot = Tmp("sim.svg");
  fs::remove(plot);
  const CliOut r = RunCli("bench similarity --grid sweep --ns 12,20,30 --outlier-pcts 20,50 "
                          "--configs default --trials 1 --threads 1 --plot " + plot.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("Sweep grid"), std::string::npos);
  const auto series = ByLabel(CheckSvgFile(plot));
  ASSERT_EQ(series.size(), 2u);
  for (const char* label : {"20% outliers", "50% outliers"}) {
    ASSERT_TRUE(series.count(label)) << label;
    EXPECT_EQ(series.at(label).points, 3) << label;
    ASSERT_EQ(series.at(label).values.size(), 3u);
    EXPECT_EQ(series.at(label).values[0].first, 12);  // sorted by N
    EXPECT_EQ(series.at(label).values[2].first, 30);
    for (const auto& v : series.at(label).values) EXPECT_GT(v.second, 0.0);
  }
  EXPECT_EQ(RunCli("bench similarity --grid sweep --configs nope --trials 1").exit_code, 2);
  fs::remove(plot);
}

TEST(CliPlots, AbsoluteAndRelativePoseTimeVsN) {
  const fs::path abs_plot = Tmp("abs.svg"), rel_plot = Tmp("rel.svg");
  fs::remove(abs_plot);
  fs::remove(rel_plot);
  CliOut r = RunCli("bench absolute-pose --grid sweep --ns 8,12 --outlier-ratios 0.1,0.3 --trials 1 "
                    "--threads 1 --plot " + abs_plot.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto series = ByLabel(CheckSvgFile(abs_plot));
  ASSERT_EQ(series.size(), 2u);
  for (const char* label : {"10% outliers", "30% outliers"}) {
    ASSERT_TRUE(series.count(label)) << label;
    EXPECT_EQ(series.at(label).points, 2) << label;
  }
  // Relative pose is the slow module: tiny scenes and a short limit (an uncertified cell, exit 1,
  // still has its time plotted).
  r = RunCli("bench relative-pose --grid sweep --ns 6,8 --outlier-ratios 0 --trials 1 "
             "--time-limit 4 --threads 1 --plot " + rel_plot.string());
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  series = ByLabel(CheckSvgFile(rel_plot));
  ASSERT_EQ(series.size(), 1u);
  ASSERT_TRUE(series.count("0% outliers"));
  EXPECT_EQ(series.at("0% outliers").points, 2);
  fs::remove(abs_plot);
  fs::remove(rel_plot);
}

TEST(CliPlots, RegisterGpsTopView) {
  const fs::path data = fs::path(CERTIGEO_SOURCE_DIR) / "data" / "strecha_fountain_gps";
  const std::string base = "register-gps --model " + (data / "model").string() + " --gps " +
                           (data / "gps.csv").string() + " --epsilon 1.5";
  const fs::path out = Tmp("reg_out");
  fs::remove_all(out);
  CliOut r = RunCli(base + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  auto j = nlohmann::json::parse(r.out);  // stdout stays pure JSON
  const fs::path topview = out / "topview.svg";
  EXPECT_EQ(j["topview_svg"], topview.string());
  const int n = static_cast<int>(j["images"].size());
  const int inliers = j["num_inliers"].get<int>();
  ASSERT_GT(inliers, 0);
  ASSERT_LT(inliers, n);  // the example has wrong fixes
  const std::string svg = ReadFile(topview);
  const auto series = ByLabel(CheckSvgFile(topview));
  ASSERT_EQ(series.size(), 3u);
  EXPECT_EQ(series.at("GPS fix").points, n);
  EXPECT_EQ(series.at("camera centre, inlier").points, inliers);
  EXPECT_EQ(series.at("camera centre, outlier").points, n - inliers);
  for (const auto& [label, s] : series) EXPECT_EQ(s.lines, 0) << label;  // scatter
  std::map<std::string, int> segments;
  for (const auto& [label, body] : Groups(svg, "segments")) segments[label] = Count(body, "class=\"segment\"");
  EXPECT_EQ(segments["residual (inlier)"], inliers);
  EXPECT_EQ(segments["residual (outlier)"], n - inliers);
  EXPECT_NE(svg.find("East (m"), std::string::npos);
  EXPECT_NE(svg.find("North (m)"), std::string::npos);
  // The plotted points are the registration: each inlier camera centre is within epsilon
  // (1.5 m in 3-D, so also in East-North) of its own GPS fix.  (An outlier may still be close
  // in East-North, its error being vertical, so outliers are not checked here.)
  const auto& cams = series.at("camera centre, inlier").values;
  const auto& fixes = series.at("GPS fix").values;
  ASSERT_EQ(cams.size(), static_cast<std::size_t>(inliers));
  ASSERT_EQ(fixes.size(), static_cast<std::size_t>(n));
  std::size_t k = 0;
  for (int i = 0; i < n; ++i) {
    if (!j["images"][i]["inlier"].get<bool>()) continue;
    const double d = std::hypot(cams[k].first - fixes[i].first, cams[k].second - fixes[i].second);
    EXPECT_LE(d, 1.5 + 1e-3) << "image " << i;
    ++k;
  }
  fs::remove_all(out);

  // --plot overrides the location; without --out nothing else is written.
  const fs::path custom = Tmp("custom_topview.svg");
  fs::remove(custom);
  r = RunCli(base + " --plot " + custom.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  j = nlohmann::json::parse(r.out);
  EXPECT_EQ(j["topview_svg"], custom.string());
  EXPECT_EQ(CheckSvgFile(custom).size(), 3u);
  fs::remove(custom);

  // Neither --out nor --plot: no plot.
  r = RunCli(base);
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_FALSE(nlohmann::json::parse(r.out).contains("topview_svg"));

  // An unwritable plot path is an error (exit 2) with a message.
  r = RunCli(base + " --plot /nonexistent_dir_xyz/t.svg");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("/nonexistent_dir_xyz/t.svg"), std::string::npos);
}

}  // namespace
