// Validation, bearings and the common inlier criterion of relative_pose.h.
#include <cmath>
#include <string>

#include <Eigen/Dense>

#include "problems/relative_pose/relative_pose.h"
#include "problems/relative_pose/geometry.h"

namespace certigeo::relative_pose {

namespace {

bool ValidK(const Eigen::Matrix3d& K) {
  if (!K.allFinite()) return false;
  if (std::abs(K(2, 0)) > 1e-12 || std::abs(K(2, 1)) > 1e-12 || std::abs(K(2, 2) - 1.0) > 1e-9) {
    return false;
  }
  if (std::abs(K(1, 0)) > 1e-12) return false;
  return K(0, 0) > 0.0 && K(1, 1) > 0.0 && std::abs(K.determinant()) > 1e-12;
}

std::vector<Eigen::Vector3d> MakeBearings(const std::vector<Eigen::Vector2d>& px,
                                          const Eigen::Matrix3d& K) {
  const Eigen::Matrix3d Kinv = K.inverse();
  std::vector<Eigen::Vector3d> f(px.size());
  for (size_t i = 0; i < px.size(); ++i) f[i] = (Kinv * px[i].homogeneous()).normalized();
  return f;
}

}  // namespace

std::vector<Eigen::Vector3d> RelativePoseData::Bearings1() const { return MakeBearings(pixels1, K1); }
std::vector<Eigen::Vector3d> RelativePoseData::Bearings2() const { return MakeBearings(pixels2, K2); }

bool RelativePoseData::Validate(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  if (pixels1.size() != pixels2.size()) {
    *why = "pixels1 has " + std::to_string(pixels1.size()) + " matches but pixels2 has " +
           std::to_string(pixels2.size());
    return false;
  }
  if (pixels1.size() < 5) {
    *why = "relative pose needs at least 5 matches, got " + std::to_string(pixels1.size());
    return false;
  }
  for (size_t i = 0; i < pixels1.size(); ++i) {
    if (!pixels1[i].allFinite() || !pixels2[i].allFinite()) {
      *why = "match " + std::to_string(i) + " has a non-finite pixel coordinate";
      return false;
    }
  }
  if (!(epsilon > 0.0) || !std::isfinite(epsilon)) {
    *why = "epsilon must be positive and finite";
    return false;
  }
  if (epsilon >= 1.0) {
    *why = "epsilon must be below 1 (|f2' E f1| <= 1 for every unit bearing and essential E)";
    return false;
  }
  if (!ValidK(K1) || !ValidK(K2)) {
    *why = "K1 and K2 must be upper-triangular calibration matrices [fx s cx; 0 fy cy; 0 0 1] "
           "with fx, fy > 0";
    return false;
  }
  const std::string degenerate = DegeneracyReason(Bearings1(), Bearings2(), epsilon);
  if (!degenerate.empty()) {
    *why = degenerate;
    return false;
  }
  return true;
}

std::vector<double> AlgebraicErrors(const RelativePoseData& data, const Eigen::Matrix3d& E) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  std::vector<double> r(f1.size());
  for (size_t i = 0; i < r.size(); ++i) r[i] = std::abs(f2[i].dot(E * f1[i]));
  return r;
}

std::vector<double> SampsonErrorsPx(const RelativePoseData& data, const Eigen::Matrix3d& E) {
  // Sampson distance of the fundamental matrix F = K2^-T E K1^-1 in pixel coordinates.
  const Eigen::Matrix3d F = data.K2.inverse().transpose() * E * data.K1.inverse();
  std::vector<double> r(data.pixels1.size());
  for (size_t i = 0; i < r.size(); ++i) {
    const Eigen::Vector3d x1 = data.pixels1[i].homogeneous(), x2 = data.pixels2[i].homogeneous();
    const Eigen::Vector3d Fx1 = F * x1, Ftx2 = F.transpose() * x2;
    const double num = x2.dot(Fx1);
    const double den = Fx1.head<2>().squaredNorm() + Ftx2.head<2>().squaredNorm();
    r[i] = den > 0.0 ? std::abs(num) / std::sqrt(den) : (num == 0.0 ? 0.0 : INFINITY);
  }
  return r;
}

std::vector<int> InlierSet(const RelativePoseData& data, const Eigen::Matrix3d& E) {
  const std::vector<double> r = AlgebraicErrors(data, E);
  std::vector<int> in;
  for (size_t i = 0; i < r.size(); ++i) {
    if (r[i] <= data.epsilon) in.push_back(static_cast<int>(i));
  }
  return in;
}

}  // namespace certigeo::relative_pose
