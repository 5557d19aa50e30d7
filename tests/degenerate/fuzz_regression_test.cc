// Replays every input that scripts/fuzz.sh ever flagged (tests/data/fuzz_regressions/, see its
// README) through the public entry point, with the fuzz harnesses' own 1 s time limit.  Each
// input must give a defined answer (a result or BadInput with a message), keep the time limit
// within the documented margin, and stay self-consistent.  Run under scripts/sanitize.sh this is
// the regression test for the sanitizer findings as well.
#include <chrono>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "api/solve_problem.h"

namespace certigeo {
namespace {

namespace fs = std::filesystem;

std::vector<fs::path> RegressionInputs(const std::string& extension) {
  std::vector<fs::path> files;
  const fs::path dir = fs::path(CERTIGEO_SOURCE_DIR) / "tests/data/fuzz_regressions";
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() == extension) files.push_back(entry.path());
  }
  return files;
}

TEST(FuzzRegression, ProblemJsonKeepsTimeLimitAndGivesDefinedAnswer) {
  const std::vector<fs::path> files = RegressionInputs(".json");
  ASSERT_FALSE(files.empty()) << "tests/data/fuzz_regressions/ holds no .json input";
  constexpr double kLimit = 1.0;  // the harnesses' limit (fuzz/fuzz_*_json.cc)
  for (const fs::path& file : files) {
    SCOPED_TRACE(file.filename().string());
    std::ifstream in(file);
    std::stringstream text;
    text << in.rdbuf();
    nlohmann::json problem = nlohmann::json::parse(text.str(), nullptr, /*allow_exceptions=*/false);
    ASSERT_FALSE(problem.is_discarded()) << "a regression input must stay parseable JSON";

    api::SolveRequest request;
    request.time_limit_s = kLimit;
    request.threads = 1;
    const auto start = std::chrono::steady_clock::now();
    const api::SolveResponse response = api::SolveProblem(problem, request);
    const double wall =
        std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    // docs/reliability.md: a run stops within max(1 s, 5%) of its limit.
    EXPECT_LT(wall, kLimit + 1.0);
    if (response.outcome == api::Outcome::BadInput) {
      EXPECT_FALSE(response.error.empty());
      continue;
    }
    ASSERT_TRUE(response.result.contains("status"));
    const nlohmann::json& r = response.result;
    if (r.contains("num_inliers") && r.contains("upper_bound")) {
      EXPECT_LE(r["num_inliers"].get<int>(), r["upper_bound"].get<int>());
      if (response.outcome == api::Outcome::Certified) {
        EXPECT_EQ(r["num_inliers"].get<int>(), r["upper_bound"].get<int>());
      }
    }
  }
}

}  // namespace
}  // namespace certigeo
