// `certigeo triangulate-model` on the bundled real example (data/triangulation/maupertuis_300):
// it runs, writes the model and a report consistent with its summary, and rejects bad input.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "tests/cli/cli_runner.h"

namespace certigeo::testing {
namespace {

namespace fs = std::filesystem;

const std::string kModel = std::string(CERTIGEO_SOURCE_DIR) + "/data/triangulation/maupertuis_300";

fs::path TempDir(const std::string& name) {
  const fs::path dir = fs::temp_directory_path() / ("certigeo_cli_tri_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  return dir;
}

std::vector<std::string> Lines(const fs::path& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  for (std::string l; std::getline(in, l);) lines.push_back(l);
  return lines;
}

std::vector<std::string> Split(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string f; std::getline(ss, f, ',');) out.push_back(f);
  if (!s.empty() && s.back() == ',') out.push_back("");
  return out;
}

TEST(CliTriangulateModel, BundledExampleWritesAConsistentReport) {
  const fs::path out = TempDir("csv");
  const CliOut r = RunCli("triangulate-model --model " + kModel + " --out " + out.string() +
                          " --min-track-length 3 --threads 2 --quiet --json");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  const nlohmann::json s = nlohmann::json::parse(r.out);
  EXPECT_EQ(s["tracks"], 300);
  EXPECT_EQ(s["skipped"], 61);  // the 2-view tracks, below --min-track-length
  EXPECT_EQ(s["format"], "text");
  EXPECT_EQ(r.exit_code == 0, s["not_certified"] == 0);
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt"}) EXPECT_TRUE(fs::exists(out / f));

  const std::vector<std::string> rows = Lines(out / "report.csv");
  ASSERT_EQ(rows.size(), 301u);
  EXPECT_EQ(rows[0].rfind("point3D_id,status,certified,", 0), 0u);
  int certified = 0, skipped = 0;
  for (std::size_t i = 1; i < rows.size(); ++i) {
    const std::vector<std::string> f = Split(rows[i]);
    ASSERT_EQ(f.size(), 11u) << rows[i];
    if (f[1] == "skipped") {
      ++skipped;
      EXPECT_EQ(f[3], "2");
      continue;
    }
    if (f[2] != "true") continue;
    ++certified;
    const double cost = std::stod(f[6]), bound = std::stod(f[7]);
    EXPECT_GE(std::stoi(f[4]), 2) << rows[i];            // at least two inliers
    EXPECT_LE(bound, cost + 1e-6 * std::max(1.0, cost));  // a bound, and a tight one
    EXPECT_NEAR(cost, bound, 1e-4 * std::max(1.0, cost)) << rows[i];
  }
  EXPECT_EQ(certified, s["certified"]);
  EXPECT_EQ(skipped, 61);
  EXPECT_GT(certified, 200);  // real, clean tracks: nearly all certify
  fs::remove_all(out);
}

TEST(CliTriangulateModel, JsonlReportAndRoundTrip) {
  const fs::path out = TempDir("jsonl");
  const CliOut r = RunCli("triangulate-model --model " + kModel + " --out " + out.string() +
                          " --max-tracks 40 --jsonl --quiet");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  const std::vector<std::string> rows = Lines(out / "report.jsonl");
  ASSERT_EQ(rows.size(), 40u);
  for (const std::string& row : rows) {
    const nlohmann::json j = nlohmann::json::parse(row);
    EXPECT_TRUE(j.contains("point3D_id") && j.contains("certified") && j.contains("inlier_image_ids"));
  }
  // Written back as text (the input's format), it reads again: run on the output model.
  const CliOut again = RunCli("triangulate-model --model " + out.string() + " --max-tracks 5 --quiet");
  EXPECT_NE(again.exit_code, 2) << again.out;
  fs::remove_all(out);
}

// --track selects points by id, --export-problems writes them as `certigeo solve` files, and
// solving such a file alone gives the same answer as the model run.
TEST(CliTriangulateModel, SelectedTracksExportAndResolveAlone) {
  const fs::path out = TempDir("export");
  const fs::path problems = out / "problems";
  const CliOut r = RunCli("triangulate-model --model " + kModel + " --out " + out.string() +
                          " --track 4 --track 10 --export-problems " + problems.string() +
                          " --jsonl --quiet --json");
  ASSERT_TRUE(r.exit_code == 0 || r.exit_code == 1) << r.out;
  EXPECT_EQ(nlohmann::json::parse(r.out)["tracks"], 2);
  const std::vector<std::string> rows = Lines(out / "report.jsonl");
  ASSERT_EQ(rows.size(), 2u);
  for (const std::string& row : rows) {
    const nlohmann::json j = nlohmann::json::parse(row);
    const std::string id = std::to_string(j["point3D_id"].get<int>());
    const fs::path file = problems / ("point_" + id + ".json");
    ASSERT_TRUE(fs::exists(file)) << file;
    const CliOut solved = RunCli("solve " + file.string() + " --json");
    ASSERT_NE(solved.exit_code, 2) << solved.out;
    const nlohmann::json a = nlohmann::json::parse(solved.out);
    EXPECT_EQ(a["certified"], j["certified"]) << id;
    EXPECT_NEAR(a["cost"].get<double>(), j["cost"].get<double>(),
                1e-6 * std::max(1.0, j["cost"].get<double>()))
        << id;
  }
  EXPECT_EQ(RunCli("triangulate-model --model " + kModel + " --track 999999 --quiet").exit_code, 2);
  fs::remove_all(out);
}

TEST(CliTriangulateModel, BadInputExitsTwo) {
  EXPECT_EQ(RunCli("triangulate-model --model /nonexistent/model --quiet").exit_code, 2);
  EXPECT_EQ(RunCli("triangulate-model --model " + kModel + " --relaxation bogus").exit_code, 2);
  EXPECT_EQ(RunCli("triangulate-model --model " + kModel + " --threshold-px -1").exit_code, 2);
  EXPECT_EQ(RunCli("triangulate-model --quiet").exit_code, 2);  // no input at all
  const CliOut r = RunCli("triangulate-model --strecha /nonexistent --quiet");
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_NE(r.out.find("tracks.txt"), std::string::npos) << r.out;
}

}  // namespace
}  // namespace certigeo::testing
