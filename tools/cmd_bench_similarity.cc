// `certigeo bench similarity`: certified maximum-consensus similarity registration on planted
// synthetic scenes — the paper's Table 2 grid (N = 30/40/50 x 15..75% outliers, with and without
// the scaled-rotation LMI, and the SDP relaxation alone) and a larger grid (N up to 1000, 97%
// outliers, a structured decoy) — against a plain 3-point RANSAC peer.  Prints Markdown (or
// JSON) with per-cell medians and a verdict on the performance targets; --plot writes the median
// time vs N (one line per outlier ratio and configuration) as SVG.  See
// docs/benchmarks_similarity.md for the method and measured results, docs/plots.md for the plot.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <memory>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/similarity_scenes.h"
#include "problems/similarity/incumbent_search.h"
#include "problems/similarity/solve_similarity.h"
#include "tools/bench_report.h"
#include "tools/commands.h"
#include "tools/json_util.h"
#include "tools/svg_plot.h"

namespace certigeo::cli::cmd_bench_similarity {

namespace {

using Clock = std::chrono::steady_clock;
using similarity::SimilarityData;

/// Safety cap on one solve for the configurations that have no --time-limit.
constexpr double kSafetyCapSeconds = 300.0;
/// The RANSAC peer's sample cap (its adaptive stopping usually ends far earlier).
constexpr int kRansacMaxIterations = 1000000;

struct SimBenchArgs {
  int trials = 5;
  std::string out;
  bool json = false;
  std::string grid = "paper";
  double time_limit = 20.0;   // per solve, the sdp-only configuration
  int threads = 0;
  std::string plot;           // SVG: median time vs N
  std::vector<std::string> configs = {"default", "no-lmi", "sdp-only"};  // paper/sweep grids
  std::vector<int> sweep_ns = {30, 50, 100};           // --grid sweep
  std::vector<int> sweep_pcts = {15, 45, 75};          // --grid sweep
};

enum class Config { Default, NoLmi, SdpOnly };

const char* ConfigName(Config c) {
  switch (c) {
    case Config::Default: return "default";
    case Config::NoLmi: return "no-lmi";
    case Config::SdpOnly: return "sdp-only";
  }
  return "?";
}

const char* ConfigDescription(Config c) {
  switch (c) {
    case Config::Default: return "default options (LMI on, scale-interval bounds on)";
    case Config::NoLmi: return "--no-lmi (module.relaxation.use_lmi = false, scale bounds on)";
    case Config::SdpOnly:
      return "SDP relaxation alone (module.use_scale_bounds = false, LMI on): the paper's method";
  }
  return "?";
}

/// One benchmark cell: a scene family, solved K times with fixed seeds.
struct Cell {
  std::string grid;     // "paper" or "large"
  std::string label;    // e.g. "N=50, 75%"
  int n = 0;
  int outlier_pct = 0;  // nominal
  int inliers = 0;      // planted
  int decoy = 0;        // structured: points of the second similarity
  // The paper's Table 2 times (s): W/ = with the LMI, W/O = without; "over" = "> 3600 s".
  std::optional<double> paper_with, paper_without;
  bool paper_without_over = false;
};

struct Trial {
  std::uint64_t seed = 0;
  int planted = 0;
  std::string status;
  double time = 0.0;
  std::int64_t nodes = 0;
  int found = 0;
  int upper_bound = 0;
  std::int64_t sdp_solves = 0;
};

struct RansacTrial {
  double time = 0.0;
  int found = 0;
  int iterations = 0;
};

struct CellResult {
  Cell cell;
  Config config = Config::Default;
  double limit = 0.0;
  std::vector<Trial> trials;
  std::vector<RansacTrial> ransac;  // same scenes, same order
};


std::string FmtTime(double s) {
  if (!std::isfinite(s)) return "-";
  char buf[32];
  if (s < 0.01) {
    std::snprintf(buf, sizeof buf, "%.2f ms", s * 1e3);
  } else if (s < 1.0) {
    std::snprintf(buf, sizeof buf, "%.0f ms", s * 1e3);
  } else if (s < 100.0) {
    std::snprintf(buf, sizeof buf, "%.2f s", s);
  } else {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  }
  return buf;
}

std::string FmtNum(double v, const char* fmt = "%.0f") {
  if (!std::isfinite(v)) return "-";
  char buf[32];
  std::snprintf(buf, sizeof buf, fmt, v);
  return buf;
}

/// certigeo time / paper time as "1/N" (faster) or "N x" (slower).
std::string FmtRatio(double r) {
  if (!std::isfinite(r) || r <= 0.0) return "-";
  char buf[32];
  if (r >= 1.0) {
    std::snprintf(buf, sizeof buf, "%.1fx", r);
  } else if (1.0 / r < 10.0) {
    std::snprintf(buf, sizeof buf, "1/%.1f", 1.0 / r);
  } else if (1.0 / r < 1e5) {
    std::snprintf(buf, sizeof buf, "1/%.0f", 1.0 / r);
  } else {
    std::snprintf(buf, sizeof buf, "1/%.1e", 1.0 / r);
  }
  return buf;
}

std::vector<Cell> PaperGrid() {
  // Table 2 of the paper (seconds, MATLAB + YALMIP + MOSEK); nullopt + over = "> 3600 s".
  struct Ref { int pct; double w[3]; double wo[3]; };
  const Ref refs[] = {
      {15, {0.26, 0.44, 0.64}, {0.61, 2.0, 7.0}},
      {30, {0.62, 1.17, 2.05}, {9.0, 47.0, 315.0}},
      {45, {1.24, 2.68, 4.38}, {48.0, 467.0, -1.0}},
      {60, {2.30, 4.63, 7.84}, {498.0, -1.0, -1.0}},
      {75, {3.42, 7.04, 11.81}, {-1.0, -1.0, -1.0}},
  };
  std::vector<Cell> v;
  const int ns[3] = {30, 40, 50};
  for (int k = 0; k < 3; ++k) {
    for (const Ref& r : refs) {
      Cell c;
      c.grid = "paper";
      c.n = ns[k];
      c.outlier_pct = r.pct;
      c.inliers = bench::PlantedInlierCount(c.n, r.pct / 100.0);
      c.label = "N=" + std::to_string(c.n) + ", " + std::to_string(r.pct) + "%";
      c.paper_with = r.w[k];
      if (r.wo[k] >= 0.0) {
        c.paper_without = r.wo[k];
      } else {
        c.paper_without_over = true;
      }
      v.push_back(c);
    }
  }
  return v;
}

std::vector<Cell> LargeGrid() {
  std::vector<Cell> v;
  auto add = [&v](int n, int pct, int inliers, int decoy, const std::string& label) {
    Cell c;
    c.grid = "large";
    c.n = n;
    c.outlier_pct = pct;
    c.inliers = inliers;
    c.decoy = decoy;
    c.label = label;
    v.push_back(c);
  };
  add(100, 50, 50, 0, "N=100, 50%");
  add(200, 50, 100, 0, "N=200, 50%");
  add(1000, 90, 100, 0, "N=1000, 90%");
  add(1000, 97, 30, 0, "N=1000, 97%");
  add(100, 50, 50, 25, "N=100 structured (50% true, 25% decoy, 25% random)");
  return v;
}

/// --grid sweep: every N in --ns with every outlier percentage in --outlier-pcts.
std::vector<Cell> SweepGrid(const SimBenchArgs& args) {
  std::vector<Cell> v;
  for (int n : args.sweep_ns)
    for (int pct : args.sweep_pcts) {
      Cell c;
      c.grid = "sweep";
      c.n = n;
      c.outlier_pct = pct;
      c.inliers = bench::PlantedInlierCount(n, pct / 100.0);
      c.label = "N=" + std::to_string(n) + ", " + std::to_string(pct) + "%";
      v.push_back(c);
    }
  return v;
}

std::uint64_t SceneSeed(const Cell& c, int trial) {
  return 0x5eed0000ull + 1000003ull * static_cast<std::uint64_t>(c.n) +
         10007ull * static_cast<std::uint64_t>(c.outlier_pct) +
         101ull * static_cast<std::uint64_t>(c.decoy) + static_cast<std::uint64_t>(trial);
}

bench::SimilarityScene MakeScene(const Cell& c, int trial) {
  return bench::StructuredSimilarityScene(SceneSeed(c, trial), c.n, c.inliers, c.decoy);
}

similarity::SolveOptions OptionsFor(Config cfg, const SimBenchArgs& args, std::uint64_t seed) {
  similarity::SolveOptions o;
  o.num_threads = args.threads;
  o.seed = seed;
  o.time_limit_s = kSafetyCapSeconds;
  if (cfg == Config::NoLmi) o.module.relaxation.use_lmi = false;
  if (cfg == Config::SdpOnly) {
    o.module.use_scale_bounds = false;
    o.time_limit_s = args.time_limit;
  }
  return o;
}

RansacTrial RunRansac(const SimilarityData& data, std::uint64_t seed) {
  similarity::RansacOptions ro;
  ro.max_iterations = kRansacMaxIterations;
  ro.seed = seed;
  RansacTrial r;
  const auto t0 = Clock::now();
  const similarity::Candidate c = similarity::RansacSimilarity(data, ro, &r.iterations);
  r.time = std::chrono::duration<double>(Clock::now() - t0).count();
  r.found = static_cast<int>(c.inliers.size());
  return r;
}

// ---- per-cell summaries -------------------------------------------------------------------

struct Summary {
  double time = 0.0, nodes = 0.0;
  int certified = 0, trials = 0;
  int found_min = 0, found_max = 0, planted = 0;
  int found_below_planted = 0;  // trials whose consensus is below the planted count
  double ransac_time = 0.0, ransac_found = 0.0, ransac_iters = 0.0;
  int ransac_min = 0, ransac_max = 0;
  int ransac_worse = 0;   // RANSAC consensus < certigeo's
  int ransac_better = 0;  // RANSAC consensus > certigeo's (must be 0)
  double paper = std::nan("");
  bool paper_over = false;
  double ratio = std::nan("");   // median time / paper time (upper bound when paper_over)
};

Summary Summarize(const CellResult& r) {
  Summary s;
  std::vector<double> t, nd, rt, rf, ri;
  s.trials = static_cast<int>(r.trials.size());
  s.planted = r.cell.inliers;
  s.found_min = s.trials > 0 ? r.trials[0].found : 0;
  s.found_max = s.found_min;
  s.ransac_min = !r.ransac.empty() ? r.ransac[0].found : 0;
  s.ransac_max = s.ransac_min;
  for (std::size_t i = 0; i < r.trials.size(); ++i) {
    const Trial& tr = r.trials[i];
    const RansacTrial& ra = r.ransac[i];
    t.push_back(tr.time);
    nd.push_back(static_cast<double>(tr.nodes));
    rt.push_back(ra.time);
    rf.push_back(ra.found);
    ri.push_back(ra.iterations);
    if (tr.status == "optimal") ++s.certified;
    s.found_min = std::min(s.found_min, tr.found);
    s.found_max = std::max(s.found_max, tr.found);
    s.ransac_min = std::min(s.ransac_min, ra.found);
    s.ransac_max = std::max(s.ransac_max, ra.found);
    if (tr.found < tr.planted) ++s.found_below_planted;
    if (ra.found < tr.found) ++s.ransac_worse;
    if (ra.found > tr.found) ++s.ransac_better;
  }
  s.time = Median(t);
  s.nodes = Median(nd);
  s.ransac_time = Median(rt);
  s.ransac_found = Median(rf);
  s.ransac_iters = Median(ri);
  const Cell& c = r.cell;
  if (r.config == Config::NoLmi) {
    if (c.paper_without) s.paper = *c.paper_without;
    if (c.paper_without_over) {
      s.paper = 3600.0;
      s.paper_over = true;
    }
  } else if (c.paper_with) {
    s.paper = *c.paper_with;
  }
  if (std::isfinite(s.paper)) s.ratio = s.time / s.paper;
  return s;
}

std::string Range(int lo, int hi) {
  return lo == hi ? std::to_string(lo) : std::to_string(lo) + "-" + std::to_string(hi);
}

// ---- targets ------------------------------------------------------------------------------

struct Target {
  std::string name;
  std::string measured;
  bool met = false;
  bool evaluated = false;
};

const CellResult* Find(const std::vector<CellResult>& rs, Config cfg, int n, int pct, int decoy) {
  for (const auto& r : rs) {
    if (r.config == cfg && r.cell.n == n && r.cell.outlier_pct == pct && r.cell.decoy == decoy)
      return &r;
  }
  return nullptr;
}

std::vector<Target> EvaluateTargets(const std::vector<CellResult>& rs) {
  std::vector<Target> ts;
  auto time_target = [&](const std::string& name, int n, int pct, int decoy, double limit) {
    Target t;
    t.name = name;
    if (const CellResult* r = Find(rs, Config::Default, n, pct, decoy)) {
      const Summary s = Summarize(*r);
      t.evaluated = true;
      t.met = s.time <= limit && s.certified == s.trials;
      t.measured = "median " + FmtTime(s.time) + ", certified " + std::to_string(s.certified) +
                   "/" + std::to_string(s.trials);
    } else {
      t.measured = "not run (grid not selected)";
    }
    ts.push_back(t);
  };
  time_target("N=50 at 75% outliers: median <= 0.05 s", 50, 75, 0, 0.05);
  {
    Target t;
    t.name = "every paper-grid cell (default) <= 1/100 of the paper's W/ time";
    int cells = 0, ok = 0;
    double worst = 0.0;
    std::string worst_label;
    for (const auto& r : rs) {
      if (r.config != Config::Default || r.cell.grid != "paper") continue;
      const Summary s = Summarize(r);
      if (!std::isfinite(s.ratio)) continue;
      ++cells;
      if (s.ratio <= 0.01 && s.certified == s.trials) ++ok;
      if (s.ratio > worst) {
        worst = s.ratio;
        worst_label = r.cell.label;
      }
    }
    if (cells > 0) {
      t.evaluated = true;
      t.met = ok == cells;
      t.measured = std::to_string(ok) + "/" + std::to_string(cells) +
                   " cells; worst ratio " + FmtRatio(worst) + " (" + worst_label + ")";
    } else {
      t.measured = "not run (grid not selected)";
    }
    ts.push_back(t);
  }
  time_target("N=200 at 50%: median <= 1 s", 200, 50, 0, 1.0);
  time_target("N=1000 at 90%: median <= 10 s", 1000, 90, 0, 10.0);
  time_target("structured N=100: median <= 5 s", 100, 50, 25, 5.0);
  time_target("N=1000 at 97% (30 inliers): median <= 20 s", 1000, 97, 0, 20.0);
  {
    Target t;
    t.name = "certigeo never fewer inliers than RANSAC (all configurations, all trials)";
    int solves = 0, worse = 0;
    for (const auto& r : rs) {
      const Summary s = Summarize(r);
      solves += s.trials;
      worse += s.ransac_better;
    }
    t.evaluated = solves > 0;
    t.met = worse == 0;
    t.measured = std::to_string(worse) + " of " + std::to_string(solves) +
                 " solves below RANSAC";
    ts.push_back(t);
  }
  return ts;
}

// ---- output -------------------------------------------------------------------------------

std::string Markdown(const std::vector<CellResult>& rs, const std::vector<Target>& targets,
                     const SimBenchArgs& args) {
  std::ostringstream md;
  md << "## certigeo bench similarity\n\n";
  md << "Grid `" << args.grid << "`, " << args.trials << " trials per cell (fixed seeds), "
     << "threads " << (args.threads == 0 ? std::string("all (") +
                                               std::to_string(std::thread::hardware_concurrency()) +
                                               ")"
                                         : std::to_string(args.threads))
     << ", sdp-only time limit " << FmtTime(args.time_limit) << " per solve. Times are medians "
     << "of SolveResult.time_s (incumbent search + branch and bound + refinement). "
     << "RANSAC: plain 3-point Umeyama, adaptive stopping at 99.99% confidence, cap "
     << kRansacMaxIterations << " samples, then local optimization; same scenes.\n\n";
  const Config order[] = {Config::Default, Config::NoLmi, Config::SdpOnly};
  for (const std::string grid : {"paper", "large", "sweep"}) {
    for (Config cfg : order) {
      bool any = false;
      for (const auto& r : rs) any = any || (r.cell.grid == grid && r.config == cfg);
      if (!any) continue;
      md << "### "
         << (grid == "paper" ? "Paper grid (Table 2)" : grid == "large" ? "Large grid" : "Sweep grid")
         << ": "
         << ConfigName(cfg) << "\n\n" << ConfigDescription(cfg);
      if (cfg == Config::SdpOnly) md << "; time limit " << FmtTime(args.time_limit) << " per solve";
      md << ".\n\n";
      md << "| cell | planted | time | nodes | certified | found | RANSAC time | RANSAC found "
            "| RANSAC samples | RANSAC < certigeo | RANSAC > certigeo |";
      if (grid == "paper") md << " paper " << (cfg == Config::NoLmi ? "W/O" : "W/") << " | ratio |";
      md << "\n|---|--:|--:|--:|--:|--:|--:|--:|--:|--:|--:|";
      if (grid == "paper") md << "--:|--:|";
      md << "\n";
      for (const auto& r : rs) {
        if (r.cell.grid != grid || r.config != cfg) continue;
        const Summary s = Summarize(r);
        const bool partial = s.certified < s.trials;
        md << "| " << r.cell.label << " | " << s.planted << " | " << (partial ? ">= " : "")
           << FmtTime(s.time) << " | " << FmtNum(s.nodes) << " | " << s.certified << "/"
           << s.trials << " | " << Range(s.found_min, s.found_max) << " | "
           << FmtTime(s.ransac_time) << " | " << Range(s.ransac_min, s.ransac_max) << " | "
           << FmtNum(s.ransac_iters) << " | " << s.ransac_worse << "/" << s.trials << " | "
           << s.ransac_better << "/" << s.trials << " |";
        if (grid == "paper") {
          md << " " << (s.paper_over ? "> 3600 s" : FmtTime(s.paper)) << " | "
             << (s.paper_over && partial ? "? " : s.paper_over ? "< " : partial ? ">= " : "")
             << FmtRatio(s.ratio) << " |";
        }
        md << "\n";
      }
      md << "\n";
    }
  }
  md << "### Targets\n\n| target | measured | verdict |\n|---|---|---|\n";
  for (const auto& t : targets) {
    md << "| " << t.name << " | " << t.measured << " | "
       << (!t.evaluated ? "not run" : t.met ? "met" : "**missed**") << " |\n";
  }
  md << "\n";
  return md.str();
}

nlohmann::json Json(const std::vector<CellResult>& rs, const std::vector<Target>& targets,
                    const SimBenchArgs& args) {
  nlohmann::json j;
  j["grid"] = args.grid;
  j["trials"] = args.trials;
  j["threads"] = args.threads;
  j["sdp_only_time_limit_s"] = args.time_limit;
  j["cells"] = nlohmann::json::array();
  for (const auto& r : rs) {
    const Summary s = Summarize(r);
    nlohmann::json c;
    c["grid"] = r.cell.grid;
    c["label"] = r.cell.label;
    c["config"] = ConfigName(r.config);
    c["n"] = r.cell.n;
    c["outlier_pct"] = r.cell.outlier_pct;
    c["planted_inliers"] = r.cell.inliers;
    c["decoy_inliers"] = r.cell.decoy;
    c["time_limit_s"] = r.limit;
    c["median_time_s"] = Number(s.time);
    c["median_nodes"] = Number(s.nodes);
    c["certified"] = s.certified;
    c["ransac_median_time_s"] = Number(s.ransac_time);
    c["ransac_median_found"] = Number(s.ransac_found);
    c["ransac_median_samples"] = Number(s.ransac_iters);
    c["ransac_worse"] = s.ransac_worse;
    c["ransac_better"] = s.ransac_better;
    c["paper_time_s"] = Number(s.paper);
    c["paper_time_over_3600"] = s.paper_over;
    c["ratio_to_paper"] = Number(s.ratio);
    c["runs"] = nlohmann::json::array();
    for (std::size_t i = 0; i < r.trials.size(); ++i) {
      const Trial& t = r.trials[i];
      const RansacTrial& ra = r.ransac[i];
      c["runs"].push_back({{"seed", t.seed},
                           {"status", t.status},
                           {"time_s", Number(t.time)},
                           {"nodes", t.nodes},
                           {"sdp_solves", t.sdp_solves},
                           {"found", t.found},
                           {"upper_bound", t.upper_bound},
                           {"planted", t.planted},
                           {"ransac_time_s", Number(ra.time)},
                           {"ransac_found", ra.found},
                           {"ransac_samples", ra.iterations}});
    }
    j["cells"].push_back(c);
  }
  j["targets"] = nlohmann::json::array();
  for (const auto& t : targets)
    j["targets"].push_back({{"target", t.name},
                            {"measured", t.measured},
                            {"evaluated", t.evaluated},
                            {"met", t.met}});
  return j;
}

/// Median certigeo time vs N: one line per (configuration, outlier ratio), colour by outlier
/// ratio, line style and marker by configuration; log time axis.  Cells with a decoy (the
/// structured large-grid cell) get their own line.
PlotSpec TimePlot(const std::vector<CellResult>& rs) {
  PlotSpec spec;
  spec.title = "certigeo bench similarity: median solve time vs N";
  spec.x_label = "N (correspondences)";
  spec.y_label = "median time (s), log scale";
  spec.y_log = true;
  std::vector<int> pcts;
  std::vector<Config> configs;
  for (const auto& r : rs) {
    if (std::find(pcts.begin(), pcts.end(), r.cell.outlier_pct) == pcts.end())
      pcts.push_back(r.cell.outlier_pct);
    if (std::find(configs.begin(), configs.end(), r.config) == configs.end())
      configs.push_back(r.config);
  }
  std::sort(pcts.begin(), pcts.end());
  const char* const colours[] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd",
                                 "#8c564b", "#e377c2", "#17becf", "#7f7f7f", "#bcbd22"};
  const Marker markers[] = {Marker::Circle, Marker::Square, Marker::Triangle};
  for (const auto& r : rs) {
    std::string label = std::to_string(r.cell.outlier_pct) + "% outliers";
    if (r.cell.decoy > 0) label += " (structured)";
    if (configs.size() > 1) label = std::string(ConfigName(r.config)) + ", " + label;
    PlotSeries& s = SeriesNamed(&spec, label);
    const auto pi = static_cast<std::size_t>(
        std::find(pcts.begin(), pcts.end(), r.cell.outlier_pct) - pcts.begin());
    s.colour = colours[pi % 10];
    s.marker = r.cell.decoy > 0 ? Marker::Diamond : markers[static_cast<int>(r.config) % 3];
    s.dashed = r.config != Config::Default;
    s.x.push_back(r.cell.n);
    s.y.push_back(Summarize(r).time);
  }
  SortPointsByX(&spec);
  return spec;
}

int Run(const SimBenchArgs& args) {
  if (args.trials < 1) {
    std::cerr << "certigeo bench similarity: --trials must be >= 1\n";
    return kExitBadInput;
  }
  if (!(args.time_limit > 0.0)) {
    std::cerr << "certigeo bench similarity: --time-limit must be > 0\n";
    return kExitBadInput;
  }
  std::vector<Config> selected;
  for (const std::string& name : args.configs) {
    bool known = false;
    for (Config c : {Config::Default, Config::NoLmi, Config::SdpOnly}) {
      if (name == ConfigName(c)) {
        if (std::find(selected.begin(), selected.end(), c) == selected.end()) selected.push_back(c);
        known = true;
      }
    }
    if (!known) {
      std::cerr << "certigeo bench similarity: unknown configuration \"" << name
                << "\" (default, no-lmi, sdp-only)\n";
      return kExitBadInput;
    }
  }
  for (int n : args.sweep_ns)
    if (n < 3 || n > 5000) {
      std::cerr << "certigeo bench similarity: --ns must be in 3..5000\n";
      return kExitBadInput;
    }
  for (int pct : args.sweep_pcts)
    if (pct < 0 || pct > 97) {
      std::cerr << "certigeo bench similarity: --outlier-pcts must be in 0..97\n";
      return kExitBadInput;
    }
  std::vector<std::pair<Cell, std::vector<Config>>> plan;
  const bool paper = args.grid == "paper" || args.grid == "all";
  const bool large = args.grid == "large" || args.grid == "all";
  if (paper) {
    for (const Cell& c : PaperGrid()) plan.push_back({c, selected});
  }
  if (large && std::find(selected.begin(), selected.end(), Config::Default) != selected.end()) {
    for (const Cell& c : LargeGrid()) plan.push_back({c, {Config::Default}});
  }
  if (args.grid == "sweep") {
    for (const Cell& c : SweepGrid(args)) plan.push_back({c, selected});
  }

  std::vector<CellResult> results;
  bool all_certified = true;
  for (const auto& [cell, configs] : plan) {
    // Scenes and the RANSAC peer are shared by the configurations of a cell.
    std::vector<bench::SimilarityScene> scenes;
    std::vector<RansacTrial> ransac;
    for (int k = 0; k < args.trials; ++k) {
      scenes.push_back(MakeScene(cell, k));
      ransac.push_back(RunRansac(scenes.back().data, SceneSeed(cell, k) ^ 0xa5a5a5a5ull));
    }
    for (Config cfg : configs) {
      CellResult r;
      r.cell = cell;
      r.config = cfg;
      r.ransac = ransac;
      std::cerr << "bench similarity: " << cell.label << " [" << ConfigName(cfg) << "] "
                << std::flush;
      for (int k = 0; k < args.trials; ++k) {
        const std::uint64_t seed = SceneSeed(cell, k);
        const similarity::SolveOptions o = OptionsFor(cfg, args, seed);
        r.limit = o.time_limit_s;
        const similarity::SolveResult sr = similarity::SolveSimilarity(scenes[static_cast<std::size_t>(k)].data, o);
        Trial t;
        t.seed = seed;
        t.planted = cell.inliers;
        t.status = sr.status;
        t.time = sr.time_s;
        t.nodes = sr.nodes;
        t.found = sr.num_inliers;
        t.upper_bound = sr.upper_bound;
        t.sdp_solves = sr.sdp_solves;
        if (t.status != "optimal") all_certified = false;
        std::cerr << (t.status == "optimal" ? "." : "x") << std::flush;
        r.trials.push_back(t);
      }
      const Summary s = Summarize(r);
      std::cerr << " median " << FmtTime(s.time) << ", certified " << s.certified << "/"
                << s.trials << ", RANSAC " << FmtTime(s.ransac_time) << "\n";
      results.push_back(std::move(r));
    }
  }

  if (!args.plot.empty()) {
    std::string why;
    if (!WriteLinePlotSvg(TimePlot(results), args.plot, &why)) {
      std::cerr << "certigeo bench similarity: " << why << "\n";
      return kExitBadInput;
    }
    std::cerr << "bench similarity: wrote " << args.plot << "\n";
  }
  const std::vector<Target> targets = EvaluateTargets(results);
  const std::string md = Markdown(results, targets, args);
  const nlohmann::json j = args.json ? Json(results, targets, args) : nlohmann::json();
  return EmitBenchReport(md, j, args.json, args.out, "certigeo bench similarity",
                         all_certified ? kExitCertified : kExitUncertified);
}

void RegisterBenchSimilarityCommand(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<SimBenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "similarity",
      "Certified similarity registration on planted scenes (paper Table 2 grid and larger) "
      "against RANSAC");
  cmd->add_option("--trials", args->trials, "scenes per cell (fixed seeds; medians reported)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "also write the Markdown report to this file");
  cmd->add_flag("--json", args->json, "print JSON (per-trial data) instead of Markdown");
  cmd->add_option("--grid", args->grid,
                  "paper (Table 2 grid), large, all, or sweep (--ns x --outlier-pcts)")
      ->check(CLI::IsMember({"paper", "large", "all", "sweep"}))
      ->capture_default_str();
  cmd->add_option("--configs", args->configs,
                  "configurations for the paper and sweep grids: default, no-lmi, sdp-only "
                  "(comma separated; the large grid runs default only)")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--ns", args->sweep_ns, "--grid sweep: numbers of correspondences")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--outlier-pcts", args->sweep_pcts, "--grid sweep: outlier percentages")
      ->delimiter(',')
      ->capture_default_str();
  cmd->add_option("--plot", args->plot,
                  "write the median time vs N (one line per outlier ratio) as SVG to this file");
  cmd->add_option("--time-limit", args->time_limit,
                  "per-solve time limit (s) of the sdp-only configuration")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "branch-and-bound worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBenchSimilarity =
    RegisterBenchCommand("similarity", &RegisterBenchSimilarityCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_bench_similarity
