// `certigeo batch`: every line solved once, ids copied, sharding, and resume after SIGKILL or
// a torn last line loses and duplicates nothing.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using certigeo::testing::CliOut;
using certigeo::testing::RunCli;

nlohmann::json ReadJson(const std::string& relative) {
  std::ifstream in(fs::path(CERTIGEO_SOURCE_DIR) / relative);
  return nlohmann::json::parse(in);
}

// A similarity problem on `n` of the bundled example's points, starting at `first`.
nlohmann::json SimilaritySubset(int first, int n) {
  nlohmann::json p = ReadJson("data/similarity/synthetic_n50_o75.json");
  p.erase("truth");
  nlohmann::json src = nlohmann::json::array(), dst = nlohmann::json::array();
  for (int k = 0; k < n; ++k) {
    src.push_back(p["source"][(first + k) % 50]);
    dst.push_back(p["target"][(first + k) % 50]);
  }
  p["source"] = src;
  p["target"] = dst;
  return p;
}

struct Batch {
  std::string input;
  std::vector<std::size_t> problem_lines;  // indices of non-blank lines
};

// 20 problems of two kinds with ids, a blank line, a malformed line and an unknown kind.
Batch WriteBatch(const std::string& name) {
  Batch b;
  b.input = (fs::temp_directory_path() / name).string();
  std::ofstream out(b.input);
  std::size_t line = 0;
  auto emit = [&](const std::string& text) {
    out << text << "\n";
    if (text.find_first_not_of(' ') != std::string::npos) b.problem_lines.push_back(line);
    ++line;
  };
  for (int k = 0; k < 18; ++k) {
    nlohmann::json p = SimilaritySubset(k * 3, 24);
    p["id"] = "sim_" + std::to_string(k);
    emit(p.dump());
    if (k == 4) emit("");
    if (k == 9) emit("{\"kind\": \"similarity\", \"source\": [[1, 2");  // malformed
  }
  nlohmann::json rel = ReadJson("data/relative_pose/synthetic_n8_o15.json");
  rel["id"] = 1001;  // ids need not be strings
  emit(rel.dump());
  emit(R"({"kind": "no_such_kind", "id": "odd"})");
  return b;
}

std::vector<nlohmann::json> ReadLines(const std::string& path) {
  std::vector<nlohmann::json> lines;
  std::ifstream in(path);
  for (std::string line; std::getline(in, line);) {
    if (!line.empty()) lines.push_back(nlohmann::json::parse(line));
  }
  return lines;
}

std::map<std::size_t, nlohmann::json> ByIndex(const std::vector<nlohmann::json>& lines) {
  std::map<std::size_t, nlohmann::json> m;
  for (const auto& j : lines) {
    const std::size_t index = j["index"].get<std::size_t>();
    EXPECT_EQ(m.count(index), 0u) << "index " << index << " appears twice";
    m[index] = j;
  }
  return m;
}

// The same problem solved twice gives the same answer (the solve is deterministic).
void ExpectSameAnswers(const std::map<std::size_t, nlohmann::json>& a,
                       const std::map<std::size_t, nlohmann::json>& b) {
  ASSERT_EQ(a.size(), b.size());
  for (const auto& [index, ja] : a) {
    ASSERT_EQ(b.count(index), 1u) << index;
    const auto& jb = b.at(index);
    EXPECT_EQ(ja["outcome"], jb["outcome"]) << index;
    EXPECT_EQ(ja.value("id", nlohmann::json()), jb.value("id", nlohmann::json())) << index;
    if (ja["result"].contains("num_inliers")) {
      EXPECT_EQ(ja["result"]["num_inliers"], jb["result"]["num_inliers"]) << index;
      EXPECT_EQ(ja["result"]["inliers"], jb["result"]["inliers"]) << index;
    }
  }
}

std::string Fresh(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / name;
  fs::remove(p);
  return p.string();
}

// Starts `certigeo batch input --out out --threads 1 --quiet` as a child process (to be killed
// or waited for by the test); the pid, or -1 when fork fails.
pid_t SpawnBatch(const std::string& input, const std::string& out) {
  const pid_t pid = fork();
  if (pid == 0) {
    execl(CERTIGEO_BINARY, CERTIGEO_BINARY, "batch", input.c_str(), "--out", out.c_str(),
          "--threads", "1", "--quiet", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

TEST(CliBatch, SolvesEveryLineOnceAndCopiesIds) {
  const Batch b = WriteBatch("batch_all.jsonl");
  const std::string out = Fresh("batch_all_out.jsonl");
  const CliOut r = RunCli("batch " + b.input + " --out " + out + " --threads 2 --quiet");
  EXPECT_EQ(r.exit_code, 2) << r.out;  // the malformed line and the unknown kind
  const auto results = ByIndex(ReadLines(out));
  ASSERT_EQ(results.size(), b.problem_lines.size());
  std::size_t certified = 0, bad = 0;
  for (std::size_t index : b.problem_lines) {
    ASSERT_EQ(results.count(index), 1u) << index;
    const auto& j = results.at(index);
    for (const char* key : {"index", "outcome", "exit_code", "result", "wall_time_s"}) {
      EXPECT_TRUE(j.contains(key)) << key;
    }
    if (j["outcome"] == "certified") {
      ++certified;
      EXPECT_EQ(j["exit_code"], 0);
      EXPECT_EQ(j["result"]["status"], "optimal");
      EXPECT_EQ(j["result"]["num_inliers"], j["result"]["upper_bound"]);
    }
    if (j["outcome"] == "bad_input") {
      ++bad;
      EXPECT_EQ(j["exit_code"], 2);
      EXPECT_FALSE(j["error"].get<std::string>().empty());
    }
  }
  EXPECT_EQ(bad, 2u);
  EXPECT_GE(certified, 18u);
  EXPECT_EQ(results.at(b.problem_lines.back())["id"], "odd");
  EXPECT_EQ(results.at(b.problem_lines[0])["id"], "sim_0");
  bool saw_numeric_id = false;
  for (const auto& [index, j] : results) saw_numeric_id |= j.value("id", nlohmann::json()) == 1001;
  EXPECT_TRUE(saw_numeric_id);

  // Rerunning a finished batch solves nothing and appends nothing.
  const auto size_before = fs::file_size(out);
  const CliOut again = RunCli("batch " + b.input + " --out " + out + " --quiet");
  EXPECT_EQ(again.exit_code, 2) << again.out;  // the earlier bad lines still count
  EXPECT_EQ(fs::file_size(out), size_before);
}

TEST(CliBatch, ShardsPartitionTheLines) {
  const Batch b = WriteBatch("batch_shard.jsonl");
  const std::string out0 = Fresh("batch_shard0.jsonl"), out1 = Fresh("batch_shard1.jsonl");
  RunCli("batch " + b.input + " --out " + out0 + " --shard 0/2 --quiet");
  RunCli("batch " + b.input + " --out " + out1 + " --shard 1/2 --quiet");
  const auto r0 = ByIndex(ReadLines(out0)), r1 = ByIndex(ReadLines(out1));
  for (const auto& [index, j] : r0) {
    EXPECT_EQ(index % 2, 0u);
    EXPECT_EQ(r1.count(index), 0u);
  }
  for (const auto& [index, j] : r1) EXPECT_EQ(index % 2, 1u);
  EXPECT_EQ(r0.size() + r1.size(), b.problem_lines.size());
  EXPECT_EQ(RunCli("batch " + b.input + " --out " + out0 + " --shard 2/2").exit_code, 2);
  EXPECT_EQ(RunCli("batch " + b.input + " --out " + out0 + " --shard x").exit_code, 2);
}

TEST(CliBatch, ResumesAfterSigkillWithoutLossOrDuplicates) {
  const Batch b = WriteBatch("batch_kill.jsonl");
  const std::string reference = Fresh("batch_kill_ref.jsonl");
  RunCli("batch " + b.input + " --out " + reference + " --quiet");
  const auto expected = ByIndex(ReadLines(reference));
  ASSERT_EQ(expected.size(), b.problem_lines.size());

  const std::string out = Fresh("batch_kill_out.jsonl");
  const pid_t pid = SpawnBatch(b.input, out);
  ASSERT_GE(pid, 0);
  // Kill it once a few lines are out but well before the end.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(120);
  std::size_t lines_at_kill = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    std::ifstream in(out);
    std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
    lines_at_kill = static_cast<std::size_t>(std::count(text.begin(), text.end(), '\n'));
    if (lines_at_kill >= 3) break;
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  kill(pid, SIGKILL);
  int status = 0;
  waitpid(pid, &status, 0);
  ASSERT_TRUE(WIFSIGNALED(status)) << "the batch finished before it could be killed";
  const std::size_t partial = ReadLines(out).size();
  EXPECT_LT(partial, b.problem_lines.size());

  const CliOut resumed = RunCli("batch " + b.input + " --out " + out + " --quiet");
  EXPECT_EQ(resumed.exit_code, 2) << resumed.out;
  ExpectSameAnswers(expected, ByIndex(ReadLines(out)));
}

TEST(CliBatch, CutsATornLastLineAndSolvesItAgain) {
  const Batch b = WriteBatch("batch_torn.jsonl");
  const std::string reference = Fresh("batch_torn_ref.jsonl");
  RunCli("batch " + b.input + " --out " + reference + " --quiet");
  const auto expected = ByIndex(ReadLines(reference));

  // Keep the first 5 lines and half of the 6th, as a process killed mid-write would.
  std::ifstream in(reference);
  std::string text, line;
  for (int k = 0; k < 5 && std::getline(in, line); ++k) text += line + "\n";
  std::getline(in, line);
  text += line.substr(0, line.size() / 2);
  const std::string out = Fresh("batch_torn_out.jsonl");
  std::ofstream(out) << text;

  RunCli("batch " + b.input + " --out " + out + " --quiet");
  ExpectSameAnswers(expected, ByIndex(ReadLines(out)));
}

TEST(CliBatch, RefusesToAppendToAForeignFile) {
  const Batch b = WriteBatch("batch_foreign.jsonl");
  const std::string out = Fresh("batch_foreign_out.jsonl");
  std::ofstream(out) << "this is not a results file\n";
  const CliOut r = RunCli("batch " + b.input + " --out " + out);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("not a batch result line"), std::string::npos) << r.out;
  EXPECT_EQ(RunCli("batch /nonexistent.jsonl --out " + out).exit_code, 2);
}

}  // namespace

namespace {

TEST(CliBatch, BenchMeasuresBothConfigurations) {
  const CliOut r = RunCli("bench batch --problems 6 --n 20 --repeats 1 --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
  EXPECT_GT(j["median_s_1_worker"].get<double>(), 0.0);
  EXPECT_GT(j["median_s_workers"].get<double>(), 0.0);
  EXPECT_NEAR(j["speedup"].get<double>(),
              j["median_s_1_worker"].get<double>() / j["median_s_workers"].get<double>(), 1e-9);
  EXPECT_EQ(RunCli("bench batch --problems 0").exit_code, 2);
}

}  // namespace

namespace {

TEST(CliBatch, RefusesAnOutputAnotherBatchIsWriting) {
  const Batch b = WriteBatch("batch_lock.jsonl");
  const std::string out = Fresh("batch_lock_out.jsonl");
  const pid_t pid = SpawnBatch(b.input, out);
  ASSERT_GE(pid, 0);
  // Once the first run has written a line it holds the lock.
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(60);
  while (std::chrono::steady_clock::now() < deadline && ReadLines(out).empty()) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  int status = 0;
  const bool first_still_running = waitpid(pid, &status, WNOHANG) == 0;
  const CliOut second = RunCli("batch " + b.input + " --out " + out + " --quiet");
  waitpid(pid, &status, 0);
  ASSERT_TRUE(first_still_running) << "the first batch finished before the second started";
  EXPECT_EQ(second.exit_code, 2) << second.out;
  EXPECT_NE(second.out.find("another batch is writing"), std::string::npos) << second.out;
  ByIndex(ReadLines(out));  // and the first run's file has no duplicate index
}

}  // namespace
