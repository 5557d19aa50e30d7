// `certigeo batch PROBLEMS.jsonl --out RESULTS.jsonl`: solve every line of a JSON-lines file on
// all cores, resumably.  The line format and the resume rule are api/batch.h's, shared with the
// Ray runner (python -m certigeo.ray_batch).
//
// Crash safety: each result line goes to the file in one write(2) on an O_APPEND descriptor, so
// a SIGKILL leaves at most one torn last line, which the next run cuts off and solves again.
#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <iostream>
#include <map>
#include <memory>
#include <mutex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "api/batch.h"
#include "tools/commands.h"
#include "tools/verbosity.h"

namespace certigeo::cli::cmd_batch {

namespace {

struct BatchArgs {
  std::string input;
  std::string out;
  int threads = 0;  // concurrent problems; 0 = all cores
  std::string shard = "0/1";
  bool quiet = false;
  bool json = false;  // a summary object on stdout at the end
  api::SolveRequest request;
};

// Appends whole lines to the output file; one write(2) per line (see the file comment).
class LineAppender {
 public:
  explicit LineAppender(const std::string& path)
      : fd_(::open(path.c_str(), O_WRONLY | O_CREAT | O_APPEND | O_CLOEXEC, 0644)) {}
  ~LineAppender() {
    if (fd_ >= 0) ::close(fd_);
  }
  LineAppender(const LineAppender&) = delete;
  LineAppender& operator=(const LineAppender&) = delete;
  bool ok() const { return fd_ >= 0; }
  /// An exclusive advisory lock for the life of this process (released by the kernel on exit,
  /// even on SIGKILL); false if another process holds it.
  bool Lock() { return ::flock(fd_, LOCK_EX | LOCK_NB) == 0; }

  bool Append(std::string line) {
    line += '\n';
    std::lock_guard<std::mutex> lock(mutex_);
    const char* p = line.data();
    std::size_t left = line.size();
    while (left > 0) {
      const ssize_t n = ::write(fd_, p, left);
      if (n < 0) return false;
      p += n;
      left -= static_cast<std::size_t>(n);
    }
    return true;
  }

 private:
  int fd_;
  std::mutex mutex_;
};

std::string FormatSeconds(double s) {
  char buf[32];
  if (s < 120) {
    std::snprintf(buf, sizeof buf, "%.0f s", s);
  } else if (s < 7200) {
    std::snprintf(buf, sizeof buf, "%.0f min", s / 60);
  } else {
    std::snprintf(buf, sizeof buf, "%.1f h", s / 3600);
  }
  return buf;
}

// The progress line: done/total, outcomes, elapsed and ETA from this run's rate.
struct Progress {
  std::size_t total = 0;       // problems of this run
  std::atomic<std::size_t> done{0}, certified{0}, uncertified{0}, bad{0};

  std::string Line(double elapsed_s) const {
    const std::size_t d = done.load();
    const int width = 30;
    const int filled = total ? static_cast<int>(width * d / total) : width;
    std::string bar(static_cast<std::size_t>(filled), '#');
    bar.resize(width, '.');
    std::string eta = "--";
    if (d > 0 && d < total) eta = FormatSeconds(elapsed_s / static_cast<double>(d) *
                                                static_cast<double>(total - d));
    if (d == total) eta = "0 s";
    char buf[256];
    std::snprintf(buf, sizeof buf,
                  "[%s] %zu/%zu  certified %zu, uncertified %zu, bad %zu  elapsed %s  ETA %s",
                  bar.c_str(), d, total, certified.load(), uncertified.load(), bad.load(),
                  FormatSeconds(elapsed_s).c_str(), eta.c_str());
    return buf;
  }
};

int Run(BatchArgs args) {
  args.quiet = args.quiet || Quiet();
  const bool per_problem_lines = Verbose();
  api::Shard shard;
  std::string why;
  if (!api::ParseShard(args.shard, &shard, &why)) {
    std::cerr << "certigeo batch: " << why << "\n";
    return kExitBadInput;
  }
  if (args.threads < 0) {
    std::cerr << "certigeo batch: --threads must be >= 0\n";
    return kExitBadInput;
  }
  std::ifstream in(args.input);
  if (!in) {
    std::cerr << "certigeo batch: cannot open " << args.input << "\n";
    return kExitBadInput;
  }
  std::vector<std::string> lines;
  for (std::string line; std::getline(in, line);) lines.push_back(std::move(line));

  // Open and lock the output before reading it: a second batch on the same file would solve
  // the same lines twice (duplicates), so it is refused instead.
  LineAppender out(args.out);
  if (!out.ok()) {
    std::cerr << "certigeo batch: cannot open " << args.out << " for appending\n";
    return kExitBadInput;
  }
  if (!out.Lock()) {
    std::cerr << "certigeo batch: another batch is writing " << args.out << "\n";
    return kExitBadInput;
  }
  std::set<std::size_t> finished;
  std::map<std::size_t, int> earlier_exit_codes;
  if (!api::LoadFinished(args.out, &finished, &why, &earlier_exit_codes)) {
    std::cerr << "certigeo batch: " << why << "\n";
    return kExitBadInput;
  }
  std::vector<std::size_t> todo;
  std::size_t in_shard = 0, already = 0;
  int worst_exit = kExitCertified;
  for (std::size_t i = 0; i < lines.size(); ++i) {
    if (!shard.Contains(i)) continue;
    if (lines[i].find_first_not_of(" \t\r") == std::string::npos) continue;  // blank
    ++in_shard;
    if (finished.count(i)) {
      ++already;
      worst_exit = std::max(worst_exit, earlier_exit_codes[i]);
    } else {
      todo.push_back(i);
    }
  }
  // Parallelism is across problems: each solve runs single-threaded unless asked otherwise.
  api::SolveRequest request = args.request;
  const unsigned hw = std::max(1u, std::thread::hardware_concurrency());
  const std::size_t workers = std::min<std::size_t>(
      todo.size(), args.threads > 0 ? static_cast<std::size_t>(args.threads) : hw);
  Progress progress;
  progress.total = todo.size();
  std::atomic<std::size_t> next{0};
  std::atomic<bool> write_failed{false};
  const auto start = std::chrono::steady_clock::now();
  auto elapsed = [&start] {
    return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  };
  auto work = [&] {
    for (std::size_t k = next++; k < todo.size(); k = next++) {
      const nlohmann::json result = api::SolveBatchLine(todo[k], lines[todo[k]], request);
      const int code = result["exit_code"].get<int>();
      (code == 0 ? progress.certified : code == 1 ? progress.uncertified : progress.bad)++;
      if (!out.Append(result.dump())) write_failed = true;
      ++progress.done;
      if (per_problem_lines) {
        std::string note = "batch: line " + std::to_string(todo[k]);
        note += " ";
        note += result["outcome"].get<std::string>();
        if (result.contains("error")) note += ": " + result["error"].get<std::string>();
        std::cerr << note + "\n";
      }
    }
  };
  if (!args.quiet) {
    std::cerr << "certigeo batch: " << in_shard << " problems in shard " << args.shard << ", "
              << already << " already in " << args.out << ", " << todo.size() << " to solve on "
              << workers << " workers\n";
  }
  std::vector<std::thread> pool;
  for (std::size_t w = 0; w < workers; ++w) pool.emplace_back(work);

  // A redrawn bar on a terminal; a plain line every 10 s in a log file.
  const bool tty = ::isatty(STDERR_FILENO) != 0;
  double last_line = 0.0;
  while (!args.quiet && progress.done.load() < todo.size()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(tty ? 200 : 500));
    if (tty) {
      std::cerr << "\r" << progress.Line(elapsed()) << std::flush;
    } else if (elapsed() - last_line >= 10.0) {
      last_line = elapsed();
      std::cerr << progress.Line(last_line) << "\n";
    }
  }
  for (std::thread& t : pool) t.join();
  if (!args.quiet) std::cerr << (tty ? "\r" : "") << progress.Line(elapsed()) << "\n";
  if (write_failed) {
    std::cerr << "certigeo batch: writing " << args.out << " failed (disk full?)\n";
    return kExitBadInput;
  }
  if (progress.bad > 0) worst_exit = kExitBadInput;
  else if (progress.uncertified > 0) worst_exit = std::max(worst_exit, kExitUncertified);
  if (args.json) {
    const nlohmann::json summary = {
        {"input", args.input},          {"out", args.out},
        {"shard", args.shard},          {"problems", in_shard},
        {"already_done", already},      {"solved_now", todo.size()},
        {"certified", progress.certified.load()},
        {"uncertified", progress.uncertified.load()},
        {"bad_input", progress.bad.load()},
        {"workers", workers},           {"elapsed_s", elapsed()},
        {"exit_code", worst_exit}};
    std::cout << summary.dump(2) << "\n";
  }
  return worst_exit;
}

void RegisterBatchCommand(CLI::App* app, int* exit_code) {
  auto args = std::make_shared<BatchArgs>();
  args->request.threads = 1;
  CLI::App* cmd = app->add_subcommand(
      "batch",
      "Solve every line of a JSON-lines file of problems (any kind) on all cores; resumable");
  cmd->footer(
      "Each input line is one problem object, as `certigeo solve` reads; its \"id\" is copied.\n"
      "Each output line: {\"index\", \"id\", \"kind\", \"outcome\", \"exit_code\", \"error\",\n"
      "\"result\", \"wall_time_s\"}, in completion order.  Rerun with the same arguments to\n"
      "resume: finished lines are skipped, a torn last line is solved again.\n"
      "Exit code: 0 all certified, 1 some not certified, 2 some bad input (or usage error).");
  cmd->add_option("problems", args->input, "input, one problem JSON per line (.jsonl)")
      ->required();
  cmd->add_option("--out", args->out, "results, one JSON per line (appended)")->required();
  cmd->add_option("--threads", args->threads, "problems solved at once (0 = all cores)");
  cmd->add_option("--solver-threads", args->request.threads,
                  "threads inside one solve (default 1: parallelism is across problems)")
      ->capture_default_str();
  cmd->add_option("--shard", args->shard, "solve only lines with index % N == i (i/N)")
      ->capture_default_str();
  cmd->add_option("--time-limit", args->request.time_limit_s,
                  "time limit per problem in seconds (0 = none)");
  cmd->add_option("--seed", args->request.seed, "seed of the incumbent search");
  cmd->add_flag("-q,--quiet", args->quiet, "no progress output");
  cmd->add_flag("--json", args->json,
                "print a JSON summary of this run (counts of this run's solves) to stdout");
  cmd->callback([args, exit_code]() { *exit_code = Run(*args); });
}

const bool kRegisteredBatch = RegisterTopCommand("batch", &RegisterBatchCommand);

}  // namespace

}  // namespace certigeo::cli::cmd_batch
