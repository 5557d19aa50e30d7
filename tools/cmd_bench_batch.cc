// `certigeo bench batch`: throughput of `certigeo batch` on planted similarity problems, with
// one worker against all cores, each run the real command (this binary, /proc/self/exe) so
// process start, JSON parsing and the output file are all in the figure.
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "bench/similarity_scenes.h"
#include "tools/bench_report.h"
#include "tools/commands.h"

namespace certigeo::cli::cmd_bench_batch {

namespace {

struct BatchBenchArgs {
  int problems = 200;
  int n = 30;
  double outliers = 0.5;
  int repeats = 3;
  int threads = 0;  // the parallel run's workers; 0 = all cores
  bool json = false;
  std::string out;
};

nlohmann::json ToJson(const Eigen::Vector3d& p) { return {p.x(), p.y(), p.z()}; }

std::string WriteProblems(const BatchBenchArgs& args, const std::filesystem::path& dir) {
  const std::string path = (dir / "problems.jsonl").string();
  std::ofstream out(path);
  const int inliers = bench::PlantedInlierCount(args.n, args.outliers);
  for (int k = 0; k < args.problems; ++k) {
    const bench::SimilarityScene scene =
        bench::PlantedSimilarityScene(1000 + static_cast<std::uint64_t>(k), args.n, inliers);
    nlohmann::json p = {{"kind", "similarity"}, {"id", k}, {"epsilon", scene.data.epsilon}};
    p["scale_range"] = {scene.data.scale_min, scene.data.scale_max};
    for (int i = 0; i < scene.data.size(); ++i) {
      p["source"].push_back(ToJson(scene.data.source[static_cast<std::size_t>(i)]));
      p["target"].push_back(ToJson(scene.data.target[static_cast<std::size_t>(i)]));
    }
    out << p.dump() << "\n";
  }
  return path;
}

// Runs `certigeo batch` to completion; returns wall seconds, or -1 on failure.
double TimeBatch(const std::string& input, const std::string& output, int workers) {
  std::filesystem::remove(output);
  const std::string threads = std::to_string(workers);
  const auto start = std::chrono::steady_clock::now();
  const pid_t pid = fork();
  if (pid < 0) return -1;
  if (pid == 0) {
    execl("/proc/self/exe", "certigeo", "batch", input.c_str(), "--out", output.c_str(),
          "--threads", threads.c_str(), "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  const double s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Exit 0 or 1 (all solved); 2 would mean a bad line, which these problems never are.
  if (!WIFEXITED(status) || WEXITSTATUS(status) > 1) return -1;
  return s;
}

int Run(const BatchBenchArgs& args) {
  if (args.problems < 1 || args.n < 4 || args.repeats < 1 || args.outliers < 0 ||
      args.outliers >= 1) {
    std::cerr << "certigeo bench batch: need --problems >= 1, --n >= 4, --repeats >= 1, "
                 "0 <= --outliers < 1\n";
    return kExitBadInput;
  }
  const int workers = args.threads > 0 ? args.threads
                                       : static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("certigeo_bench_batch_" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string input = WriteProblems(args, dir);
  std::vector<double> one, many;
  for (int r = 0; r < args.repeats; ++r) {  // interleaved: both see the same machine load
    one.push_back(TimeBatch(input, (dir / "one.jsonl").string(), 1));
    many.push_back(TimeBatch(input, (dir / "many.jsonl").string(), workers));
  }
  std::filesystem::remove_all(dir);
  if (std::count(one.begin(), one.end(), -1.0) + std::count(many.begin(), many.end(), -1.0) > 0) {
    std::cerr << "certigeo bench batch: a batch run failed\n";
    return kExitUncertified;
  }
  const double t1 = Median(one), tn = Median(many);
  nlohmann::json j = {{"problems", args.problems}, {"n", args.n}, {"outliers", args.outliers},
                      {"repeats", args.repeats},   {"workers", workers},
                      {"median_s_1_worker", t1},   {"median_s_workers", tn},
                      {"problems_per_s_1_worker", args.problems / t1},
                      {"problems_per_s_workers", args.problems / tn},
                      {"speedup", t1 / tn}};
  std::ostringstream md;
  char line[256];
  md << "## certigeo batch throughput (" << args.problems << " similarity problems, N=" << args.n
     << ", " << static_cast<int>(args.outliers * 100) << "% outliers, median of " << args.repeats
     << ")\n\n| workers | median wall (s) | problems/s | speedup vs 1 worker |\n|---|---|---|---|\n";
  std::snprintf(line, sizeof line, "| 1 | %.2f | %.1f | 1.00 |\n| %d | %.2f | %.1f | %.2f |\n", t1,
                args.problems / t1, workers, tn, args.problems / tn, t1 / tn);
  md << line;
  return EmitBenchReport(md.str(), j, args.json, args.out, "certigeo bench batch", kExitCertified);
}

void RegisterBatchBench(CLI::App* bench, int* exit_code) {
  auto args = std::make_shared<BatchBenchArgs>();
  CLI::App* cmd = bench->add_subcommand(
      "batch", "certigeo batch throughput: 1 worker vs all cores on planted similarity problems");
  cmd->add_option("--problems", args->problems, "problems in the batch")->capture_default_str();
  cmd->add_option("--n", args->n, "points per problem")->capture_default_str();
  cmd->add_option("--outliers", args->outliers, "outlier ratio")->capture_default_str();
  cmd->add_option("--repeats", args->repeats, "runs of each configuration (median)")
      ->capture_default_str();
  cmd->add_option("--threads", args->threads, "workers of the parallel run (0 = all cores)");
  cmd->add_flag("--json", args->json, "print JSON instead of Markdown");
  cmd->add_option("--out", args->out, "also write the Markdown report to this file");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBenchBatch = RegisterBenchCommand("batch", &RegisterBatchBench);

}  // namespace

}  // namespace certigeo::cli::cmd_bench_batch
