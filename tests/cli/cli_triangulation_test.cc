// `certigeo solve` on triangulation problems: JSON contract, exit codes, SDPA export.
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

// Four cameras looking down +z from centres c (R = I, t = -c), one outlier observation.
nlohmann::json Problem(const double Xz = 5.0) {
  const double X[3] = {0.1, 0.2, Xz};
  const double centers[4][2] = {{-1, 0}, {1, 0}, {0, 1}, {0.5, -1}};
  nlohmann::json j;
  j["kind"] = "triangulation";
  for (const auto& c : centers) {
    j["cameras"].push_back({{"K", {{800, 0, 320}, {0, 800, 240}, {0, 0, 1}}},
                            {"R", {{1, 0, 0}, {0, 1, 0}, {0, 0, 1}}},
                            {"t", {-c[0], -c[1], 0.0}}});
    const double x = X[0] - c[0], y = X[1] - c[1], z = X[2];
    j["observations"].push_back({800 * x / z + 320, 800 * y / z + 240});
  }
  j["observations"][3] = {10.0, 400.0};  // outlier
  j["observations"][0][0] = j["observations"][0][0].get<double>() + 0.7;  // a little noise
  j["threshold_px"] = 10;
  j["relaxation"] = "auto";
  return j;
}

fs::path Write(const nlohmann::json& j, const std::string& name) {
  const fs::path p = fs::temp_directory_path() / name;
  std::ofstream(p) << j.dump();
  return p;
}

TEST(CliTriangulation, CertifiedJsonContract) {
  const fs::path f = Write(Problem(), "certigeo_tri_ok.json");
  const CliOut r = RunCli("solve " + f.string() + " --json");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"point", "inliers", "cost", "lower_bound", "certified",
                          "relaxation_used", "eigenvalues", "time_s", "status", "gap",
                          "errors_px", "dual_certificate", "message"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_TRUE(j["certified"].get<bool>());
  EXPECT_EQ(j["status"], "certified");
  EXPECT_EQ(j["inliers"], nlohmann::json({0, 1, 2}));
  EXPECT_NEAR(j["point"][2].get<double>(), 5.0, 0.05);
  EXPECT_NEAR(j["cost"].get<double>(), j["lower_bound"].get<double>(),
              1e-5 * std::max(1.0, j["cost"].get<double>()));
  EXPECT_GT(j["cost"].get<double>(), 100.0);  // the outlier pays c = 10^2
  fs::remove(f);
}

TEST(CliTriangulation, ExportedSdpaIsTheSolvedRelaxation) {
  nlohmann::json pj = Problem();
  pj["relaxation"] = "rt";
  const fs::path f = Write(pj, "certigeo_tri_rt.json");
  const fs::path sdpa = fs::temp_directory_path() / "certigeo_tri_rt.dat-s";
  const CliOut r = RunCli("solve " + f.string() + " --json --export-sdpa " + sdpa.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  ASSERT_TRUE(j.contains("sdp_objective_scale"));
  const CliOut s = RunCli("sdp " + sdpa.string() + " --json");
  ASSERT_EQ(s.exit_code, 0) << s.out;
  const auto sj = nlohmann::json::parse(s.out);
  // SDPA's objective is -(relaxation optimum) / scale.
  const double bound = -sj["primal_objective"].get<double>() * j["sdp_objective_scale"].get<double>();
  EXPECT_NEAR(bound, j["lower_bound"].get<double>(), 1e-4 * j["lower_bound"].get<double>());
  fs::remove(f);
  fs::remove(sdpa);
}

TEST(CliTriangulation, BadInputExitsTwo) {
  nlohmann::json one = Problem();
  one["cameras"] = nlohmann::json::array({one["cameras"][0]});
  one["observations"] = nlohmann::json::array({one["observations"][0]});
  nlohmann::json rot = Problem();
  rot["cameras"][2]["R"] = {{1, 0, 0}, {0, 1, 0}, {0, 0, 3}};
  nlohmann::json K = Problem();
  K["cameras"][1]["K"][0][0] = -800;
  nlohmann::json rel = Problem();
  rel["relaxation"] = "lp";
  const std::pair<nlohmann::json, std::string> cases[] = {
      {one, "at least 2 views"}, {rot, "rotation"}, {K, "focal"}, {rel, "relaxation"},
      {Problem(-5.0), "behind every camera"}};
  int k = 0;
  for (const auto& [j, needle] : cases) {
    const fs::path f = Write(j, "certigeo_tri_bad" + std::to_string(k++) + ".json");
    const CliOut r = RunCli("solve " + f.string());
    EXPECT_EQ(r.exit_code, 2) << needle << ": " << r.out;
    EXPECT_NE(r.out.find(needle), std::string::npos) << r.out;
    fs::remove(f);
  }
  const fs::path nan = fs::temp_directory_path() / "certigeo_tri_nan.json";
  std::ofstream(nan) << R"({"kind": "triangulation", "cameras": [], "observations": [[NaN, 1]]})";
  EXPECT_EQ(RunCli("solve " + nan.string()).exit_code, 2);
  fs::remove(nan);
}

}  // namespace
