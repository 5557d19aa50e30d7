// MakeSyntheticScene (relative_pose.h): a seeded two-view scene with planted outliers.
#include <algorithm>
#include <cmath>
#include <numeric>
#include <random>

#include <Eigen/Dense>

#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {

namespace {

constexpr double kWidth = 640.0, kHeight = 480.0, kFocal = 800.0;

Eigen::Matrix3d SceneK() {
  Eigen::Matrix3d K;
  K << kFocal, 0, kWidth / 2, 0, kFocal, kHeight / 2, 0, 0, 1;
  return K;
}

}  // namespace

SyntheticScene MakeSyntheticScene(int n, double outlier_ratio, double noise_px, double epsilon,
                                  std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> unif(-1.0, 1.0);
  std::normal_distribution<double> gauss(0.0, 1.0);
  SyntheticScene s;
  s.data.K1 = s.data.K2 = SceneK();
  s.data.epsilon = epsilon;
  // Second camera: rotation up to ~20 degrees, centre at distance 1 from the first, roughly
  // sideways so both views see the points in front of camera 1.
  const Eigen::Vector3d axis = Eigen::Vector3d(unif(rng), unif(rng), unif(rng)).normalized();
  const Eigen::Matrix3d R = RotationFromAngleAxis(axis * (0.35 * std::abs(unif(rng))));
  const Eigen::Vector3d centre2 = Eigen::Vector3d(1.0, 0.3 * unif(rng), 0.3 * unif(rng)).normalized();
  const Eigen::Vector3d t = -R * centre2;  // X2 = R (X1 - c2); |t| = 1
  s.truth = ModelFromPose(R, t);
  const Eigen::Matrix3d K = s.data.K1;
  while (static_cast<int>(s.data.pixels1.size()) < n) {
    const Eigen::Vector2d px1(kWidth * 0.5 * (1 + unif(rng)), kHeight * 0.5 * (1 + unif(rng)));
    const double depth = 6.0 + 2.0 * unif(rng);
    const Eigen::Vector3d X1 = depth * (K.inverse() * px1.homogeneous());
    const Eigen::Vector3d X2 = R * X1 + t;
    if (X2.z() < 0.5) continue;
    const Eigen::Vector2d px2 = (K * X2).hnormalized();
    if (px2.x() < 0 || px2.x() > kWidth || px2.y() < 0 || px2.y() > kHeight) continue;
    s.data.pixels1.push_back(px1 + noise_px * Eigen::Vector2d(gauss(rng), gauss(rng)));
    s.data.pixels2.push_back(px2 + noise_px * Eigen::Vector2d(gauss(rng), gauss(rng)));
  }
  const int n_out = static_cast<int>(std::lround(n * outlier_ratio));
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  std::shuffle(order.begin(), order.end(), rng);
  std::vector<bool> outlier(n, false);
  for (int k = 0; k < n_out; ++k) {
    outlier[order[k]] = true;
    s.data.pixels2[order[k]] =
        Eigen::Vector2d(kWidth * 0.5 * (1 + unif(rng)), kHeight * 0.5 * (1 + unif(rng)));
  }
  for (int i = 0; i < n; ++i) {
    if (!outlier[i]) s.planted_inliers.push_back(i);
  }
  return s;
}

}  // namespace certigeo::relative_pose
