// `certigeo bench relative-pose`: the certified relative-pose search on planted synthetic
// scenes (problems/relative_pose MakeSyntheticScene), against its own RANSAC incumbent; --plot
// writes the median time vs N, one line per outlier ratio, as SVG (docs/plots.md).
#include <algorithm>
#include <cstdio>
#include <iomanip>
#include <iostream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "problems/relative_pose/relative_pose.h"
#include "tools/bench_report.h"
#include "tools/commands.h"
#include "tools/svg_plot.h"

namespace certigeo::cli::cmd_bench_relative_pose {

namespace {

struct RelBenchArgs {
  int trials = 3;
  std::string out;
  bool json = false;
  double time_limit = 30.0;
  int threads = 0;
  std::string grid = "default";
  std::string plot;                              // SVG: median time vs N
  std::vector<int> sweep_ns = {8, 12, 20};       // --grid sweep
  std::vector<double> sweep_ratios = {0.1, 0.3};
  bool rotation_search = false;  // the earlier search (over rotations), for comparison
};

struct Cell {
  int n;
  double outliers;
};

struct CellResult {
  Cell cell;
  std::vector<double> time;
  std::vector<double> nodes;
  int certified = 0;
  int ours_more = 0, ours_fewer = 0;  // vs our RANSAC incumbent
  nlohmann::json trials = nlohmann::json::array();
};

std::vector<Cell> Grid(const RelBenchArgs& args) {
  const std::string& name = args.grid;
  if (name == "sweep") {
    std::vector<Cell> v;
    for (int n : args.sweep_ns)
      for (double r : args.sweep_ratios) v.push_back({n, r});
    return v;
  }
  if (name == "small") return {{8, 0.15}, {10, 0.1}, {12, 0.25}};
  return {{8, 0.15}, {10, 0.1}, {12, 0.25}, {20, 0.3}, {40, 0.5}, {70, 0.5}};
}

std::string Fmt(double v, int precision = 2) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(precision) << v;
  return s.str();
}

double Max(const std::vector<double>& v) {
  double m = 0.0;
  for (double x : v) m = std::max(m, x);
  return m;
}

int Run(const RelBenchArgs& args) {
  if (!CheckPoseSweep("certigeo bench relative-pose", args.sweep_ns, 5, args.sweep_ratios)) {
    return kExitBadInput;
  }
  std::vector<CellResult> results;
  bool all_certified = true;
  for (const Cell& cell : Grid(args)) {
    CellResult r{cell, {}, {}, 0, 0, 0, nlohmann::json::array()};
    for (int trial = 0; trial < args.trials; ++trial) {
      const auto scene = relative_pose::MakeSyntheticScene(cell.n, cell.outliers, 0.5, 0.004,
                                                           1000 + static_cast<std::uint64_t>(trial));
      relative_pose::SolveOptions o;
      o.time_limit_s = args.time_limit;
      o.num_threads = args.threads;
      o.seed = static_cast<std::uint64_t>(trial);
      o.rotation_search = args.rotation_search;
      const relative_pose::SolveResult s = relative_pose::SolveRelativePose(scene.data, o);
      r.time.push_back(s.time_s);
      r.nodes.push_back(static_cast<double>(s.nodes));
      if (s.status == "optimal") ++r.certified;
      if (s.num_inliers > s.ransac_inliers) ++r.ours_more;
      if (s.num_inliers < s.ransac_inliers) ++r.ours_fewer;
      r.trials.push_back({{"seed", 1000 + trial}, {"status", s.status}, {"inliers", s.num_inliers},
                          {"upper_bound", s.upper_bound}, {"ransac_inliers", s.ransac_inliers},
                          {"planted_inliers", scene.planted_inliers.size()},
                          {"nodes", s.nodes}, {"time_s", s.time_s}});
    }
    all_certified = all_certified && r.certified == args.trials;
    std::cerr << "N=" << cell.n << " outliers " << cell.outliers << ": median "
              << Fmt(Median(r.time)) << " s, certified " << r.certified << "/" << args.trials
              << "\n";
    results.push_back(std::move(r));
  }
  std::ostringstream md;
  md << "# certigeo bench relative-pose\n\n"
     << "Synthetic scenes (MakeSyntheticScene: 640x480, f = 800, noise 0.5 px, epsilon = 0.004), "
     << args.trials << " trials per cell, time limit " << args.time_limit << " s, threads "
     << args.threads << ", search over "
     << (args.rotation_search ? "rotations (--rotation-search)" : "epipoles (default)") << ".\n\n"
     << "| N | outliers | median time (s) | max time (s) | median nodes | certified | ours > RANSAC "
        "| ours < RANSAC |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : results) {
    md << "| " << r.cell.n << " | " << Fmt(100 * r.cell.outliers, 0) << "% | " << Fmt(Median(r.time))
       << " | " << Fmt(Max(r.time)) << " | " << Fmt(Median(r.nodes), 0) << " | " << r.certified
       << "/" << r.trials.size() << " | " << r.ours_more << " | " << r.ours_fewer << " |\n";
  }
  md << "\nTarget (issue 4): N = 70 at 50% outliers certified in < 10 s.\n";
  if (!args.plot.empty()) {
    PlotSpec plot;
    plot.title = "certigeo bench relative-pose: median solve time vs N";
    plot.x_label = "N (correspondences)";
    plot.y_label = "median time (s), log scale";
    plot.y_log = true;
    for (const auto& r : results) {
      char label[64];
      std::snprintf(label, sizeof(label), "%.0f%% outliers", 100.0 * r.cell.outliers);
      PlotSeries& series = SeriesNamed(&plot, label);
      series.x.push_back(r.cell.n);
      series.y.push_back(Median(r.time));
    }
    SortPointsByX(&plot);
    std::string why;
    if (!WriteLinePlotSvg(plot, args.plot, &why)) {
      std::cerr << "certigeo bench relative-pose: " << why << "\n";
      return kExitBadInput;
    }
    std::cerr << "certigeo bench relative-pose: wrote " << args.plot << "\n";
  }
  nlohmann::json j = nlohmann::json::array();
  for (const auto& r : results) {
    j.push_back({{"n", r.cell.n}, {"outliers", r.cell.outliers}, {"median_time_s", Median(r.time)},
                 {"max_time_s", Max(r.time)}, {"median_nodes", Median(r.nodes)},
                 {"certified", r.certified}, {"trials", r.trials}});
  }
  return EmitBenchReport(md.str(), j, args.json, args.out, "certigeo bench relative-pose",
                         all_certified ? kExitCertified : kExitUncertified);
}

void RegisterBenchRelativePoseCommand(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<RelBenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "relative-pose", "Certified relative pose on planted synthetic scenes against RANSAC");
  cmd->add_option("--trials", args->trials, "scenes per cell (fixed seeds; medians reported)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "also write the Markdown report to this file");
  cmd->add_flag("--json", args->json, "print JSON (per-trial data) instead of Markdown");
  cmd->add_flag("--rotation-search", args->rotation_search,
                "search over rotations (the earlier, slower method) instead of the epipoles");
  cmd->add_option("--time-limit", args->time_limit, "per-solve time limit (s)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "search threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--grid", args->grid, "default (N = 8..70), small, or sweep (--ns x --outlier-ratios)")
      ->check(CLI::IsMember({"default", "small", "sweep"}))
      ->capture_default_str();
  AddPoseSweepOptions(cmd, &args->sweep_ns, &args->sweep_ratios, &args->plot);
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBenchRelativePose =
    RegisterBenchCommand("relative-pose", &RegisterBenchRelativePoseCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_bench_relative_pose
