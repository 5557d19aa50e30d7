#include "problems/absolute_pose/pose_geometry.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

namespace certigeo::absolute_pose {

namespace {
constexpr double kDefaultDomainFactor = 2.0;
}  // namespace

CameraCenterBall DefaultDomain(const AbsolutePoseData& data,
                               const std::vector<Eigen::Vector3d>& must_contain) {
  Eigen::Vector3d lo = data.points[0], hi = data.points[0];
  for (const auto& p : data.points) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  CameraCenterBall b;
  b.center = 0.5 * (lo + hi);
  b.radius = kDefaultDomainFactor * std::max(0.5 * (hi - lo).norm(), 1e-6);
  for (const auto& c : must_contain) {
    if (c.allFinite()) b.radius = std::max(b.radius, 1.5 * (c - b.center).norm());
  }
  return b;
}

CameraCenterBall BallFromBox(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  CameraCenterBall b;
  b.center = 0.5 * (lo + hi);
  b.radius = 0.5 * (hi - lo).norm() * (1.0 + 1e-12) + 1e-12;
  return b;
}

bool InDomain(const CameraCenterBall& ball, const PoseModel& m) {
  return (CameraCenter(m) - ball.center).norm() <= ball.radius * (1.0 + 1e-9);
}

double RotationAngle(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return std::acos(std::clamp(0.5 * ((A.transpose() * B).trace() - 1.0), -1.0, 1.0));
}

bool SatisfiesPrior(const AbsolutePoseData& data, const Eigen::Matrix3d& R) {
  if (!data.prior_R || data.max_rotation_deg >= 180.0) return true;
  return RotationAngle(*data.prior_R, R) <= data.max_rotation_deg * M_PI / 180.0 + 1e-9;
}

PoseGeometry::PoseGeometry(const AbsolutePoseData& data, const CameraCenterBall& dom) : domain(dom) {
  const int n = data.size();
  const Eigen::Matrix3d Kinv = data.K.inverse();
  // Largest stretch of a pixel offset in normalized coordinates: sigma_max of K^-1's 2x2 block.
  const double stretch =
      Eigen::JacobiSVD<Eigen::Matrix2d>(Kinv.topLeftCorner<2, 2>()).singularValues()[0];
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector2d& x = data.pixels[i];
    Eigen::Matrix<double, 2, 3> P;
    P << 1.0, 0.0, -x[0], 0.0, 1.0, -x[1];
    A.push_back(P * data.K);
    const Eigen::Vector3d ray = Kinv * x.homogeneous();
    bearing.push_back(ray.normalized());
    // Pixels within eps move the ray by at most eps * stretch (the z component is fixed at 1):
    // the angle to a + d is at most asin(|d| / |a|).
    const double ratio = data.epsilon * stretch / ray.norm();
    tol_angle.push_back(ratio >= 1.0 ? M_PI : std::asin(ratio) * (1.0 + 1e-9) + 1e-12);
    tol_cos.push_back(std::cos(tol_angle.back()));
    tol_sin.push_back(std::sin(tol_angle.back()));
    const double an = Eigen::JacobiSVD<Eigen::Matrix<double, 2, 3>>(A.back()).singularValues()[0];
    a_norm.push_back(an);
    dist_max.push_back((data.points[i] - dom.center).norm() + dom.radius);
    big_m.push_back((an + data.epsilon) * dist_max.back() * (1.0 + 1e-9) + 1e-9);
  }
  for (int a = 0; a < n; ++a) {
    basis1.push_back(bearing[a].unitOrthogonal());
    basis2.push_back(bearing[a].cross(basis1.back()));
  }
  pair_cos.resize(static_cast<size_t>(n) * n);
  pair_sin.resize(pair_cos.size());
  pair_azimuth_cos.resize(pair_cos.size());
  pair_azimuth_sin.resize(pair_cos.size());
  for (int a = 0; a < n; ++a) {
    for (int k = 0; k < n; ++k) {
      const Eigen::Vector3d& f = bearing[k];
      const double c = std::clamp(bearing[a].dot(f), -1.0, 1.0);
      pair_cos[a * n + k] = c;
      pair_sin[a * n + k] = std::sqrt(std::max(0.0, 1.0 - c * c));
      const double azimuth = std::atan2(basis2[a].dot(f), basis1[a].dot(f));
      pair_azimuth_cos[a * n + k] = std::cos(azimuth);
      pair_azimuth_sin[a * n + k] = std::sin(azimuth);
    }
  }
}

bool MakePairCut(const AbsolutePoseData& data, const PoseGeometry& geo, int i, int j, PairCut* cut) {
  const Eigen::Vector3d d = data.points[i] - data.points[j];
  if (d.norm() < 1e-12) return false;
  const Eigen::Vector3d& fi = geo.bearing[i];
  const Eigen::Vector3d& fj = geo.bearing[j];
  const Eigen::Vector3d bis = fi - fj;
  if (bis.norm() < 1e-12) return false;
  const double theta = std::acos(std::clamp(fi.dot(fj), -1.0, 1.0));
  const double gamma = 0.5 * (M_PI - theta) + std::max(geo.tol_angle[i], geo.tol_angle[j]);
  if (!(gamma < 0.5 * M_PI - 1e-6)) return false;
  cut->h = bis.normalized();
  cut->g = d.normalized();
  cut->c = std::cos(gamma) * (1.0 - 1e-9) - 1e-12;  // round-off margin: never cut a true pose
  return true;
}

}  // namespace certigeo::absolute_pose
