// `certigeo solve` on relative_pose problem files: JSON contract, exit codes, bad input.
#include <cmath>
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

std::string RelativePoseExample() {
  return (fs::path(CERTIGEO_SOURCE_DIR) / "data/relative_pose/synthetic_n8_o15.json").string();
}

nlohmann::json LoadRelativePoseExample() {
  std::ifstream in(RelativePoseExample());
  return nlohmann::json::parse(in);
}

std::string WriteTemp(const std::string& name, const nlohmann::json& j) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << j.dump();
  return p.string();
}

TEST(CliRelativePose, JsonContractAndCertifiedExit) {
  const CliOut r = RunCli("solve " + RelativePoseExample() + " --json --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto problem = LoadRelativePoseExample();
  EXPECT_EQ(j["kind"], "relative_pose");
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["num_inliers"], j["upper_bound"]);
  EXPECT_GE(j["num_inliers"].get<int>(), j["ransac_inliers"].get<int>());
  for (const char* key : {"inliers", "num_points", "nodes", "time_s", "algebraic_errors",
                          "sampson_errors_px", "epsilon", "sdp_solves", "sdp_failures",
                          "message"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  // E = [t]x R and every reported inlier satisfies |f2' E f1| <= epsilon (recomputed here).
  {
    const auto& m = j["model"];
    double t[3], R[3][3], E[3][3];
    for (int a = 0; a < 3; ++a) {
      t[a] = m["t"][a];
      for (int b = 0; b < 3; ++b) {
        R[a][b] = m["R"][a][b];
        E[a][b] = m["E"][a][b];
      }
    }
    EXPECT_NEAR(std::sqrt(t[0] * t[0] + t[1] * t[1] + t[2] * t[2]), 1.0, 1e-9);
    const double S[3][3] = {{0, -t[2], t[1]}, {t[2], 0, -t[0]}, {-t[1], t[0], 0}};
    for (int a = 0; a < 3; ++a) {
      for (int b = 0; b < 3; ++b) {
        double v = 0.0;
        for (int k = 0; k < 3; ++k) v += S[a][k] * R[k][b];
        EXPECT_NEAR(v, E[a][b], 1e-9);
      }
    }
    auto bearing = [&](const char* px, const char* K, int i, double f[3]) {
      const double fx = problem[K][0][0], s = problem[K][0][1], cx = problem[K][0][2];
      const double fy = problem[K][1][1], cy = problem[K][1][2];
      const double v = problem[px][i][1].get<double>(), u = problem[px][i][0].get<double>();
      f[1] = (v - cy) / fy;
      f[0] = (u - cx - s * f[1]) / fx;
      f[2] = 1.0;
      const double n = std::sqrt(f[0] * f[0] + f[1] * f[1] + 1.0);
      for (int k = 0; k < 3; ++k) f[k] /= n;
    };
    for (int i : j["inliers"]) {
      double f1[3], f2[3];
      bearing("pixels1", "K1", i, f1);
      bearing("pixels2", "K2", i, f2);
      double res = 0.0;
      for (int a = 0; a < 3; ++a) {
        for (int b = 0; b < 3; ++b) res += f2[a] * E[a][b] * f1[b];
      }
      EXPECT_LE(std::abs(res), problem["epsilon"].get<double>() + 1e-12) << i;
    }
  }
}

TEST(CliRelativePose, HumanSummary) {
  const CliOut r = RunCli("solve " + RelativePoseExample() + " --threads 1");
  EXPECT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("proven maximum"), std::string::npos) << r.out;
}

TEST(CliRelativePose, TinyTimeLimitIsNotCertified) {
  const CliOut r = RunCli("solve " + RelativePoseExample() + " --json --time-limit 1e-6");
  // Either certified immediately (RANSAC + root) or honestly not: never a crash.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  const auto out = nlohmann::json::parse(r.out);
  if (r.exit_code == 1) {
    EXPECT_NE(out["status"], "optimal");
  }
  EXPECT_GE(out["upper_bound"].get<int>(), out["num_inliers"].get<int>());
}

TEST(CliRelativePose, BadInputExitsTwo) {
  nlohmann::json base = LoadRelativePoseExample();
  auto expect_bad = [](const std::string& file, const std::string& word) {
    const CliOut r = RunCli("solve " + file + " --json");
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find(word), std::string::npos) << r.out;
  };
  nlohmann::json few = base;
  few["pixels1"] = nlohmann::json::array({{1, 2}, {3, 4}});
  few["pixels2"] = nlohmann::json::array({{1, 2}, {3, 4}});
  expect_bad(WriteTemp("rp_few.json", few), "at least 5");
  nlohmann::json badk = base;
  badk["K1"] = nlohmann::json::array({{0, 0, 0}, {0, 0, 0}, {0, 0, 1}});
  expect_bad(WriteTemp("rp_badk.json", badk), "K1");
  nlohmann::json noeps = base;
  noeps.erase("epsilon");
  expect_bad(WriteTemp("rp_noeps.json", noeps), "epsilon");
  nlohmann::json badpx = base;
  badpx["pixels2"][0] = "x";
  expect_bad(WriteTemp("rp_badpx.json", badpx), "pixels2");
  nlohmann::json same = base;
  for (auto& p : same["pixels1"]) p = same["pixels1"][0];
  expect_bad(WriteTemp("rp_same.json", same), "identical");
  expect_bad(RelativePoseExample() + " --export-sdpa /tmp/rp_root.dat-s", "not support");
}

}  // namespace
