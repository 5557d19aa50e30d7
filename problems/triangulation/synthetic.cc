// The simulation of Härenstam-Nielsen et al. (CVPR 2023), Sec. 6.1: cameras on a sphere of
// radius 2 looking at the origin, a point in the unit cube, the Reichstag pinhole intrinsics,
// Gaussian pixel noise, and outlier views replaced by uniform points in the image.
//
// Determinism: only std::mt19937_64 (whose output sequence the standard fixes) is used, with our
// own uniform/normal transforms, so a seed gives the same track on every standard library.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <numeric>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation {

namespace {

constexpr double kWidth = 2108.0;
constexpr double kHeight = 1162.0;
constexpr double kFocal = 1012.0027;
constexpr double kCx = 1054.0;
constexpr double kCy = 581.0;
constexpr double kSphereRadius = 2.0;
constexpr double kThresholdPx = 200.0;
// A camera whose noisy projection of the point leaves the image is redrawn; this bounds the
// redraws (the point in the unit cube is at most ~26 degrees off-axis, well inside the field of
// view, so only noise near the border ever triggers it).
constexpr int kMaxRedraws = 1000;

class Rng {
 public:
  explicit Rng(std::uint64_t seed) : engine_(seed) {}
  /// Uniform in [0, 1).
  double Uniform() {
    return static_cast<double>(engine_() >> 11) * (1.0 / 9007199254740992.0);  // 2^-53
  }
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  /// Standard normal (Box-Muller).
  double Normal() {
    const double u1 = 1.0 - Uniform();  // (0, 1]
    const double u2 = Uniform();
    return std::sqrt(-2.0 * std::log(u1)) * std::cos(2.0 * M_PI * u2);
  }
  /// Uniform integer in [0, n).
  int Index(int n) {
    return std::min(n - 1, static_cast<int>(Uniform() * static_cast<double>(n)));
  }

 private:
  std::mt19937_64 engine_;
};

Eigen::Matrix3d ReichstagK() {
  Eigen::Matrix3d K;
  K << kFocal, 0.0, kCx, 0.0, kFocal, kCy, 0.0, 0.0, 1.0;
  return K;
}

Eigen::Vector3d UniformOnSphere(Rng* rng) {
  for (;;) {
    const Eigen::Vector3d v(rng->Normal(), rng->Normal(), rng->Normal());
    const double norm = v.norm();
    if (norm > 1e-9) return v / norm;
  }
}

/// A camera at `center` whose optical axis points at the origin, with a random roll.
Camera LookAtOrigin(const Eigen::Vector3d& center, Rng* rng) {
  const Eigen::Vector3d z = -center.normalized();
  Eigen::Vector3d helper = std::abs(z.x()) < 0.9 ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  Eigen::Vector3d x = (helper - helper.dot(z) * z).normalized();
  const double roll = rng->Uniform(0.0, 2.0 * M_PI);
  x = Eigen::AngleAxisd(roll, z) * x;
  const Eigen::Vector3d y = z.cross(x);
  Camera cam;
  cam.K = ReichstagK();
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = y.transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * center;
  return cam;
}

bool InImage(const Eigen::Vector2d& p) {
  return p.x() >= 0.0 && p.x() <= kWidth && p.y() >= 0.0 && p.y() <= kHeight;
}

}  // namespace

SyntheticTrack MakeSyntheticTrack(int n, int num_outliers, double sigma_px, std::uint64_t seed) {
  Rng rng(seed);
  SyntheticTrack track;
  n = std::max(n, 0);
  num_outliers = std::clamp(num_outliers, 0, n);
  track.truth = Eigen::Vector3d(rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5), rng.Uniform(-0.5, 0.5));

  TriangulationProblem& problem = track.problem;
  problem.relaxation = Relaxation::Auto;
  problem.threshold_px.assign(n, kThresholdPx);
  for (int i = 0; i < n; ++i) {
    Camera cam;
    Eigen::Vector2d obs = Eigen::Vector2d::Zero();
    for (int attempt = 0; attempt < kMaxRedraws; ++attempt) {
      cam = LookAtOrigin(kSphereRadius * UniformOnSphere(&rng), &rng);
      const Eigen::Vector3d xc = cam.R * track.truth + cam.t;
      const Eigen::Vector3d h = cam.K * xc;
      obs = h.hnormalized() + sigma_px * Eigen::Vector2d(rng.Normal(), rng.Normal());
      if (xc.z() > 0.0 && InImage(obs)) break;
    }
    problem.cameras.push_back(cam);
    problem.observations.push_back(obs);
  }

  // Outliers: a random subset of the views (partial Fisher-Yates), replaced by uniform pixels.
  std::vector<int> order(n);
  std::iota(order.begin(), order.end(), 0);
  for (int k = 0; k < num_outliers; ++k) {
    std::swap(order[k], order[k + rng.Index(n - k)]);
    problem.observations[order[k]] =
        Eigen::Vector2d(rng.Uniform(0.0, kWidth), rng.Uniform(0.0, kHeight));
  }
  std::vector<bool> outlier(n, false);
  for (int k = 0; k < num_outliers; ++k) outlier[order[k]] = true;
  for (int i = 0; i < n; ++i) {
    if (!outlier[i]) track.planted_inliers.push_back(i);
  }
  return track;
}

}  // namespace certigeo::triangulation
