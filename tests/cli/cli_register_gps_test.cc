// `certigeo register-gps` on the bundled Strecha-derived example (data/strecha_fountain_gps,
// made by scripts/make_gps_example.py with a known similarity and 3 wrong fixes).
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


const fs::path kData = fs::path(CERTIGEO_SOURCE_DIR) / "data" / "strecha_fountain_gps";

TEST(CliRegisterGps, RecoversTheKnownTransformAndRejectsWrongFixes) {
  const fs::path out = fs::temp_directory_path() / "certigeo_reg_out";
  fs::remove_all(out);
  const CliOut r = RunCli("register-gps --model " + (kData / "model").string() + " --gps " +
                       (kData / "gps.csv").string() + " --epsilon 1.5 --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const auto j = nlohmann::json::parse(r.out);
  std::ifstream in(kData / "truth.json");
  const auto truth = nlohmann::json::parse(in);
  EXPECT_EQ(j["status"], "optimal");
  EXPECT_EQ(j["inliers"], truth["true_fixes"]);
  EXPECT_EQ(j["upper_bound"], j["num_inliers"]);
  EXPECT_NEAR(j["model"]["scale"].get<double>(), truth["scale"].get<double>(),
              0.03 * truth["scale"].get<double>());
  for (int i : j["inliers"]) EXPECT_LE(j["images"][i]["residual_m"].get<double>(), 1.5);
  for (int i : truth["wrong_fixes"]) EXPECT_FALSE(j["images"][i]["inlier"].get<bool>());
  // The transformed model and the report were written.
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin", "registration.json"}) {
    EXPECT_TRUE(fs::exists(out / f)) << f;
  }
  fs::remove_all(out);
}

TEST(CliRegisterGps, BadInputsExitTwo) {
  const fs::path dir = fs::temp_directory_path();
  const fs::path unknown = dir / "cg_gps_unknown.csv";
  std::ofstream(unknown) << "image_name,latitude,longitude,altitude\nnot_an_image.jpg,46.5,6.5,400\n";
  const fs::path malformed = dir / "cg_gps_bad.csv";
  std::ofstream(malformed) << "0000.jpg,46.5,abc,400\n";
  const std::string model = (kData / "model").string();
  for (const fs::path& gps : {unknown, malformed}) {
    const CliOut r = RunCli("register-gps --model " + model + " --gps " + gps.string());
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_FALSE(r.out.empty());
    fs::remove(gps);
  }
  EXPECT_EQ(RunCli("register-gps --model /nonexistent --gps " + (kData / "gps.csv").string())
                .exit_code,
            2);
}

}  // namespace
