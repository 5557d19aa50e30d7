// `certigeo bench absolute-pose`: certified maximum-consensus absolute pose on synthetic scenes
// (MakeSyntheticScene: 640x480, f = 800, 0.5 px noise, epsilon 2 px) over a grid of sizes and
// outlier ratios, against our own P3P RANSAC incumbent.  Prints Markdown (or JSON) with per-cell
// median/max time, nodes, certified count, and our inliers vs RANSAC's; --plot writes the median
// time vs N, one line per outlier ratio, as SVG.  Method and measured results:
// docs/benchmarks_absolute_pose.md; the plot: docs/plots.md.
#include <algorithm>
#include <cstdio>
#include <ctime>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "problems/absolute_pose/absolute_pose.h"
#include "tools/bench_report.h"
#include "tools/commands.h"
#include "tools/json_util.h"
#include "tools/svg_plot.h"

namespace certigeo::cli::cmd_bench_absolute_pose {

namespace {

struct PoseBenchArgs {
  int trials = 5;
  std::string out;
  bool json = false;
  double time_limit = 30.0;
  int threads = 0;
  std::string grid = "default";
  bool ablation = false;
  std::string plot;                              // SVG: median time vs N
  std::vector<int> sweep_ns = {10, 20, 30};      // --grid sweep
  std::vector<double> sweep_ratios = {0.1, 0.3, 0.5};
};

struct Cell {
  int n = 0;
  double outlier_ratio = 0.0;
  double target_s = 0.0;  // issue 4's target for this cell (0 = none)
};

std::vector<Cell> Grid(const PoseBenchArgs& args) {
  const std::string& name = args.grid;
  if (name == "sweep") {
    std::vector<Cell> v;
    for (int n : args.sweep_ns)
      for (double r : args.sweep_ratios) v.push_back({n, r, 0.0});
    return v;
  }
  if (name == "small") return {{10, 0.3, 0.0}, {16, 0.3, 0.0}, {20, 0.45, 0.0}};
  return {{10, 0.3, 0.0}, {20, 0.3, 0.0}, {30, 0.3, 0.0},  {40, 0.45, 1.0},
          {50, 0.45, 1.0}, {100, 0.5, 10.0}};
}

/// One configuration of the ablation: which bounds are on.
struct Config {
  const char* name;
  void (*apply)(absolute_pose::SolveOptions*);
};

const std::vector<Config>& Configs() {
  static const std::vector<Config> configs = {
      {"default (all bounds)", [](absolute_pose::SolveOptions*) {}},
      {"no anchor proofs", [](absolute_pose::SolveOptions* o) { o->use_anchor_proofs = false; }},
      {"no camera-centre search", [](absolute_pose::SolveOptions* o) { o->use_pose_space = false; }},
      {"no SDP", [](absolute_pose::SolveOptions* o) { o->use_sdp = false; }},
      {"no conflict graph", [](absolute_pose::SolveOptions* o) { o->use_conflict_graph = false; }},
      {"no-lmi (SDP without orbitope)", [](absolute_pose::SolveOptions* o) { o->use_lmi = false; }},
      {"faithful big-M", [](absolute_pose::SolveOptions* o) { o->faithful = true; }},
  };
  return configs;
}

// Node counts and times with each bound switched off, on small scenes (the SDP-only
// configurations cannot certify larger ones within the limit).
void AppendAblation(const PoseBenchArgs& args, std::ostringstream* md, nlohmann::json* j);

struct Trial {
  double cpu_s = 0.0;  // process CPU time of the solve (meaningful with --threads 1)
  std::uint64_t seed = 0;
  absolute_pose::SolveResult result;
  int truth_inliers = 0;
};

int Run(const PoseBenchArgs& args) {
  if (args.trials < 1) {
    std::cerr << "certigeo bench absolute-pose: --trials must be >= 1\n";
    return kExitBadInput;
  }
  if (!CheckPoseSweep("certigeo bench absolute-pose", args.sweep_ns, 4, args.sweep_ratios)) {
    return kExitBadInput;
  }
  const std::vector<Cell> cells = Grid(args);
  PlotSpec plot;
  plot.title = "certigeo bench absolute-pose: median solve time vs N";
  plot.x_label = "N (2D-3D correspondences)";
  plot.y_label = "median wall time (s), log scale";
  plot.y_log = true;
  std::ostringstream md;
  nlohmann::json j = nlohmann::json::array();
  md << "# certigeo bench absolute-pose\n\n"
     << "Scenes: MakeSyntheticScene(n, outlier ratio, noise 0.5 px, epsilon 2 px, seed 1..K), "
     << args.trials << " per cell; time limit " << args.time_limit << " s per solve; threads "
     << args.threads << " (0 = all).\n\n"
     << "| N | outliers | certified | median wall (s) | max wall (s) | median CPU (s) | "
        "max CPU (s) | median nodes | median boxes | ours > RANSAC | ours < RANSAC | target |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  bool all_certified = true;
  for (const Cell& cell : cells) {
    std::vector<Trial> trials;
    for (int k = 1; k <= args.trials; ++k) {
      const auto scene = absolute_pose::MakeSyntheticScene(cell.n, cell.outlier_ratio, 0.5, 2.0,
                                                           static_cast<std::uint64_t>(k));
      absolute_pose::SolveOptions options;
      options.time_limit_s = args.time_limit;
      options.num_threads = args.threads;
      Trial t;
      t.seed = static_cast<std::uint64_t>(k);
      const std::clock_t c0 = std::clock();
      t.result = absolute_pose::SolveAbsolutePose(scene.data, options);
      t.cpu_s = static_cast<double>(std::clock() - c0) / CLOCKS_PER_SEC;
      t.truth_inliers = static_cast<int>(absolute_pose::InlierSet(scene.data, scene.truth).size());
      trials.push_back(std::move(t));
    }
    std::vector<double> times, cpus, nodes, boxes;
    int certified = 0, better = 0, worse = 0;
    double max_time = 0.0, max_cpu = 0.0;
    for (const Trial& t : trials) {
      times.push_back(t.result.time_s);
      cpus.push_back(t.cpu_s);
      max_cpu = std::max(max_cpu, t.cpu_s);
      nodes.push_back(static_cast<double>(t.result.nodes));
      boxes.push_back(static_cast<double>(t.result.pose_space_boxes));
      max_time = std::max(max_time, t.result.time_s);
      certified += t.result.status == "optimal" ? 1 : 0;
      better += t.result.num_inliers > t.result.ransac_inliers ? 1 : 0;
      worse += t.result.num_inliers < t.result.ransac_inliers ? 1 : 0;
      nlohmann::json row;
      row["n"] = cell.n;
      row["outlier_ratio"] = cell.outlier_ratio;
      row["seed"] = t.seed;
      row["status"] = t.result.status;
      row["num_inliers"] = t.result.num_inliers;
      row["upper_bound"] = t.result.upper_bound;
      row["ransac_inliers"] = t.result.ransac_inliers;
      row["truth_inliers"] = t.truth_inliers;
      row["time_s"] = t.result.time_s;
      row["cpu_s"] = t.cpu_s;
      row["nodes"] = t.result.nodes;
      row["pose_space_boxes"] = t.result.pose_space_boxes;
      row["sdp_solves"] = t.result.sdp_solves;
      j.push_back(row);
    }
    if (certified < args.trials) all_certified = false;
    const double med = Median(times);
    {
      char label[64];
      std::snprintf(label, sizeof(label), "%.0f%% outliers", 100.0 * cell.outlier_ratio);
      PlotSeries& series = SeriesNamed(&plot, label);
      series.x.push_back(cell.n);
      series.y.push_back(med);
    }
    std::string target = "-";
    if (cell.target_s > 0.0) {
      char buf[64];
      std::snprintf(buf, sizeof(buf), "< %.0f s: %s", cell.target_s,
                    certified == args.trials && max_time < cell.target_s ? "met (wall)"
                    : certified == args.trials && max_cpu < cell.target_s ? "met in CPU, not wall"
                                                                            : "NOT met");
      target = buf;
    }
    char line[320];
    std::snprintf(line, sizeof(line),
                  "| %d | %.0f%% | %d/%d | %.3f | %.3f | %.3f | %.3f | %.0f | %.0f | %d | %d | %s |\n",
                  cell.n, 100.0 * cell.outlier_ratio, certified, args.trials, med, max_time,
                  Median(cpus), max_cpu, Median(nodes), Median(boxes), better, worse,
                  target.c_str());
    md << line;
  }
  md << "\n\"ours > RANSAC\": trials where the certified inlier set is larger than the P3P RANSAC "
        "incumbent's; \"ours < RANSAC\" must be 0 (it would be a bug).\n";
  if (args.ablation) AppendAblation(args, &md, &j);
  if (!args.plot.empty()) {
    SortPointsByX(&plot);
    std::string why;
    if (!WriteLinePlotSvg(plot, args.plot, &why)) {
      std::cerr << "certigeo bench absolute-pose: " << why << "\n";
      return kExitBadInput;
    }
    std::cerr << "certigeo bench absolute-pose: wrote " << args.plot << "\n";
  }
  return EmitBenchReport(md.str(), j, args.json, args.out, "certigeo bench absolute-pose",
                         all_certified ? kExitCertified : kExitUncertified);
}

void AppendAblation(const PoseBenchArgs& args, std::ostringstream* md, nlohmann::json* j) {
  *md << "\n## Ablation (N = 12 and 16, 30% outliers; time limit " << args.time_limit
      << " s)\n\n| configuration | N | certified | median time (s) | median nodes | median SDP "
         "solves | median boxes |\n|---|---|---|---|---|---|---|\n";
  for (const Config& config : Configs()) {
    for (int n : {12, 16}) {
      std::vector<double> times, nodes, sdps, boxes;
      int certified = 0;
      for (int k = 1; k <= args.trials; ++k) {
        const auto scene = absolute_pose::MakeSyntheticScene(n, 0.3, 0.5, 2.0,
                                                             static_cast<std::uint64_t>(k));
        absolute_pose::SolveOptions options;
        options.time_limit_s = args.time_limit;
        options.num_threads = args.threads;
        config.apply(&options);
        const absolute_pose::SolveResult r = absolute_pose::SolveAbsolutePose(scene.data, options);
        times.push_back(r.time_s);
        nodes.push_back(static_cast<double>(r.nodes));
        sdps.push_back(static_cast<double>(r.sdp_solves));
        boxes.push_back(static_cast<double>(r.pose_space_boxes));
        certified += r.status == "optimal" ? 1 : 0;
        (*j).push_back({{"ablation", config.name}, {"n", n}, {"seed", k}, {"status", r.status},
                        {"time_s", r.time_s}, {"nodes", r.nodes}, {"num_inliers", r.num_inliers},
                        {"upper_bound", r.upper_bound}});
      }
      char line[256];
      std::snprintf(line, sizeof(line), "| %s | %d | %d/%d | %.3f | %.0f | %.0f | %.0f |\n",
                    config.name, n, certified, args.trials, Median(times), Median(nodes),
                    Median(sdps), Median(boxes));
      *md << line;
    }
  }
}

void RegisterBenchAbsolutePoseCommand(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<PoseBenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "absolute-pose", "Certified absolute pose on synthetic scenes against our P3P RANSAC");
  cmd->add_option("--trials", args->trials, "scenes per cell (seeds 1..K; medians reported)")
      ->capture_default_str();
  cmd->add_option("--out", args->out, "also write the Markdown report to this file");
  cmd->add_flag("--json", args->json, "print JSON (per-trial data) instead of Markdown");
  cmd->add_option("--time-limit", args->time_limit, "per-solve time limit (s)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "branch-and-bound worker threads (0 = all cores)")
      ->capture_default_str();
  cmd->add_option("--grid", args->grid,
                  "default (N = 10..100, incl. the issue-4 targets), small, or sweep "
                  "(--ns x --outlier-ratios)")
      ->check(CLI::IsMember({"default", "small", "sweep"}))
      ->capture_default_str();
  AddPoseSweepOptions(cmd, &args->sweep_ns, &args->sweep_ratios, &args->plot);
  cmd->add_flag("--ablation", args->ablation,
                "also run N = 12/16 with each bound switched off (node counts per bound)");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBenchAbsolutePose =
    RegisterBenchCommand("absolute-pose", &RegisterBenchAbsolutePoseCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_bench_absolute_pose
