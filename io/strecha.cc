#include "io/strecha.h"

#include <cmath>
#include <sstream>

#include <Eigen/LU>
#include <Eigen/SVD>

#include "io/text_util.h"

namespace certigeo::io {

using detail::LineError;

Eigen::Matrix3d StrechaCamera::RotationWorldToCamera() const {
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(world_from_camera.transpose(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d R = svd.matrixU() * svd.matrixV().transpose();
  if (R.determinant() < 0) {  // not reachable for files that pass ReadStrechaCamera's check
    Eigen::Matrix3d U = svd.matrixU();
    U.col(2) *= -1.0;
    R = U * svd.matrixV().transpose();
  }
  return R;
}

Eigen::Vector3d StrechaCamera::TranslationWorldToCamera() const { return -(RotationWorldToCamera() * center); }

Result<StrechaCamera> ReadStrechaCamera(const std::string& path) {
  std::string why;
  const auto text = detail::ReadFile(path, &why);
  if (!text) return Result<StrechaCamera>::Error(why);
  // Values per data line, in file order.
  constexpr std::size_t kCounts[9] = {3, 3, 3, 3, 3, 3, 3, 3, 2};
  double v[9][3] = {};
  std::size_t row = 0, last_line = 0;
  const auto lines = detail::SplitLines(*text);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const auto tok = detail::SplitBlanks(lines[i]);
    if (tok.empty()) continue;
    const std::size_t ln = i + 1;
    last_line = ln;
    if (row == 9) return LineError(path, ln, "unexpected data after the 9 camera lines");
    if (tok.size() != kCounts[row]) {
      std::ostringstream os;
      os << "data line " << row + 1 << " needs " << kCounts[row] << " values, has " << tok.size();
      return LineError(path, ln, os.str());
    }
    for (std::size_t k = 0; k < tok.size(); ++k) {
      const auto d = detail::ParseDouble(tok[k]);
      if (!d || !std::isfinite(*d)) {
        std::ostringstream os;
        os << "'" << tok[k] << "' is not a finite number";
        return LineError(path, ln, os.str());
      }
      v[row][k] = *d;
    }
    ++row;
  }
  if (row != 9) {
    std::ostringstream os;
    os << "expected 9 data lines (K, distortion, R, C, size), found " << row;
    return LineError(path, last_line, os.str());
  }
  StrechaCamera cam;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) {
      cam.K(r, c) = v[r][c];
      cam.world_from_camera(r, c) = v[4 + r][c];
    }
    cam.distortion(r) = v[3][r];
    cam.center(r) = v[7][r];
  }
  const Eigen::Matrix3d& R = cam.world_from_camera;
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).norm() > 1e-4 || R.determinant() <= 0) {
    std::string msg = path;
    msg += ": R (lines 5-7) is not a rotation";
    return Result<StrechaCamera>::Error(std::move(msg));
  }
  for (int k = 0; k < 2; ++k) {
    const double s = v[8][k];
    if (!(s >= 1 && s == std::floor(s) && s < 1e9)) {
      return Result<StrechaCamera>::Error(LineError(path, last_line, "width/height must be positive integers").error());
    }
  }
  cam.width = static_cast<std::uint64_t>(v[8][0]);
  cam.height = static_cast<std::uint64_t>(v[8][1]);
  return cam;
}

}  // namespace certigeo::io
