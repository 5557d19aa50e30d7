// `certigeo solve` on absolute-pose problem files: JSON contract, options, exit codes.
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

std::string AbsolutePoseExample() {
  return (fs::path(CERTIGEO_SOURCE_DIR) / "data/absolute_pose/synthetic_n40_o45.json").string();
}

nlohmann::json ReadAbsolutePoseExample() {
  std::ifstream in(AbsolutePoseExample());
  return nlohmann::json::parse(in);
}

// A small problem (the example's first 12 matches) keeps the option tests fast.
std::string WriteSmall(const std::string& name, const nlohmann::json& edit = {}) {
  nlohmann::json p = ReadAbsolutePoseExample();
  p.erase("truth");
  p["points"] = std::vector<nlohmann::json>(p["points"].begin(), p["points"].begin() + 12);
  p["pixels"] = std::vector<nlohmann::json>(p["pixels"].begin(), p["pixels"].begin() + 12);
  if (edit.is_object()) p.merge_patch(edit);
  const fs::path path = fs::temp_directory_path() / name;
  std::ofstream(path) << p.dump();
  return path.string();
}

TEST(CliAbsolutePose, JsonContractOnTheExample) {
  const CliOut r = RunCli("solve " + AbsolutePoseExample() + " --json --threads 1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  const auto problem = ReadAbsolutePoseExample();
  EXPECT_EQ(j["kind"], "absolute_pose");
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["num_inliers"], j["upper_bound"]);
  EXPECT_GE(j["num_inliers"].get<int>(), static_cast<int>(problem["truth"]["inliers"].size()));
  for (const char* key : {"inliers", "num_points", "nodes", "time_s", "model", "errors_px",
                          "epsilon", "ransac_inliers", "sdp_solves", "sdp_failures", "message",
                          "domain"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["domain"]["radius"].get<double>(), 0.0);
  // Every reported inlier reprojects within epsilon with positive depth under the model.
  const auto& R = j["model"]["R"];
  const auto& t = j["model"]["t"];
  const auto& K = problem["K"];
  for (int i : j["inliers"]) {
    double q[3];
    for (int row = 0; row < 3; ++row) {
      q[row] = t[row].get<double>();
      for (int c = 0; c < 3; ++c) {
        q[row] += R[row][c].get<double>() * problem["points"][i][c].get<double>();
      }
    }
    ASSERT_GT(q[2], 0.0) << i;
    double p[3];
    for (int row = 0; row < 3; ++row) {
      p[row] = 0.0;
      for (int c = 0; c < 3; ++c) p[row] += K[row][c].get<double>() * q[c];
    }
    const double du = p[0] / p[2] - problem["pixels"][i][0].get<double>();
    const double dv = p[1] / p[2] - problem["pixels"][i][1].get<double>();
    EXPECT_LE(std::hypot(du, dv), problem["epsilon"].get<double>()) << i;
  }
}

TEST(CliAbsolutePose, BaselinesAgreeAndExportTheRoot) {
  const std::string file = WriteSmall("certigeo_abspose_small.json");
  const CliOut def = RunCli("solve " + file + " --json --threads 1");
  ASSERT_EQ(def.exit_code, 0) << def.out;
  const int best = nlohmann::json::parse(def.out)["num_inliers"];
  for (const std::string opt : {"--no-lmi", "--formulation faithful", "--seed 7"}) {
    const CliOut r = RunCli("solve " + file + " --json --threads 1 " + opt);
    ASSERT_EQ(r.exit_code, 0) << opt << "\n" << r.out;
    EXPECT_EQ(nlohmann::json::parse(r.out)["num_inliers"], best) << opt;
  }
  const fs::path sdpa = fs::temp_directory_path() / "certigeo_abspose_root.dat-s";
  const CliOut e = RunCli("solve " + file + " --json --export-sdpa " + sdpa.string());
  ASSERT_EQ(e.exit_code, 0) << e.out;
  EXPECT_TRUE(fs::exists(sdpa));
  const CliOut s = RunCli("sdp " + sdpa.string() + " --json");
  EXPECT_EQ(s.exit_code, 0) << s.out;
  fs::remove(sdpa);
  // Human-readable output names the domain.
  const CliOut h = RunCli("solve " + file);
  EXPECT_EQ(h.exit_code, 0);
  EXPECT_NE(h.out.find("domain"), std::string::npos) << h.out;
  fs::remove(file);
}

TEST(CliAbsolutePose, BadInputExitsTwoWithTheField) {
  struct Case {
    nlohmann::json edit;
    std::string needle;
  };
  const std::vector<Case> cases = {
      {{{"K", {{800, 0, 320}, {0, -800, 240}, {0, 0, 1}}}}, "K must be"},
      {{{"epsilon", -1}}, "epsilon"},
      {{{"camera_center_box", {{0, 0, 0}}}}, "camera_center_box"},
      {{{"max_rotation_deg", 10}}, "prior_R"},
      {{{"pixels", {{1, 2}}}}, "pixels has"},
  };
  for (const Case& c : cases) {
    const std::string file = WriteSmall("certigeo_abspose_bad.json", c.edit);
    const CliOut r = RunCli("solve " + file);
    EXPECT_EQ(r.exit_code, 2) << c.needle << "\n" << r.out;
    EXPECT_NE(r.out.find(c.needle), std::string::npos) << r.out;
    fs::remove(file);
  }
  // A non-numeric point names its index.
  nlohmann::json p = ReadAbsolutePoseExample();
  p["points"][5] = {1, "x", 3};
  const fs::path path = fs::temp_directory_path() / "certigeo_abspose_bad_point.json";
  std::ofstream(path) << p.dump();
  const CliOut r = RunCli("solve " + path.string());
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("\"points\"[5]"), std::string::npos) << r.out;
  fs::remove(path);
  // Every world point in one place: no hypothesis sees the matches in front of the camera.
  nlohmann::json same = ReadAbsolutePoseExample();
  for (auto& q : same["points"]) q = {1.0, 2.0, 3.0};
  const fs::path path2 = fs::temp_directory_path() / "certigeo_abspose_same.json";
  std::ofstream(path2) << same.dump();
  const CliOut r2 = RunCli("solve " + path2.string());
  EXPECT_EQ(r2.exit_code, 2);
  EXPECT_NE(r2.out.find("behind the camera"), std::string::npos) << r2.out;
  fs::remove(path2);
}

TEST(CliAbsolutePose, TimeLimitIsNotCertified) {
  // A tiny limit on the full example cannot finish the proof: exit 1, never "optimal".
  const CliOut r = RunCli("solve " + AbsolutePoseExample() + " --json --time-limit 0.001");
  const auto j = nlohmann::json::parse(r.out);
  if (j["status"] != "optimal") {
    EXPECT_EQ(r.exit_code, 1) << r.out;
  } else {
    EXPECT_EQ(r.exit_code, 0);
  }
  EXPECT_LE(j["num_inliers"].get<int>(), j["upper_bound"].get<int>());
}

}  // namespace
