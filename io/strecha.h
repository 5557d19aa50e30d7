// certigeo::io — Strecha et al. (CVPR 2008) ground-truth camera files ("NNNN.jpg.camera").
//
// Nine lines of numbers:
//   1-3  K (3x3, pixels)          4  radial distortion (3 values; 0 0 0 for undistorted images)
//   5-7  R (3x3) CAMERA-TO-WORLD  8  camera centre C (world)          9  width height
// Projection: x ~ K R^T (X - C), so the world-to-camera pose is R_wc = R^T, t_wc = -R^T C
// (the COLMAP convention of colmap_model.h).
#pragma once

#include <cstdint>
#include <string>

#include <Eigen/Core>

#include "io/result.h"

namespace certigeo::io {

struct StrechaCamera {
  Eigen::Matrix3d K = Eigen::Matrix3d::Identity();
  Eigen::Vector3d distortion = Eigen::Vector3d::Zero();
  Eigen::Matrix3d world_from_camera = Eigen::Matrix3d::Identity();  ///< the file's R
  Eigen::Vector3d center = Eigen::Vector3d::Zero();                 ///< C, world coordinates
  std::uint64_t width = 0;
  std::uint64_t height = 0;

  /// World-to-camera rotation: the rotation nearest (Frobenius, via SVD) to R^T.  The files'
  /// 6-digit R is orthonormal only to ~1e-6; this makes it exact.
  Eigen::Matrix3d RotationWorldToCamera() const;
  /// World-to-camera translation -RotationWorldToCamera() C.
  Eigen::Vector3d TranslationWorldToCamera() const;
};

/// Reads one .camera file.  Errors ("path:line: ...") for missing lines, wrong value counts,
/// non-numeric or non-finite values, an R that is not a rotation (|R^T R - I| > 1e-4 or
/// det R <= 0; the files carry 6 significant digits) and non-positive image sizes.
Result<StrechaCamera> ReadStrechaCamera(const std::string& path);

}  // namespace certigeo::io
