// `certigeo solve` end to end on the bundled similarity example: JSON contract, exit codes.
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using certigeo::testing::CliOut;
using certigeo::testing::RunCli;


std::string SimilarityExample() {
  return (fs::path(CERTIGEO_SOURCE_DIR) / "data/similarity/synthetic_n50_o75.json").string();
}

TEST(CliSolve, SimilarityJsonContract) {
  const CliOut r = RunCli("solve " + SimilarityExample() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::ifstream in(SimilarityExample());
  const auto problem = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["inliers"], problem["truth"]["inliers"]);
  EXPECT_EQ(j["num_inliers"], j["upper_bound"]);
  for (const char* key : {"nodes", "time_s", "model"}) EXPECT_TRUE(j.contains(key)) << key;
  EXPECT_EQ(j["model"]["R"].size(), 3u);
  // Every reported inlier is within epsilon of the reported model.
  const double s = j["model"]["scale"];
  for (int i : j["inliers"]) {
    double sq = 0.0;
    for (int row = 0; row < 3; ++row) {
      double x = j["model"]["t"][row].get<double>();
      for (int c = 0; c < 3; ++c) {
        x += s * j["model"]["R"][row][c].get<double>() * problem["source"][i][c].get<double>();
      }
      const double d = x - problem["target"][i][row].get<double>();
      sq += d * d;
    }
    EXPECT_LE(std::sqrt(sq), problem["epsilon"].get<double>()) << i;
  }
}

TEST(CliSolve, ExportsTheRootRelaxation) {
  const fs::path out = fs::temp_directory_path() / "certigeo_root.dat-s";
  const CliOut r = RunCli("solve " + SimilarityExample() + " --json --export-sdpa " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const CliOut s = RunCli("sdp " + out.string() + " --json");
  EXPECT_EQ(s.exit_code, 0) << s.out;
  fs::remove(out);
}

TEST(CliSolve, BadProblemFilesExitTwo) {
  const fs::path dir = fs::temp_directory_path();
  const auto write = [&](const std::string& name, const std::string& text) {
    std::ofstream(dir / name) << text;
    return (dir / name).string();
  };
  const std::vector<std::string> bad = {
      write("cg_bad1.json", "{not json"),
      write("cg_bad2.json", R"({"kind": "teleportation"})"),
      write("cg_bad3.json", R"({"kind": "similarity", "source": [[0,0,0],[1,0,0]],
                                "target": [[0,0,0],[1,0,0]], "epsilon": 0.1})"),
      write("cg_bad4.json", R"({"kind": "similarity", "source": [[0,0,0],[1,0,0],[0,1,0]],
                                "target": [[0,0,0],[1,0,0]], "epsilon": 0.1})"),
      write("cg_bad5.json", R"({"kind": "similarity", "source": [[0,0,0],[1,0,0],[2,0,0]],
                                "target": [[0,0,0],[1,0,0],[2,0,0]], "epsilon": 0.1})"),
      write("cg_bad6.json", R"({"kind": "similarity", "source": [[0,0,0],[1,0,0],[0,1,0]],
                                "target": [[0,0,0],[1,0,0],[0,1,0]], "epsilon": -1})"),
  };
  for (const auto& f : bad) {
    const CliOut r = RunCli("solve " + f);
    EXPECT_EQ(r.exit_code, 2) << f << ": " << r.out;
    EXPECT_FALSE(r.out.empty());
    fs::remove(f);
  }
  EXPECT_EQ(RunCli("solve /nonexistent.json").exit_code, 2);
}

}  // namespace
