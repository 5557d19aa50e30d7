#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "io/strecha.h"
#include "tests/io/test_util.h"

namespace certigeo::io {
namespace {

using testing::SharedData;
using testing::TempDir;
using testing::WriteText;

const char* kGood =
    "2759.48 0 1520.69 \n0 2764.16 1006.81 \n0 0 1 \n0 0 0\n"
    "0.450927 -0.0945642 -0.887537 \n-0.892535 -0.0401974 -0.449183 \n0.00679989 0.994707 -0.102528 \n"
    "-7.28137 -7.57667 0.204446 \n3072 2048\n";

TEST(Strecha, ParsesCameraFile) {
  TempDir tmp;
  WriteText(tmp.File("0000.jpg.camera"), kGood);
  auto c = ReadStrechaCamera(tmp.File("0000.jpg.camera"));
  ASSERT_TRUE(c.ok()) << c.error();
  EXPECT_DOUBLE_EQ(c->K(0, 0), 2759.48);
  EXPECT_DOUBLE_EQ(c->K(1, 2), 1006.81);
  EXPECT_DOUBLE_EQ(c->world_from_camera(2, 1), 0.994707);
  EXPECT_DOUBLE_EQ(c->center(0), -7.28137);
  EXPECT_EQ(c->width, 3072u);
  EXPECT_EQ(c->height, 2048u);
  // The centre maps to the camera origin under the world-to-camera pose.
  EXPECT_LT((c->RotationWorldToCamera() * c->center + c->TranslationWorldToCamera()).norm(), 1e-12);
}

TEST(Strecha, Errors) {
  TempDir tmp;
  auto expect = [&](const std::string& text, const std::string& what) {
    WriteText(tmp.File("c.camera"), text);
    auto r = ReadStrechaCamera(tmp.File("c.camera"));
    ASSERT_FALSE(r.ok()) << what;
    EXPECT_NE(r.error().find(what), std::string::npos) << r.error();
  };
  std::string s = kGood;
  expect(s.substr(0, s.rfind("3072")), "c.camera:8: expected 9 data lines");
  expect(s + "1 2\n", "c.camera:10: unexpected data");
  expect("2759.48 0\n" + s.substr(s.find('\n') + 1), "c.camera:1: data line 1 needs 3 values, has 2");
  std::string nan = s;
  nan.replace(nan.find("1520.69"), 7, "nan");
  expect(nan, "c.camera:1: 'nan' is not a finite number");
  std::string notrot = s;
  notrot.replace(notrot.find("0.450927"), 8, "0.9");
  expect(notrot, "is not a rotation");
  std::string size = s;
  size.replace(size.find("3072"), 4, "-5");
  expect(size, "width/height");
  auto missing = ReadStrechaCamera(tmp.File("none.camera"));
  ASSERT_FALSE(missing.ok());
  EXPECT_NE(missing.error().find("file not found"), std::string::npos);
}

// The shared pairs/IIII_JJJJ_gt.txt files were derived from these cameras: X_j = R X_i + t.
TEST(Strecha, FountainCamerasMatchDerivedRelativePoses) {
  const std::string base = SharedData("strecha_fountain-P11");
  if (!std::filesystem::exists(base)) GTEST_SKIP() << "shared data not found: " << base;
  int checked = 0;
  for (const auto& entry : std::filesystem::directory_iterator(base + "/pairs")) {
    const std::string name = entry.path().filename().string();
    if (name.size() != 16 || name.substr(9) != "_gt.txt") continue;  // IIII_JJJJ_gt.txt
    const std::string i = name.substr(0, 4), j = name.substr(5, 4);
    auto ci = ReadStrechaCamera(base + "/gt_dense_cameras/" + i + ".jpg.camera");
    auto cj = ReadStrechaCamera(base + "/gt_dense_cameras/" + j + ".jpg.camera");
    ASSERT_TRUE(ci.ok()) << ci.error();
    ASSERT_TRUE(cj.ok()) << cj.error();
    const Eigen::Matrix3d Ri = ci->RotationWorldToCamera(), Rj = cj->RotationWorldToCamera();
    EXPECT_LT((Ri.transpose() * Ri - Eigen::Matrix3d::Identity()).norm(), 1e-12);
    EXPECT_LT((Ri - ci->world_from_camera.transpose()).norm(), 1e-5);
    const Eigen::Matrix3d R = Rj * Ri.transpose();
    const Eigen::Vector3d t = cj->TranslationWorldToCamera() - R * ci->TranslationWorldToCamera();
    // Rows 7-9 of the gt file are R, row 10 is t.
    std::ifstream in(entry.path());
    std::string line;
    std::vector<std::vector<double>> rows;
    while (std::getline(in, line)) {
      if (line.empty() || line[0] == '#') continue;
      std::stringstream ss(line);
      std::vector<double> r;
      double x;
      while (ss >> x) r.push_back(x);
      rows.push_back(r);
    }
    ASSERT_GE(rows.size(), 10u) << name;
    for (int r = 0; r < 3; ++r) {
      for (int c = 0; c < 3; ++c) EXPECT_NEAR(R(r, c), rows[6 + r][c], 1e-5) << name;
      // The gt files were made from orthonormalised R (raw R^T gives ~1.5e-5 m differences).
      EXPECT_NEAR(t(r), rows[9][r], 2e-6) << name;
    }
    EXPECT_TRUE(ci->K.isApprox(cj->K));
    ++checked;
  }
  EXPECT_GE(checked, 10);
}

}  // namespace
}  // namespace certigeo::io
