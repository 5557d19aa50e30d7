// Validation, the inlier criterion and the synthetic scene of the public API.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <Eigen/Geometry>

#include "problems/absolute_pose/absolute_pose.h"

namespace certigeo::absolute_pose {

bool AbsolutePoseData::Validate(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  if (points.size() != pixels.size()) {
    *why = "points has " + std::to_string(points.size()) + " entries but pixels has " +
           std::to_string(pixels.size());
    return false;
  }
  if (points.size() < 4) {
    *why = "an absolute pose needs at least 4 matches, got " + std::to_string(points.size());
    return false;
  }
  for (size_t i = 0; i < points.size(); ++i) {
    if (!points[i].allFinite()) {
      *why = "points[" + std::to_string(i) + "] has a non-finite coordinate";
      return false;
    }
    if (!pixels[i].allFinite()) {
      *why = "pixels[" + std::to_string(i) + "] has a non-finite coordinate";
      return false;
    }
  }
  if (!(epsilon > 0.0) || !std::isfinite(epsilon)) {
    *why = "epsilon must be positive and finite";
    return false;
  }
  if (!K.allFinite() || K(1, 0) != 0.0 || K(2, 0) != 0.0 || K(2, 1) != 0.0 || K(2, 2) != 1.0 ||
      !(K(0, 0) > 0.0) || !(K(1, 1) > 0.0)) {
    *why = "K must be upper triangular with K(2,2) = 1 and positive focal lengths";
    return false;
  }
  if (prior_R) {
    const Eigen::Matrix3d& R0 = *prior_R;
    if (!R0.allFinite() || (R0.transpose() * R0 - Eigen::Matrix3d::Identity()).norm() > 1e-6 ||
        R0.determinant() < 0.0) {
      *why = "prior_R must be a rotation matrix (orthonormal, det +1)";
      return false;
    }
  }
  if (camera_center_box) {
    const auto& [lo, hi] = *camera_center_box;
    if (!lo.allFinite() || !hi.allFinite() || (lo.array() > hi.array()).any()) {
      *why = "camera_center_box must be [[xmin, ymin, zmin], [xmax, ymax, zmax]], finite, min <= max";
      return false;
    }
  }
  if (!(max_rotation_deg > 0.0) || !(max_rotation_deg <= 180.0)) {
    *why = "max_rotation_deg must be in (0, 180]";
    return false;
  }
  return true;
}

std::vector<double> ReprojectionErrors(const AbsolutePoseData& data, const PoseModel& model) {
  std::vector<double> e(data.points.size(), std::numeric_limits<double>::infinity());
  for (size_t i = 0; i < e.size(); ++i) {
    const Eigen::Vector3d p = data.K * (model.R * data.points[i] + model.t);
    if (!(p.z() > 0.0)) continue;
    e[i] = (p.head<2>() / p.z() - data.pixels[i]).norm();
  }
  return e;
}

std::vector<int> InlierSet(const AbsolutePoseData& data, const PoseModel& model) {
  const std::vector<double> e = ReprojectionErrors(data, model);
  std::vector<int> in;
  for (size_t i = 0; i < e.size(); ++i) {
    if (e[i] <= data.epsilon) in.push_back(static_cast<int>(i));
  }
  return in;
}

SyntheticScene MakeSyntheticScene(int n, double outlier_ratio, double noise_px, double epsilon,
                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  SyntheticScene s;
  AbsolutePoseData& d = s.data;
  d.K << 800.0, 0.0, 320.0, 0.0, 800.0, 240.0, 0.0, 0.0, 1.0;
  d.epsilon = epsilon;
  const Eigen::Vector4d q(gauss(rng), gauss(rng), gauss(rng), gauss(rng));
  s.truth.R = Eigen::Quaterniond(q.normalized()).toRotationMatrix();
  s.truth.t = Eigen::Vector3d(u01(rng) - 0.5, u01(rng) - 0.5, u01(rng) - 0.5) * 2.0;
  const int n_out = static_cast<int>(std::lround(n * outlier_ratio));
  // Spread the outliers over the indices so that no method can rely on their order.
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<char> is_outlier(n, 0);
  for (int k = 0; k < n_out && k < n; ++k) is_outlier[order[k]] = 1;
  const Eigen::Matrix3d Kinv = d.K.inverse();
  for (int i = 0; i < n; ++i) {
    // A pixel uniform in the image (10 px margin) and a depth in [4, 8] give the camera point.
    const Eigen::Vector2d px(10.0 + 620.0 * u01(rng), 10.0 + 460.0 * u01(rng));
    const double depth = 4.0 + 4.0 * u01(rng);
    const Eigen::Vector3d xc = depth * (Kinv * px.homogeneous());
    d.points.push_back(s.truth.R.transpose() * (xc - s.truth.t));
    Eigen::Vector2d obs = px + noise_px * Eigen::Vector2d(gauss(rng), gauss(rng));
    if (is_outlier[i]) {
      obs = Eigen::Vector2d(640.0 * u01(rng), 480.0 * u01(rng));
    } else {
      s.planted_inliers.push_back(i);
    }
    d.pixels.push_back(obs);
  }
  return s;
}

}  // namespace certigeo::absolute_pose
