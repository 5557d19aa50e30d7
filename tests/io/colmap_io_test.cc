#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <limits>
#include <random>
#include <sstream>

#include "io/colmap_io.h"
#include "io/colmap_model.h"
#include "tests/io/test_util.h"

namespace certigeo::io {
namespace {

namespace fs = std::filesystem;
using testing::ReadAll;
using testing::SharedData;
using testing::TempDir;
using testing::WriteText;

const std::string kMaupertuis = "kapture_maupertuis_colmap/sparse";

#define SKIP_IF_NO_SHARED_DATA(rel)                                                            \
  if (!fs::exists(SharedData(rel))) {                                                          \
    GTEST_SKIP() << "shared data not found: " << SharedData(rel) << " (needs ../shared/data)"; \
  }

// Normalised image coordinates (x/z, y/z) and depth of X in `image`.
Eigen::Vector3d Project(const ColmapImage& image, const Eigen::Vector3d& X) {
  const Eigen::Vector3d c = WorldToCamera(image, X);
  return {c.x() / c.z(), c.y() / c.z(), c.z()};
}

// ---------------------------------------------------------------------------------------------
// Real data: kapture "maupertuis" COLMAP text model.

TEST(ColmapRealData, ReadsMaupertuisCounts) {
  SKIP_IF_NO_SHARED_DATA(kMaupertuis);
  auto m = ReadColmapModel(SharedData(kMaupertuis));
  ASSERT_TRUE(m.ok()) << m.error();
  ASSERT_EQ(m->cameras.size(), 1u);
  const auto& cam = m->cameras.at(1);
  EXPECT_EQ(cam.model_id, static_cast<int>(CameraModelId::kSimplePinhole));
  EXPECT_EQ(cam.width, 1919u);
  EXPECT_EQ(cam.height, 1079u);
  EXPECT_EQ(cam.params, (std::vector<double>{1847.53, 959.5, 539.5}));
  EXPECT_EQ(m->images.size(), 4u);
  EXPECT_EQ(m->points3D.size(), 1039u);
  // Header: "mean observations per image: 838.75", "mean track length: 3.22907".
  std::size_t obs = 0, track = 0;
  for (const auto& [id, im] : m->images) {
    for (const auto& p : im.points2D) obs += p.point3D_id >= 0 ? 1 : 0;
  }
  for (const auto& [id, pt] : m->points3D) track += pt.track.size();
  EXPECT_EQ(obs, 3355u);  // 4 * 838.75
  EXPECT_EQ(track, obs);  // every observation with a point id is in exactly one track
  EXPECT_NEAR(static_cast<double>(track) / 1039.0, 3.22907, 1e-5);
  const auto& im4 = m->images.at(4);
  EXPECT_EQ(im4.name, "03.jpg");
  EXPECT_EQ(im4.camera_id, 1u);
  EXPECT_DOUBLE_EQ(im4.qvec(0), 0.860298);
  EXPECT_DOUBLE_EQ(im4.tvec(2), 4.3645);
  const auto& p708 = m->points3D.at(708);
  EXPECT_DOUBLE_EQ(p708.xyz.x(), -2.39675);
  EXPECT_EQ(p708.rgb, (std::array<std::uint8_t, 3>{57, 57, 49}));
  EXPECT_EQ(p708.track.size(), 4u);
  EXPECT_EQ(p708.track[0], (ColmapTrackElement{2, 4561}));
}

// Checks the pose convention: x_cam = R(q) X + t, q = (w, x, y, z), with COLMAP pixels.
TEST(ColmapRealData, ObservationsReprojectWithStoredPoses) {
  SKIP_IF_NO_SHARED_DATA(kMaupertuis);
  auto m = ReadColmapModel(SharedData(kMaupertuis));
  ASSERT_TRUE(m.ok()) << m.error();
  const auto& k = m->cameras.at(1).params;  // f, cx, cy
  std::vector<double> err;
  for (const auto& [id, pt] : m->points3D) {
    for (const auto& el : pt.track) {
      const auto& im = m->images.at(el.image_id);
      ASSERT_EQ(im.points2D[el.point2D_idx].point3D_id, static_cast<std::int64_t>(id));
      const Eigen::Vector3d p = Project(im, pt.xyz);
      EXPECT_GT(p.z(), 0.0);
      const Eigen::Vector2d px(k[0] * p.x() + k[1], k[0] * p.y() + k[2]);
      err.push_back((px - im.points2D[el.point2D_idx].xy).norm());
    }
  }
  std::sort(err.begin(), err.end());
  EXPECT_LT(err[err.size() / 2], 1.0) << "median reprojection error (px)";
  EXPECT_LT(err.back(), 10.0) << "max reprojection error (px)";
}

TEST(ColmapRealData, TextBinaryTextRoundTripIsIdentical) {
  SKIP_IF_NO_SHARED_DATA(kMaupertuis);
  auto m = ReadColmapModelText(SharedData(kMaupertuis));
  ASSERT_TRUE(m.ok()) << m.error();
  TempDir tmp;
  const std::string bin = tmp.Sub("bin"), txt = tmp.Sub("txt"), txt2 = tmp.Sub("txt2");
  ASSERT_TRUE(WriteColmapModel(*m, bin, ColmapFormat::kBinary).ok());
  auto mb = ReadColmapModelBinary(bin);
  ASSERT_TRUE(mb.ok()) << mb.error();
  EXPECT_TRUE(*mb == *m);
  auto st = WriteColmapModel(*mb, txt, ColmapFormat::kText);
  ASSERT_TRUE(st.ok()) << st.error();
  auto mt = ReadColmapModelText(txt);
  ASSERT_TRUE(mt.ok()) << mt.error();
  EXPECT_TRUE(*mt == *m);
  // Writing again gives byte-identical files (text and binary).
  ASSERT_TRUE(WriteColmapModel(*mt, txt2, ColmapFormat::kText).ok());
  ASSERT_TRUE(WriteColmapModel(*mt, txt2, ColmapFormat::kBinary).ok());
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt"}) {
    EXPECT_EQ(ReadAll(txt + "/" + f), ReadAll(txt2 + "/" + f)) << f;
  }
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) {
    EXPECT_EQ(ReadAll(bin + "/" + f), ReadAll(txt2 + "/" + f)) << f;
  }
  // Binary sizes follow the documented layout exactly.
  std::size_t obs = 0, track = 0, names = 0;
  for (const auto& [id, im] : m->images) {
    obs += im.points2D.size();
    names += im.name.size() + 1;
  }
  for (const auto& [id, pt] : m->points3D) track += pt.track.size();
  EXPECT_EQ(fs::file_size(bin + "/cameras.bin"), 8u + 24u + 3u * 8u);
  EXPECT_EQ(fs::file_size(bin + "/images.bin"), 8u + m->images.size() * (4 + 56 + 4 + 8) + names + obs * 24);
  EXPECT_EQ(fs::file_size(bin + "/points3D.bin"), 8u + m->points3D.size() * (8 + 24 + 3 + 8 + 8) + track * 8);
}

TEST(ColmapRealData, SimilarityKeepsObservationsConsistent) {
  SKIP_IF_NO_SHARED_DATA(kMaupertuis);
  auto m = ReadColmapModel(SharedData(kMaupertuis));
  ASSERT_TRUE(m.ok()) << m.error();
  ColmapModel moved = *m;
  const Eigen::Matrix3d R = Eigen::AngleAxisd(2.0, Eigen::Vector3d(1, -2, 0.5).normalized()).toRotationMatrix();
  ASSERT_TRUE(ApplySimilarity(&moved, 3.7, R, Eigen::Vector3d(100, -20, 7)).ok());
  for (const auto& [id, pt] : m->points3D) {
    for (const auto& el : pt.track) {
      const Eigen::Vector3d a = Project(m->images.at(el.image_id), pt.xyz);
      const Eigen::Vector3d b = Project(moved.images.at(el.image_id), moved.points3D.at(id).xyz);
      EXPECT_NEAR(a.x(), b.x(), 1e-12);
      EXPECT_NEAR(a.y(), b.y(), 1e-12);
      EXPECT_NEAR(3.7 * a.z(), b.z(), 1e-9);  // depths scale by s
    }
  }
}

// ---------------------------------------------------------------------------------------------
// Synthetic models.

ColmapModel MakeSyntheticModel(unsigned seed, int num_images, int num_points) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  ColmapModel m;
  ColmapCamera cam;
  cam.camera_id = 3;
  cam.model_id = static_cast<int>(CameraModelId::kPinhole);
  cam.width = 640;
  cam.height = 480;
  cam.params = {500.0, 510.0, 320.0, 240.0};
  m.cameras[3] = cam;
  ColmapCamera cam2 = cam;
  cam2.camera_id = 7;
  cam2.model_id = static_cast<int>(CameraModelId::kOpenCV);
  cam2.params = {400, 401, 300, 200, 0.01, -0.002, 1e-4, -2e-4};
  m.cameras[7] = cam2;
  for (int p = 0; p < num_points; ++p) {
    ColmapPoint3D pt;
    pt.point3D_id = static_cast<std::uint64_t>(10 + 3 * p);
    pt.xyz = Eigen::Vector3d(2 * u(rng), 2 * u(rng), 2 * u(rng));
    pt.rgb = {static_cast<std::uint8_t>(p % 256), 17, 255};
    pt.error = 0.25 + 0.01 * p;
    m.points3D[pt.point3D_id] = pt;
  }
  for (int i = 0; i < num_images; ++i) {
    ColmapImage im;
    im.image_id = static_cast<std::uint32_t>(1 + 2 * i);
    im.camera_id = i % 2 ? 7 : 3;
    im.name = "img_" + std::to_string(i) + ".png";
    Eigen::Quaterniond q(Eigen::AngleAxisd(0.3 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()));
    im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
    // Camera about 8 units in front of the cloud: t = R * (-C) with C ~ (0, 0, -8) in camera-aligned terms.
    im.tvec = Eigen::Vector3d(0.5 * u(rng), 0.5 * u(rng), 8.0 + u(rng));
    for (auto& [pid, pt] : m.points3D) {
      if (u(rng) < -0.3) continue;  // not every point in every image
      const Eigen::Vector3d c = WorldToCamera(im, pt.xyz);
      ColmapPoint2D obs;
      obs.xy = Eigen::Vector2d(500 * c.x() / c.z() + 320, 510 * c.y() / c.z() + 240);
      obs.point3D_id = static_cast<std::int64_t>(pid);
      pt.track.push_back({im.image_id, static_cast<std::uint32_t>(im.points2D.size())});
      im.points2D.push_back(obs);
    }
    im.points2D.push_back({Eigen::Vector2d(1.5, 2.25), -1});  // untriangulated keypoint
    m.images[im.image_id] = im;
  }
  // An image without any observation (empty POINTS2D line in text).
  ColmapImage empty;
  empty.image_id = 1000;
  empty.camera_id = 3;
  empty.name = "dir with space/empty.jpg";
  m.images[empty.image_id] = empty;
  return m;
}

TEST(ColmapSynthetic, RoundTripBothFormats) {
  const ColmapModel m = MakeSyntheticModel(1, 5, 40);
  ASSERT_TRUE(ValidateModel(m, "synthetic").ok()) << ValidateModel(m, "synthetic").error();
  TempDir tmp;
  for (auto fmt : {ColmapFormat::kText, ColmapFormat::kBinary}) {
    const std::string dir = tmp.Sub(fmt == ColmapFormat::kText ? "t" : "b");
    auto st = WriteColmapModel(m, dir, fmt);
    ASSERT_TRUE(st.ok()) << st.error();
    auto r = ReadColmapModel(dir);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_TRUE(*r == m) << (fmt == ColmapFormat::kText ? "text" : "binary");
    EXPECT_EQ(r->images.at(1000).name, "dir with space/empty.jpg");
    EXPECT_TRUE(r->images.at(1000).points2D.empty());
  }
}

TEST(ColmapSynthetic, AllCameraModelsRoundTrip) {
  ColmapModel m;
  for (int id = 0; id < 12; ++id) {
    ColmapCamera c;
    c.camera_id = static_cast<std::uint32_t>(id + 1);
    c.model_id = id;
    c.width = 100 + static_cast<std::uint64_t>(id);
    c.height = 50;
    const int n = *CameraModelNumParams(id);
    for (int k = 0; k < n; ++k) c.params.push_back(0.1 * k + 1.0 / 3.0 + 1e-300 * id);
    m.cameras[c.camera_id] = c;
    EXPECT_EQ(*CameraModelIdFromName(*CameraModelName(id)), id);
  }
  EXPECT_EQ(*CameraModelNumParams(0), 3);
  EXPECT_EQ(*CameraModelNumParams(4), 8);
  EXPECT_EQ(*CameraModelNumParams(6), 12);
  EXPECT_FALSE(CameraModelName(12).has_value());
  EXPECT_FALSE(CameraModelIdFromName("PINHOLEX").has_value());
  TempDir tmp;
  for (auto fmt : {ColmapFormat::kText, ColmapFormat::kBinary}) {
    const std::string dir = tmp.Sub(fmt == ColmapFormat::kText ? "t" : "b");
    ASSERT_TRUE(WriteColmapModel(m, dir, fmt).ok());
    auto r = ReadColmapModel(dir);
    ASSERT_TRUE(r.ok()) << r.error();
    EXPECT_TRUE(*r == m);
  }
}

TEST(ColmapSynthetic, PrefersBinaryWhenBothExist) {
  TempDir tmp;
  const ColmapModel a = MakeSyntheticModel(2, 2, 5);
  const ColmapModel b = MakeSyntheticModel(3, 3, 7);
  ASSERT_TRUE(WriteColmapModel(a, tmp.str(), ColmapFormat::kText).ok());
  ASSERT_TRUE(WriteColmapModel(b, tmp.str(), ColmapFormat::kBinary).ok());
  auto r = ReadColmapModel(tmp.str());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(*r == b);
  // Incomplete binary set: falls back to the complete text set.
  fs::remove(tmp.File("points3D.bin"));
  r = ReadColmapModel(tmp.str());
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_TRUE(*r == a);
}

TEST(ColmapGeometry, CameraCenterIsMinusRtT) {
  ColmapImage im;
  const Eigen::Quaterniond q(Eigen::AngleAxisd(0.7, Eigen::Vector3d(0, 0, 1)));
  im.qvec = Eigen::Vector4d(q.w(), q.x(), q.y(), q.z());
  im.tvec = Eigen::Vector3d(1, 2, 3);
  const Eigen::Vector3d C = CameraCenter(im);
  EXPECT_NEAR(WorldToCamera(im, C).norm(), 0.0, 1e-12);  // the centre maps to the camera origin
  EXPECT_TRUE(C.isApprox(-q.toRotationMatrix().transpose() * im.tvec, 1e-12));
  // A non-unit quaternion is normalised.
  im.qvec *= 5.0;
  EXPECT_TRUE(CameraCenter(im).isApprox(C, 1e-12));
}

TEST(ColmapGeometry, ApplySimilarityInvariants) {
  const ColmapModel m = MakeSyntheticModel(4, 6, 60);
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  for (int trial = 0; trial < 5; ++trial) {
    const double s = std::exp(2 * u(rng));
    const Eigen::Matrix3d R =
        Eigen::AngleAxisd(3.1 * u(rng), Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    const Eigen::Vector3d t(10 * u(rng), 10 * u(rng), 10 * u(rng));
    ColmapModel moved = m;
    ASSERT_TRUE(ApplySimilarity(&moved, s, R, t).ok());
    for (const auto& [id, pt] : m.points3D) {
      EXPECT_TRUE(moved.points3D.at(id).xyz.isApprox(s * R * pt.xyz + t, 1e-12));
    }
    for (const auto& [id, im] : m.images) {
      const ColmapImage& im2 = moved.images.at(id);
      EXPECT_NEAR(im2.qvec.norm(), 1.0, 1e-12);
      EXPECT_GE(im2.qvec(0), 0.0);
      const Eigen::Vector3d c_expected = s * R * CameraCenter(im) + t;
      EXPECT_LT((CameraCenter(im2) - c_expected).norm(), 1e-9 * (1 + c_expected.norm()));
      // Every point projects to the same normalised coordinates in every image.
      for (const auto& [pid, pt] : m.points3D) {
        const Eigen::Vector3d a = Project(im, pt.xyz);
        const Eigen::Vector3d b = Project(im2, moved.points3D.at(pid).xyz);
        EXPECT_NEAR(a.x(), b.x(), 1e-9);
        EXPECT_NEAR(a.y(), b.y(), 1e-9);
        EXPECT_NEAR(b.z(), s * a.z(), 1e-9 * s * std::abs(a.z()));
      }
      // 2D observations and camera links are untouched.
      EXPECT_EQ(im2.points2D, im.points2D);
      EXPECT_EQ(im2.camera_id, im.camera_id);
    }
    // The inverse similarity restores the model.
    ColmapModel back = moved;
    ASSERT_TRUE(ApplySimilarity(&back, 1 / s, R.transpose(), -R.transpose() * t / s).ok());
    for (const auto& [id, pt] : m.points3D) EXPECT_TRUE(back.points3D.at(id).xyz.isApprox(pt.xyz, 1e-10));
    for (const auto& [id, im] : m.images) {
      EXPECT_TRUE(RotationMatrix(back.images.at(id)).isApprox(RotationMatrix(im), 1e-10));
      EXPECT_LT((back.images.at(id).tvec - im.tvec).norm(), 1e-9);
    }
  }
}

TEST(ColmapGeometry, ApplySimilarityRejectsBadInput) {
  ColmapModel m = MakeSyntheticModel(5, 2, 5);
  const ColmapModel orig = m;
  const Eigen::Matrix3d I = Eigen::Matrix3d::Identity();
  EXPECT_FALSE(ApplySimilarity(&m, 0.0, I, Eigen::Vector3d::Zero()).ok());
  EXPECT_FALSE(ApplySimilarity(&m, -1.0, I, Eigen::Vector3d::Zero()).ok());
  EXPECT_FALSE(ApplySimilarity(&m, std::nan(""), I, Eigen::Vector3d::Zero()).ok());
  EXPECT_FALSE(ApplySimilarity(&m, 1.0, 2 * I, Eigen::Vector3d::Zero()).ok());
  EXPECT_FALSE(ApplySimilarity(&m, 1.0, -I, Eigen::Vector3d::Zero()).ok());  // reflection
  EXPECT_FALSE(ApplySimilarity(&m, 1.0, I, Eigen::Vector3d(0, std::nan(""), 0)).ok());
  EXPECT_FALSE(ApplySimilarity(nullptr, 1.0, I, Eigen::Vector3d::Zero()).ok());
  EXPECT_TRUE(m == orig);
}

// ---------------------------------------------------------------------------------------------
// Error cases.  Every message must name the file and the line (text) or byte offset (binary).

const char* kCams = "# c\n1 SIMPLE_PINHOLE 100 80 50 50 40\n2 PINHOLE 100 80 50 51 50 40\n";
const char* kImages = "# i\n1 1 0 0 0 0 0 0 1 a.jpg\n10 20 0 11 21 -1\n2 1 0 0 0 1 0 0 2 b.jpg\n12 22 0\n";
const char* kPoints = "# p\n0 1 2 3 255 0 9 0.5 1 0 2 0\n";

struct TextModel {
  std::string cameras = kCams, images = kImages, points = kPoints;
};

Result<ColmapModel> ReadTextVariant(const TempDir& tmp, const TextModel& t) {
  WriteText(tmp.File("cameras.txt"), t.cameras);
  WriteText(tmp.File("images.txt"), t.images);
  WriteText(tmp.File("points3D.txt"), t.points);
  return ReadColmapModel(tmp.str());
}

void ExpectError(const Result<ColmapModel>& r, const std::string& where, const std::string& what) {
  ASSERT_FALSE(r.ok()) << "expected an error containing '" << what << "'";
  EXPECT_NE(r.error().find(where), std::string::npos) << r.error();
  EXPECT_NE(r.error().find(what), std::string::npos) << r.error();
}

TEST(ColmapErrors, ValidBaseTextModelReads) {
  TempDir tmp;
  auto r = ReadTextVariant(tmp, {});
  ASSERT_TRUE(r.ok()) << r.error();
  EXPECT_EQ(r->images.at(1).points2D.size(), 2u);
  EXPECT_EQ(r->images.at(1).points2D[1].point3D_id, -1);
  EXPECT_EQ(r->points3D.at(0).track.size(), 2u);
}

TEST(ColmapErrors, MissingFilesAndDirectory) {
  TempDir tmp;
  ExpectError(ReadColmapModel(tmp.File("nope")), "nope", "not a directory");
  WriteText(tmp.File("cameras.txt"), kCams);
  ExpectError(ReadColmapModel(tmp.str()), tmp.str(), "missing: cameras.bin images.bin images.txt");
  ExpectError(ReadColmapModelText(tmp.str()), "images.txt", "file not found");
  ExpectError(ReadColmapModelBinary(tmp.str()), "cameras.bin", "file not found");
}

TEST(ColmapErrors, MalformedTextLines) {
  TempDir tmp;
  TextModel t;
  t.cameras = "# c\n1 SIMPLE_PINHOLE 100 abc 50 50 40\n";
  ExpectError(ReadTextVariant(tmp, t), "cameras.txt:2:", "HEIGHT: 'abc'");
  t.cameras = "1 PINHOLE 100 80 50 50 40\n";
  ExpectError(ReadTextVariant(tmp, t), "cameras.txt:1:", "needs 4 params, line has 3");
  t.cameras = "1 SIMPLE_PINHOLE\n";
  ExpectError(ReadTextVariant(tmp, t), "cameras.txt:1:", "expected CAMERA_ID MODEL");
  t = {};
  t.images = "# i\n1 1 0 0 0 0 0 0 1\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:2:", "expected IMAGE_ID");
  t.images = "1 1 0 0 0 0 0 0 1 a.jpg\n10 20\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:2:", "not a multiple of 3");
  t.images = "1 1 0 0 0 0 0 0 1 a.jpg\n10 20 x\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:2:", "POINT3D_ID: 'x'");
  t.images = "1 1 0 0 0 0 0 0 1 a.jpg\n10 20 -2\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:2:", "POINT3D_ID: '-2'");
  t.images = "\n1 1 0 0 0 0 0 0 1 a.jpg\n";  // truncated: no POINTS2D line
  ExpectError(ReadTextVariant(tmp, t), "images.txt:2:", "missing POINTS2D line");
  t.images = "1 0 0 0 0 0 0 0 1 a.jpg\n\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:1:", "quaternion is zero");
  t = {};
  t.points = "0 1 2 3 255 0 9 0.5 1\n";
  ExpectError(ReadTextVariant(tmp, t), "points3D.txt:1:", "odd number");
  t.points = "0 1 2 3 256 0 9 0.5\n";
  ExpectError(ReadTextVariant(tmp, t), "points3D.txt:1:", "R: '256'");
  t.points = "0 1 2\n";
  ExpectError(ReadTextVariant(tmp, t), "points3D.txt:1:", "expected POINT3D_ID");
  t.points = "-4 1 2 3 255 0 9 0.5\n";
  ExpectError(ReadTextVariant(tmp, t), "points3D.txt:1:", "POINT3D_ID: '-4'");
}

TEST(ColmapErrors, UnknownCameraModelText) {
  TempDir tmp;
  TextModel t;
  t.cameras = "# c\n\n1 FANCY_LENS 100 80 50 50 40\n";
  ExpectError(ReadTextVariant(tmp, t), "cameras.txt:3:", "'FANCY_LENS' is an unknown camera model");
}

TEST(ColmapErrors, NanText) {
  TempDir tmp;
  TextModel t;
  t.images = "1 1 0 0 0 nan 0 0 1 a.jpg\n10 20 0 11 21 -1\n2 1 0 0 0 1 0 0 2 b.jpg\n12 22 0\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:1:", "TX: 'nan' is not finite");
  t = {};
  t.points = "0 1 NaN 3 255 0 9 0.5 1 0 2 0\n";
  ExpectError(ReadTextVariant(tmp, t), "points3D.txt:1:", "Y: 'NaN' is not finite");
  t = {};
  t.cameras = "1 SIMPLE_PINHOLE 100 80 inf 50 40\n2 PINHOLE 100 80 50 51 50 40\n";
  ExpectError(ReadTextVariant(tmp, t), "cameras.txt:1:", "is not finite");
  t = {};
  t.images = "1 1 0 0 0 0 0 0 1 a.jpg\nnan 20 0 11 21 -1\n2 1 0 0 0 1 0 0 2 b.jpg\n12 22 0\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:2:", "X: 'nan'");
}

TEST(ColmapErrors, DuplicateIdsText) {
  TempDir tmp;
  TextModel t;
  t.cameras = std::string(kCams) + "1 PINHOLE 1 1 1 1 1 1\n";
  ExpectError(ReadTextVariant(tmp, t), "cameras.txt:4:", "duplicate CAMERA_ID 1");
  t = {};
  t.images = std::string(kImages) + "2 1 0 0 0 0 0 0 1 c.jpg\n\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:6:", "duplicate IMAGE_ID 2");
  t = {};
  t.points = std::string(kPoints) + "0 1 1 1 1 1 1 1\n";
  ExpectError(ReadTextVariant(tmp, t), "points3D.txt:3:", "duplicate POINT3D_ID 0");
}

TEST(ColmapErrors, CrossReferencesText) {
  TempDir tmp;
  TextModel t;
  t.images = "1 1 0 0 0 0 0 0 5 a.jpg\n\n";
  ExpectError(ReadTextVariant(tmp, t), "images.txt:1:", "references unknown CAMERA_ID 5");
  t = {};
  t.points = "0 1 2 3 255 0 9 0.5 1 0 3 0\n";
  ExpectError(ReadTextVariant(tmp, t), tmp.str(), "track references unknown image 3");
  t.points = "0 1 2 3 255 0 9 0.5 1 0 2 1\n";
  ExpectError(ReadTextVariant(tmp, t), tmp.str(), "track references point2D 1 of image 2, which has 1");
  t.points = "1 1 2 3 255 0 9 0.5 1 0 2 0\n";
  ExpectError(ReadTextVariant(tmp, t), tmp.str(), "references unknown point3D 0");
}

// Binary error cases start from a valid binary model and patch bytes.
class ColmapBinaryErrors : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = MakeSyntheticModel(6, 2, 4);
    ASSERT_TRUE(WriteColmapModel(model_, tmp_.str(), ColmapFormat::kBinary).ok());
    ASSERT_TRUE(ReadColmapModel(tmp_.str()).ok());
  }
  std::string Path(const char* f) const { return tmp_.File(f); }
  void Patch(const char* f, std::size_t offset, const void* bytes, std::size_t n) {
    std::string data = ReadAll(Path(f));
    ASSERT_LE(offset + n, data.size());
    std::memcpy(data.data() + offset, bytes, n);
    WriteText(Path(f), data);
  }
  template <class T>
  void PatchValue(const char* f, std::size_t offset, T v) {
    Patch(f, offset, &v, sizeof(T));
  }
  void Truncate(const char* f, std::size_t drop) {
    std::string data = ReadAll(Path(f));
    data.resize(data.size() - drop);
    WriteText(Path(f), data);
  }
  Result<ColmapModel> Read() const { return ReadColmapModel(tmp_.str()); }

  TempDir tmp_;
  ColmapModel model_;
};

// Offsets in the synthetic model: cameras 3 (PINHOLE, 4 params) then 7 (OPENCV, 8 params).
constexpr std::size_t kCam1 = 8, kCam2 = 8 + 24 + 4 * 8;
// Image 1 ("img_0.png"): id at 8, camera_id at 8+4+56, name at 8+64, points2D count after the name.
constexpr std::size_t kIm1 = 8, kIm1Cam = 8 + 4 + 56, kIm1Count = 8 + 4 + 56 + 4 + 10;

TEST_F(ColmapBinaryErrors, Truncated) {
  Truncate("images.bin", 5);
  ExpectError(Read(), "images.bin@", "truncated file");
}

TEST_F(ColmapBinaryErrors, TruncatedInsideName) {
  std::string data = ReadAll(Path("images.bin"));
  data.resize(kIm1Cam + 4);        // cut at the start of the name "img_0.png"
  data += std::string(100, 'x');  // a long name that never ends
  WriteText(Path("images.bin"), data);
  PatchValue<std::uint64_t>("images.bin", 0, 1);  // one image, so the count guard passes
  ExpectError(Read(), "images.bin@", "no terminating NUL");
}

TEST_F(ColmapBinaryErrors, TrailingBytes) {
  WriteText(Path("points3D.bin"), ReadAll(Path("points3D.bin")) + "xyz");
  ExpectError(Read(), "points3D.bin@", "3 trailing bytes");
}

TEST_F(ColmapBinaryErrors, HugeCountsAreRejectedBeforeAllocating) {
  PatchValue<std::uint64_t>("cameras.bin", 0, std::uint64_t{1} << 60);
  ExpectError(Read(), "cameras.bin@0:", "exceeds the file size");
}

TEST_F(ColmapBinaryErrors, HugePoints2DCount) {
  ASSERT_EQ(model_.images.at(1).name, "img_0.png");
  PatchValue<std::uint64_t>("images.bin", kIm1Count, std::numeric_limits<std::uint64_t>::max() / 8);
  std::ostringstream where;
  where << "images.bin@" << kIm1Count << ":";
  ExpectError(Read(), where.str(), "number of points2D");
}

TEST_F(ColmapBinaryErrors, HugeTrackLength) {
  // First point: id 8 + xyz 24 + rgb 3 + error 8 -> track length at 8 + 43.
  PatchValue<std::uint64_t>("points3D.bin", 8 + 43, std::uint64_t{1} << 40);
  ExpectError(Read(), "points3D.bin@51:", "track length");
}

TEST_F(ColmapBinaryErrors, UnknownCameraModel) {
  PatchValue<std::int32_t>("cameras.bin", kCam2 + 4, 99);
  std::ostringstream where;
  where << "cameras.bin@" << kCam2 << ":";
  ExpectError(Read(), where.str(), "unknown camera model id 99");
  PatchValue<std::int32_t>("cameras.bin", kCam2 + 4, -1);
  ExpectError(Read(), where.str(), "unknown camera model id -1");
}

TEST_F(ColmapBinaryErrors, NanValues) {
  PatchValue<double>("points3D.bin", 8 + 8 + 8, std::numeric_limits<double>::quiet_NaN());
  ExpectError(Read(), "points3D.bin@24:", "point coordinate is not finite");
}

TEST_F(ColmapBinaryErrors, NanPose) {
  PatchValue<double>("images.bin", kIm1 + 4, std::numeric_limits<double>::quiet_NaN());
  ExpectError(Read(), "images.bin@12:", "quaternion is not finite");
}

TEST_F(ColmapBinaryErrors, DuplicateCameraId) {
  PatchValue<std::uint32_t>("cameras.bin", kCam2, 3);
  std::ostringstream where;
  where << "cameras.bin@" << kCam2 << ":";
  ExpectError(Read(), where.str(), "duplicate camera_id 3");
}

TEST_F(ColmapBinaryErrors, DuplicateImageId) {
  // Second image starts after image 1's record.
  const auto& im1 = model_.images.at(1);
  const std::size_t im2 = kIm1Count + 8 + 24 * im1.points2D.size();
  PatchValue<std::uint32_t>("images.bin", im2, 1);
  std::ostringstream where;
  where << "images.bin@" << im2 << ":";
  ExpectError(Read(), where.str(), "duplicate image_id 1");
}

TEST_F(ColmapBinaryErrors, ImageReferencesUnknownCamera) {
  PatchValue<std::uint32_t>("images.bin", kIm1Cam, 42);
  std::ostringstream where;
  where << "images.bin@" << kIm1Cam << ":";
  ExpectError(Read(), where.str(), "references unknown camera_id 42");
}

TEST_F(ColmapBinaryErrors, EmptyFile) {
  WriteText(Path("cameras.bin"), "");
  ExpectError(Read(), "cameras.bin@0:", "truncated file");
}

// No prefix of a valid binary file is accepted, and random byte corruption never crashes (run
// under -DCERTIGEO_SANITIZE=ON to check memory safety too).
TEST_F(ColmapBinaryErrors, EveryTruncationAndRandomCorruptionIsHandled) {
  std::mt19937 rng(123);
  for (const char* f : {"cameras.bin", "images.bin", "points3D.bin"}) {
    const std::string good = ReadAll(Path(f));
    for (std::size_t len = 0; len < good.size(); ++len) {
      WriteText(Path(f), good.substr(0, len));
      auto r = Read();
      ASSERT_FALSE(r.ok()) << f << " truncated to " << len << " bytes was accepted";
      EXPECT_NE(r.error().find(f), std::string::npos) << r.error();
    }
    for (int trial = 0; trial < 100; ++trial) {
      std::string bad = good;
      const int flips = 1 + static_cast<int>(rng() % 4);
      for (int k = 0; k < flips; ++k) bad[rng() % bad.size()] = static_cast<char>(rng() & 0xff);
      WriteText(Path(f), bad);
      auto r = Read();  // either outcome is fine; it must not crash or allocate wildly
      if (r.ok()) {
        EXPECT_TRUE(ValidateModel(*r, "fuzz").ok());
      }
    }
    WriteText(Path(f), good);
  }
}

TEST(ColmapErrors, TextCorruptionNeverCrashes) {
  TempDir tmp;
  const ColmapModel m = MakeSyntheticModel(8, 3, 10);
  ASSERT_TRUE(WriteColmapModel(m, tmp.str(), ColmapFormat::kText).ok());
  std::mt19937 rng(321);
  const char alphabet[] = " \n#-.0123456789eEnaxX";
  for (const char* f : {"cameras.txt", "images.txt", "points3D.txt"}) {
    const std::string good = ReadAll(tmp.File(f));
    for (int trial = 0; trial < 100; ++trial) {
      std::string bad = good;
      if (trial % 3 == 0) bad.resize(1 + rng() % bad.size());
      for (int k = 0; k < 3; ++k) bad[rng() % bad.size()] = alphabet[rng() % (sizeof(alphabet) - 1)];
      WriteText(tmp.File(f), bad);
      auto r = ReadColmapModel(tmp.str());
      if (r.ok()) {
        EXPECT_TRUE(ValidateModel(*r, "fuzz").ok());
      } else {
        EXPECT_EQ(r.error().rfind(tmp.str(), 0), 0u) << r.error();  // names a file or the model dir
      }
    }
    WriteText(tmp.File(f), good);
  }
}

TEST(ColmapWrite, RejectsInvalidModels) {
  TempDir tmp;
  ColmapModel m = MakeSyntheticModel(7, 2, 3);
  m.images.at(1).camera_id = 99;
  auto s = WriteColmapModel(m, tmp.str(), ColmapFormat::kText);
  ASSERT_FALSE(s.ok());
  EXPECT_NE(s.error().find("unknown camera 99"), std::string::npos) << s.error();
  m = MakeSyntheticModel(7, 2, 3);
  m.cameras.at(3).params.pop_back();
  EXPECT_FALSE(WriteColmapModel(m, tmp.str(), ColmapFormat::kBinary).ok());
  m = MakeSyntheticModel(7, 2, 3);
  m.images.at(1).name = "two\nlines";
  EXPECT_FALSE(WriteColmapModel(m, tmp.str(), ColmapFormat::kText).ok());
  m.images.at(1).name = std::string("nul\0byte", 8);
  EXPECT_FALSE(WriteColmapModel(m, tmp.str(), ColmapFormat::kBinary).ok());
  m = MakeSyntheticModel(7, 2, 3);
  m.points3D.begin()->second.xyz.x() = std::numeric_limits<double>::infinity();
  EXPECT_FALSE(WriteColmapModel(m, tmp.str(), ColmapFormat::kBinary).ok());
}

TEST(ResultType, ValueOnErrorThrowsInsteadOfCrashing) {
  Result<int> r = Result<int>::Error("boom");
  EXPECT_FALSE(r.ok());
  EXPECT_EQ(r.error(), "boom");
  EXPECT_THROW((void)r.value(), std::logic_error);
  Result<int> ok = 5;
  EXPECT_TRUE(ok.ok());
  EXPECT_EQ(*ok, 5);
  EXPECT_TRUE(ok.error().empty());
}

}  // namespace
}  // namespace certigeo::io
