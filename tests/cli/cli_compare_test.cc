// `certigeo compare` end to end on a tiny sweep: report files, the common-criterion invariant
// (certigeo never below a peer on certified trials) and bad options.
#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.h"

namespace {

namespace fs = std::filesystem;
using certigeo::testing::CliOut;
using certigeo::testing::RunCli;

std::string Slurp(const fs::path& p) {
  std::ifstream in(p);
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

TEST(CliCompare, SmallSweepWritesReportsAndNeverLosesWhenCertified) {
  const fs::path dir = fs::temp_directory_path() / "certigeo_cli_compare";
  fs::create_directories(dir);
  const fs::path md = dir / "c.md", csv = dir / "c.csv", svg = dir / "c.svg";
  const CliOut r = RunCli("compare --problem all --trials 2 --outliers 0.2,0.4 --n 16 "
                          "--time-limit 2 --json --out-md " + md.string() + " --out-csv " +
                          csv.string() + " --plot " + svg.string());
  // 0 (all certified) or 1 (some not certified) are honest outcomes; 3 is the bug we test for.
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  const auto begin = r.out.find('{');
  ASSERT_NE(begin, std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(begin, r.out.rfind('}') - begin + 1));
  ASSERT_EQ(j["trials"].size(), 3u * 2u * 1u);  // 3 problems x 2 ratios x ceil(2/2)
  int certified = 0;
  for (const auto& t : j["trials"]) {
    const auto& cg = t["methods"][0];
    EXPECT_EQ(cg["method"], "certigeo");
    EXPECT_GE(t["methods"].size(), 2u);
    if (!cg["certified"].get<bool>()) continue;
    ++certified;
    EXPECT_EQ(cg["inliers"], cg["upper_bound"]) << t.dump();
    // A peer may only beat a certified result outside the certified domain (absolute pose
    // camera-centre ball).
    for (const auto& m : t["methods"]) {
      if (!m["outside_certified_domain"].get<bool>()) {
        EXPECT_LE(m["inliers"], cg["inliers"]) << t.dump();
      }
    }
  }
  // The similarity module is complete: its trials must certify.
  for (const auto& t : j["trials"]) {
    if (t["problem"] == "similarity") {
      EXPECT_TRUE(t["methods"][0]["certified"].get<bool>()) << t.dump();
    }
  }
  EXPECT_GE(certified, 2);
  const std::string md_text = Slurp(md), csv_text = Slurp(csv), svg_text = Slurp(svg);
  EXPECT_NE(md_text.find("| outliers | method |"), std::string::npos) << md_text;
  EXPECT_NE(md_text.find("opengv"), std::string::npos);
  EXPECT_EQ(csv_text.rfind("problem,label,outlier_ratio", 0), 0u);
  EXPECT_EQ(std::count(csv_text.begin(), csv_text.end(), '\n'), 1 + 2 * (3 + 3 + 2));
  EXPECT_NE(svg_text.find("<svg"), std::string::npos);
  EXPECT_NE(svg_text.find("sim: certigeo"), std::string::npos);
  fs::remove_all(dir);
}

TEST(CliCompare, BadOptionsExitTwo) {
  EXPECT_EQ(RunCli("compare --problem nope").exit_code, 2);
  EXPECT_EQ(RunCli("compare --outliers 0.2,1.5 --trials 1").exit_code, 2);
  EXPECT_EQ(RunCli("compare --trials -1").exit_code, 2);
  EXPECT_EQ(RunCli("compare --n 3 --trials 1").exit_code, 2);
  EXPECT_EQ(RunCli("compare --epsilon 0 --trials 1").exit_code, 2);
  EXPECT_EQ(RunCli("compare --trials 0").exit_code, 2);
  EXPECT_EQ(RunCli("compare --trials 0 --strecha /nonexistent/dir").exit_code, 2);
}

TEST(CliCompare, StrechaSubsampleRuns) {
  const fs::path scene = fs::path(CERTIGEO_SHARED_DATA_DIR) / "strecha_Herz-Jesus-P8";
  if (!fs::exists(scene / "abs_pose")) GTEST_SKIP() << "no Strecha data at " << scene;
  const CliOut r = RunCli("compare --problem absolute_pose --trials 0 --strecha " + scene.string() +
                          " --strecha-cases 1 --strecha-abs-n 20 --time-limit 2 --json");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  const auto begin = r.out.find('{');
  ASSERT_NE(begin, std::string::npos) << r.out;
  const auto j = nlohmann::json::parse(r.out.substr(begin, r.out.rfind('}') - begin + 1));
  ASSERT_EQ(j["trials"].size(), 1u);
  const auto& t = j["trials"][0];
  EXPECT_EQ(t["n"], 20);
  // The peers find a pose close to the ground truth on real data.
  EXPECT_LT(t["methods"][1]["rot_err_deg"].get<double>(), 2.0) << t.dump();
}

}  // namespace
