// MakeSyntheticTrack reproduces the paper's Sec. 6.1 setup: geometry, intrinsics, noise level,
// planted outliers, determinism in the seed.
#include <cmath>
#include <set>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "problems/triangulation/triangulation.h"

namespace certigeo::triangulation {
namespace {

Eigen::Vector3d Project(const Camera& cam, const Eigen::Vector3d& X) { return cam.K * (cam.R * X + cam.t); }

TEST(SyntheticTrack, GeometryMatchesThePaper) {
  for (std::uint64_t seed = 0; seed < 50; ++seed) {
    const SyntheticTrack s = MakeSyntheticTrack(7, 2, 5.0, seed);
    ASSERT_EQ(s.problem.size(), 7);
    std::string why;
    ASSERT_TRUE(s.problem.Validate(&why)) << why;
    EXPECT_LE(s.truth.cwiseAbs().maxCoeff(), 0.5);
    for (const Camera& cam : s.problem.cameras) {
      EXPECT_NEAR(cam.K(0, 0), 1012.0027, 1e-12);
      EXPECT_NEAR(cam.K(0, 2), 1054.0, 1e-12);
      EXPECT_NEAR(cam.K(1, 2), 581.0, 1e-12);
      const Eigen::Vector3d center = -cam.R.transpose() * cam.t;
      EXPECT_NEAR(center.norm(), 2.0, 1e-12);
      // The optical axis (third row of R) points at the origin.
      EXPECT_NEAR(cam.R.row(2).dot(-center.normalized()), 1.0, 1e-12);
      EXPECT_GT((cam.R * s.truth + cam.t).z(), 0.0);
    }
    for (const Eigen::Vector2d& x : s.problem.observations) {
      EXPECT_GE(x.x(), 0.0); EXPECT_LE(x.x(), 2108.0);
      EXPECT_GE(x.y(), 0.0); EXPECT_LE(x.y(), 1162.0);
    }
    for (double c : s.problem.threshold_px) EXPECT_EQ(c, 200.0);
  }
}

TEST(SyntheticTrack, NoiseAndOutliersArePlanted) {
  double sum_sq = 0.0;
  int count = 0;
  int far_outliers = 0, outliers = 0;
  for (std::uint64_t seed = 0; seed < 200; ++seed) {
    const SyntheticTrack s = MakeSyntheticTrack(5, 2, 3.0, seed);
    ASSERT_EQ(s.planted_inliers.size(), 3u);
    const std::set<int> in(s.planted_inliers.begin(), s.planted_inliers.end());
    for (int i = 0; i < 5; ++i) {
      const Eigen::Vector2d r = Project(s.problem.cameras[i], s.truth).hnormalized() - s.problem.observations[i];
      if (in.count(i)) {
        sum_sq += r.squaredNorm();
        count += 2;
      } else {
        ++outliers;
        if (r.norm() > 20.0) ++far_outliers;
      }
    }
  }
  EXPECT_NEAR(std::sqrt(sum_sq / count), 3.0, 0.3);  // per-coordinate sigma
  EXPECT_GT(far_outliers, outliers * 9 / 10);         // uniform in a 2108x1162 image
}

TEST(SyntheticTrack, DeterministicInTheSeed) {
  const SyntheticTrack a = MakeSyntheticTrack(5, 3, 10.0, 42);
  const SyntheticTrack b = MakeSyntheticTrack(5, 3, 10.0, 42);
  const SyntheticTrack c = MakeSyntheticTrack(5, 3, 10.0, 43);
  EXPECT_EQ(a.truth, b.truth);
  EXPECT_EQ(a.planted_inliers, b.planted_inliers);
  for (int i = 0; i < 5; ++i) EXPECT_EQ(a.problem.observations[i], b.problem.observations[i]);
  EXPECT_NE(a.truth, c.truth);
  EXPECT_EQ(MakeSyntheticTrack(4, 9, 1.0, 1).planted_inliers.size(), 0u);  // clamped to n
}

}  // namespace
}  // namespace certigeo::triangulation
