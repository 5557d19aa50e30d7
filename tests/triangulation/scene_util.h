// Test scenes for the triangulation module: a planar-rig scene (Appendix A's degenerate case)
// and helpers.  Generic scenes come from MakeSyntheticTrack.
#pragma once

#include <cmath>
#include <random>

#include <Eigen/Geometry>

#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation::testing {

/// A camera at `center` looking at `target` (world-to-camera R, t), Reichstag intrinsics.
inline Camera LookAt(const Eigen::Vector3d& center, const Eigen::Vector3d& target) {
  Camera cam;
  cam.K << 1012.0027, 0, 1054, 0, 1012.0027, 581, 0, 0, 1;
  const Eigen::Vector3d z = (target - center).normalized();
  Eigen::Vector3d up(0, 0, 1);
  if (std::abs(z.dot(up)) > 0.9) up = Eigen::Vector3d(0, 1, 0);
  const Eigen::Vector3d x = up.cross(z).normalized();
  const Eigen::Vector3d y = z.cross(x);
  cam.R.row(0) = x.transpose();
  cam.R.row(1) = y.transpose();
  cam.R.row(2) = z.transpose();
  cam.t = -cam.R * center;
  return cam;
}

/// n cameras with centres on a circle in the plane z = 0 and the point in the same plane:
/// every epipolar plane is z = 0, so the epipolar constraints do not pin the point down.
inline TriangulationProblem CoplanarScene(int n, double sigma_px, unsigned seed,
                                          Eigen::Vector3d* truth) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> noise(0.0, sigma_px);
  TriangulationProblem p;
  *truth = Eigen::Vector3d(0.1, -0.2, 0.0);
  for (int i = 0; i < n; ++i) {
    const double a = 2.0 * M_PI * i / n + 0.3;
    const Eigen::Vector3d c(2.0 * std::cos(a), 2.0 * std::sin(a), 0.0);
    const Camera cam = LookAt(c, Eigen::Vector3d::Zero());
    const Eigen::Vector3d u = cam.K * (cam.R * (*truth) + cam.t);
    p.cameras.push_back(cam);
    p.observations.push_back(u.head<2>() / u.z() + Eigen::Vector2d(noise(rng), noise(rng)));
    p.threshold_px.push_back(200.0);
  }
  return p;
}

}  // namespace certigeo::triangulation::testing
