// certigeo::io — in-memory COLMAP sparse model (cameras, images, points3D) and geometry helpers.
//
// Conventions are COLMAP's: an image pose (qvec, tvec) is WORLD-TO-CAMERA,
//   x_cam = R(qvec) * X_world + tvec,   camera centre C = -R^T tvec,
// with qvec = (w, x, y, z) a unit quaternion.  Pixel coordinates have their origin at the top-left
// corner of the top-left pixel.  A 2D observation without a 3D point has point3D_id == -1.
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "io/result.h"

namespace certigeo::io {

/// COLMAP camera model ids as stored in cameras.bin (names as in cameras.txt).
enum class CameraModelId : int {
  kSimplePinhole = 0,          ///< f, cx, cy
  kPinhole = 1,                ///< fx, fy, cx, cy
  kSimpleRadial = 2,           ///< f, cx, cy, k
  kRadial = 3,                 ///< f, cx, cy, k1, k2
  kOpenCV = 4,                 ///< fx, fy, cx, cy, k1, k2, p1, p2
  kOpenCVFisheye = 5,          ///< fx, fy, cx, cy, k1, k2, k3, k4
  kFullOpenCV = 6,             ///< fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, k5, k6
  kFOV = 7,                    ///< fx, fy, cx, cy, omega
  kSimpleRadialFisheye = 8,    ///< f, cx, cy, k
  kRadialFisheye = 9,          ///< f, cx, cy, k1, k2
  kThinPrismFisheye = 10,      ///< fx, fy, cx, cy, k1, k2, p1, p2, k3, k4, sx1, sy1
  kRadTanThinPrismFisheye = 11 ///< fx, fy, cx, cy, k0..k5, p0, p1, s0..s3 (COLMAP >= 3.9)
};

/// COLMAP name ("SIMPLE_PINHOLE", ...), or nullopt for an unknown id.
std::optional<std::string_view> CameraModelName(int model_id);
/// Model id for a COLMAP name, or nullopt if unknown.
std::optional<int> CameraModelIdFromName(std::string_view name);
/// Number of parameters of a model, or nullopt for an unknown id.
std::optional<int> CameraModelNumParams(int model_id);

struct ColmapCamera {
  std::uint32_t camera_id = 0;
  int model_id = 0;  ///< a CameraModelId value
  std::uint64_t width = 0;
  std::uint64_t height = 0;
  std::vector<double> params;  ///< size == CameraModelNumParams(model_id)
  bool operator==(const ColmapCamera&) const = default;
};

struct ColmapPoint2D {
  Eigen::Vector2d xy = Eigen::Vector2d::Zero();
  std::int64_t point3D_id = -1;  ///< -1: not triangulated
  bool operator==(const ColmapPoint2D&) const = default;
};

struct ColmapImage {
  std::uint32_t image_id = 0;
  Eigen::Vector4d qvec = Eigen::Vector4d(1, 0, 0, 0);  ///< (w, x, y, z), world-to-camera rotation
  Eigen::Vector3d tvec = Eigen::Vector3d::Zero();      ///< world-to-camera translation
  std::uint32_t camera_id = 0;
  std::string name;
  std::vector<ColmapPoint2D> points2D;
  bool operator==(const ColmapImage&) const = default;
};

struct ColmapTrackElement {
  std::uint32_t image_id = 0;
  std::uint32_t point2D_idx = 0;  ///< index into that image's points2D
  bool operator==(const ColmapTrackElement&) const = default;
};

struct ColmapPoint3D {
  std::uint64_t point3D_id = 0;
  Eigen::Vector3d xyz = Eigen::Vector3d::Zero();
  std::array<std::uint8_t, 3> rgb = {0, 0, 0};
  double error = 0.0;  ///< mean reprojection error (pixels); COLMAP writes -1 if unknown
  std::vector<ColmapTrackElement> track;
  bool operator==(const ColmapPoint3D&) const = default;
};

struct ColmapModel {
  std::map<std::uint32_t, ColmapCamera> cameras;
  std::map<std::uint32_t, ColmapImage> images;
  std::map<std::uint64_t, ColmapPoint3D> points3D;
  bool operator==(const ColmapModel&) const = default;
};

/// World-to-camera rotation of an image (from its quaternion, normalised).
Eigen::Matrix3d RotationMatrix(const ColmapImage& image);
/// Camera centre in world coordinates, C = -R^T t.
Eigen::Vector3d CameraCenter(const ColmapImage& image);
/// Point in the camera frame, R X + t.
Eigen::Vector3d WorldToCamera(const ColmapImage& image, const Eigen::Vector3d& X);

/// Cross-checks a model: finite numbers, unit-normable quaternions, known camera models with the
/// right parameter count, images referencing existing cameras, observations referencing existing
/// points, tracks referencing existing images and in-range point2D indices.  `source` prefixes
/// messages (e.g. the directory).
Status ValidateModel(const ColmapModel& model, const std::string& source);

/// Applies the similarity X' = s R X + t to the whole model: every point is moved, and every
/// image pose becomes R_cam' = R_cam R^T, t_cam' = s t_cam - R_cam' t, so all projections (and
/// hence all 2D observations) are unchanged and camera centres map as C' = s R C + t.
/// Fails (model untouched) unless s > 0 is finite, t is finite and R is a rotation
/// (|R^T R - I| < 1e-6, det R > 0).
Status ApplySimilarity(ColmapModel* model, double s, const Eigen::Matrix3d& R, const Eigen::Vector3d& t);

}  // namespace certigeo::io
