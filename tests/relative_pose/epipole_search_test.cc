// The epipole search of relative_pose: its numeric kernels, the validity of its cell bounds
// (sideways and forward motion), and its certified optimum against the independent rotation
// search and against sampled models.
#include <algorithm>
#include <cmath>
#include <numbers>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "problems/relative_pose/epipole_search.h"
#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/relative_pose.h"

namespace certigeo::relative_pose {
namespace {

Eigen::Vector3d RandomUnit(std::mt19937_64& rng) {
  std::normal_distribution<double> g(0.0, 1.0);
  return Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized();
}

// A unit vector within `angle` of c, at least `inner` * angle away (random direction).
Eigen::Vector3d Within(const Eigen::Vector3d& c, double angle, std::mt19937_64& rng,
                       double inner = 0.0) {
  std::uniform_real_distribution<double> u(inner, 1.0);
  Eigen::Vector3d d = RandomUnit(rng);
  d = (d - d.dot(c) * c).normalized();
  const double a = angle * u(rng);
  return (std::cos(a) * c + std::sin(a) * d).normalized();
}

// A two-view scene with motion (R, t) (X2 = R X1 + t): 640x480, f = 800, points at depth 4-8
// in view 1 that view 2 sees, pixel noise 0.5, the first `outliers` matches replaced by random
// pixels.  Forward motion puts the epipoles inside the images.
RelativePoseData MakeScene(const Eigen::Matrix3d& R, const Eigen::Vector3d& t, int n, int outliers,
                           std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  std::normal_distribution<double> g(0.0, 0.5);
  RelativePoseData d;
  d.K1 << 800, 0, 320, 0, 800, 240, 0, 0, 1;
  d.K2 = d.K1;
  d.epsilon = 0.004;
  while (d.size() < n) {
    const Eigen::Vector2d px1(640 * u(rng), 480 * u(rng));
    const Eigen::Vector3d X1 = (4.0 + 4.0 * u(rng)) * (d.K1.inverse() * px1.homogeneous());
    const Eigen::Vector3d X2 = R * X1 + t;
    if (X2.z() < 0.5) continue;
    const Eigen::Vector2d px2 = (d.K2 * X2).hnormalized();
    if (px2.x() < 0 || px2.x() > 640 || px2.y() < 0 || px2.y() > 480) continue;
    d.pixels1.push_back(px1 + Eigen::Vector2d(g(rng), g(rng)));
    d.pixels2.push_back(d.size() <= outliers ? Eigen::Vector2d(640 * u(rng), 480 * u(rng))
                                             : px2 + Eigen::Vector2d(g(rng), g(rng)));
  }
  return d;
}

int Count(const RelativePoseData& data, const Eigen::Matrix3d& R, const Eigen::Vector3d& t) {
  return static_cast<int>(InlierSet(data, ModelFromPose(R, t).E).size());
}

TEST(EpipoleSearch, FastAtan2StaysWithinItsErrorBound) {
  double worst = 0.0;
  const auto check = [&](double y, double x) {
    double d = std::abs(internal::FastAtan2(y, x) - std::atan2(y, x));
    d = std::min(d, 2.0 * std::numbers::pi - d);
    worst = std::max(worst, d);
  };
  for (int k = 0; k <= 2000000; ++k) {  // every direction, 3e-6 rad apart
    const double a = -std::numbers::pi + k * (2.0 * std::numbers::pi / 2000000);
    check(std::sin(a), std::cos(a));
  }
  std::mt19937_64 rng(3);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 200000; ++k) {
    const double s = std::pow(10.0, 6.0 * g(rng));  // the scale must not matter
    check(s * g(rng), s * g(rng));
  }
  check(0.0, -1.0);
  check(1.0, 0.0);
  check(-1.0, 0.0);
  EXPECT_LE(worst, internal::kFastAtanError);
  EXPECT_GT(worst, 0.0);  // it is an approximation: the pad is needed
}

TEST(EpipoleSearch, AsinUpperIsAnUpperBoundAndClose) {
  for (int k = 0; k < 100000; ++k) {
    const double x = k / 100000.0;
    const double u = internal::AsinUpper(x), e = std::asin(x);
    EXPECT_GE(u, e) << x;
    // Over by about (1/6 - 3/40) x^5: negligible where it is used (x = epsilon / sin^2 ~ 0.01).
    EXPECT_LE(u - e, 0.11 * std::pow(x, 5) / (1.0 - x * x) + 1e-15) << x;
  }
}

TEST(EpipoleSearch, BestRotationAtTheTrueEpipolesIsAtLeastTheTruth) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const SyntheticScene s = MakeSyntheticScene(40, 0.3, 0.5, 0.004, seed);
    const Eigen::Vector3d e2 = s.truth.t, e1 = s.truth.R.transpose() * s.truth.t;
    int count = 0;
    const RelativePoseModel m = BestRotationForEpipoles(s.data, e1, e2, &count);
    EXPECT_GE(count, static_cast<int>(InlierSet(s.data, s.truth.E).size())) << seed;
    EXPECT_EQ(count, static_cast<int>(InlierSet(s.data, m.E).size())) << seed;
    EXPECT_NEAR(m.R.determinant(), 1.0, 1e-12);
    EXPECT_LT((m.t - e2.normalized()).norm(), 1e-12);
    EXPECT_LT((m.R.transpose() * m.t - e1.normalized()).norm(), 1e-12);  // epipole 1 kept
    EXPECT_LE(count, EpipoleCapBound(s.data, e1, 0.0, e2, 0.0));
  }
}

// Every model whose epipoles lie in the two caps has at most the caps' bound of inliers.  The
// models are near the given motion (high consensus) and the caps are centred near their rim
// (the epipoles displaced by 90-100% of the radius), where a too-small widening would show.
void ExpectCapBoundsHold(const RelativePoseData& data, const Eigen::Matrix3d& R0,
                         const Eigen::Vector3d& t0, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  int checked = 0, tight = 0;
  for (double radius : {0.3, 0.1, 0.03, 0.01, 0.003, 0.001}) {
    for (int k = 0; k < 400; ++k) {
      Eigen::Matrix3d R;
      Eigen::Vector3d t;
      if (k < 360) {
        const double spread = k < 180 ? 0.002 : 0.02;
        R = RotationFromAngleAxis(spread * Eigen::Vector3d(g(rng), g(rng), g(rng))) * R0;
        t = Within(t0.normalized(), 2 * spread, rng);
      } else {
        R = RotationFromAngleAxis(2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
        t = RandomUnit(rng);
      }
      const int count = Count(data, R, t);
      const Eigen::Vector3d e2 = t, e1 = R.transpose() * t;
      const double s = k % 2 ? 1.0 : -1.0;  // (e1, e2) and (-e1, -e2) are the same E up to sign
      const Eigen::Vector3d c1 = Within(s * e1, radius, rng, 0.9);
      const Eigen::Vector3d c2 = Within(s * e2, radius, rng, 0.9);
      const int bound = EpipoleCapBound(data, c1, radius, c2, radius);
      EXPECT_GE(bound, count) << "radius " << radius << " k " << k;
      ++checked;
      tight += bound == count ? 1 : 0;
    }
  }
  EXPECT_EQ(checked, 2400);
  EXPECT_GT(tight, 100);  // small caps around good models are often exact, not vacuous
}

// A cube-map square of half-width `half` that holds e, with e at a random spot inside it.
CubeMapSquare SquareAround(const Eigen::Vector3d& e, double half, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-0.95, 0.95);
  int axis = 0;
  for (int a = 1; a < 3; ++a) {
    if (std::abs(e[a]) > std::abs(e[axis])) axis = a;
  }
  const Eigen::Vector3d p = e / std::abs(e[axis]);
  CubeMapSquare s;
  s.face = 2 * axis + (e[axis] < 0 ? 1 : 0);
  s.half = half;
  s.u = p[(axis + 1) % 3] + half * u(rng);
  s.v = p[(axis + 2) % 3] + half * u(rng);
  return s;
}

// The search's own cells (pairs of squares, with the sharper square-shaped shift): every model
// whose epipoles lie in the two squares has at most the cell's bound of inliers.
void ExpectCellBoundsHold(const RelativePoseData& data, const Eigen::Matrix3d& R0,
                          const Eigen::Vector3d& t0, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  int checked = 0, tight = 0;
  for (double half : {0.25, 0.0625, 0.015625, 0.00390625, 0.0009765625}) {
    for (int k = 0; k < 400; ++k) {
      const double spread = k < 200 ? 0.002 : 0.02;
      const Eigen::Matrix3d R =
          k < 360 ? RotationFromAngleAxis(spread * Eigen::Vector3d(g(rng), g(rng), g(rng))) * R0
                  : RotationFromAngleAxis(2.0 * Eigen::Vector3d(g(rng), g(rng), g(rng)));
      const Eigen::Vector3d t = k < 360 ? Within(t0.normalized(), 2 * spread, rng) : RandomUnit(rng);
      const int count = Count(data, R, t);
      const double s = k % 2 ? 1.0 : -1.0;
      const Eigen::Vector3d e1 = s * (R.transpose() * t), e2 = s * t;
      const CubeMapSquare s1 = SquareAround(e1, half, rng), s2 = SquareAround(e2, half, rng);
      // The squares hold the epipoles (the test's own construction, checked).
      const Eigen::Vector3d back = CubeMapPoint(s1.face, s1.u, s1.v);
      ASSERT_GT(back.dot(e1), std::cos(3.0 * half));
      const int bound = EpipoleCellBound(data, s1, s2);
      EXPECT_GE(bound, count) << "half " << half << " k " << k;
      ++checked;
      tight += bound == count ? 1 : 0;
    }
  }
  EXPECT_EQ(checked, 2000);
  EXPECT_GT(tight, 20);
}

TEST(EpipoleSearch, CellBoundsHoldSidewaysMotion) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.4, 0.5, 0.004, 12);
  ExpectCellBoundsHold(s.data, s.truth.R, s.truth.t, 3);
}

TEST(EpipoleSearch, CellBoundsHoldForwardMotion) {
  const Eigen::Matrix3d R = RotationFromAngleAxis(Eigen::Vector3d(-0.04, 0.02, 0.05));
  const Eigen::Vector3d t = Eigen::Vector3d(-0.1, 0.08, -1.0).normalized();
  const RelativePoseData d = MakeScene(R, t, 40, 12, 6);
  ExpectCellBoundsHold(d, R, t, 4);
}

TEST(EpipoleSearch, NoEpipolePairInACellBeatsItsBound) {
  // The best rotation (exact) at epipole pairs at the squares' corners, edge midpoints and
  // random interior points: the strongest models a cell holds.
  const SyntheticScene s = MakeSyntheticScene(30, 0.3, 0.5, 0.004, 21);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d e2 = s.truth.t, e1 = s.truth.R.transpose() * s.truth.t;
  int checked = 0;
  for (double half : {0.125, 0.03125, 0.0078125, 0.001953125}) {
    for (int k = 0; k < 30; ++k) {
      const CubeMapSquare s1 = SquareAround(Within(e1, 2 * half, rng), half, rng);
      const CubeMapSquare s2 = SquareAround(Within(e2, 2 * half, rng), half, rng);
      const int bound = EpipoleCellBound(s.data, s1, s2);
      const auto point = [&](const CubeMapSquare& q, double a, double b) {
        return CubeMapPoint(q.face, q.u + a * q.half, q.v + b * q.half);
      };
      for (int m = 0; m < 25; ++m) {
        // m < 9: the 3 x 3 grid of corners, edge midpoints and centre; then random points.
        const double a1 = m < 9 ? m % 3 - 1.0 : u(rng), b1 = m < 9 ? m / 3 - 1.0 : u(rng);
        const double a2 = m < 9 ? (m + 4) % 3 - 1.0 : u(rng), b2 = m < 9 ? (m / 3 + 1) % 3 - 1.0 : u(rng);
        int count = 0;
        BestRotationForEpipoles(s.data, point(s1, a1, b1), point(s2, a2, b2), &count);
        EXPECT_LE(count, bound) << half << " " << k << " " << m;
        ++checked;
      }
    }
  }
  EXPECT_EQ(checked, 3000);
}

TEST(EpipoleSearch, LimitsNeverClaimCompleteness) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.5, 0.5, 0.004, 2);
  const int truth = static_cast<int>(InlierSet(s.data, s.truth.E).size());
  EpipoleSearchOptions o;
  o.max_nodes = 2000;
  const EpipoleSearchResult a = SearchEpipoles(s.data, RelativePoseModel{}, o);
  EXPECT_FALSE(a.complete);
  EXPECT_TRUE(a.hit_limit);
  EXPECT_GE(a.upper_bound, truth);  // the open bound is still a bound
  EXPECT_EQ(a.best_count, static_cast<int>(InlierSet(s.data, a.best.E).size()));
  o.max_nodes = 0;
  o.time_limit_s = 0.05;
  const EpipoleSearchResult b = SearchEpipoles(s.data, RelativePoseModel{}, o);
  EXPECT_FALSE(b.complete);
  EXPECT_GE(b.upper_bound, truth);
  // A weak incumbent (the identity: few inliers) still ends at the same certified optimum.
  o.time_limit_s = 0;
  o.num_threads = 2;
  const EpipoleSearchResult c = SearchEpipoles(s.data, RelativePoseModel{}, o);
  ASSERT_TRUE(c.complete);
  EXPECT_EQ(c.best_count, c.upper_bound);
  EXPECT_GE(c.best_count, truth);
}

TEST(EpipoleSearch, CapBoundsHoldSidewaysMotion) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.4, 0.5, 0.004, 11);
  ExpectCapBoundsHold(s.data, s.truth.R, s.truth.t, 1);
}

TEST(EpipoleSearch, CapBoundsHoldForwardMotion) {
  // Forward motion: the epipoles are inside both images, near many bearings.
  const Eigen::Matrix3d R = RotationFromAngleAxis(Eigen::Vector3d(0.02, -0.05, 0.03));
  const Eigen::Vector3d t = Eigen::Vector3d(0.1, -0.05, -1.0).normalized();
  const RelativePoseData d = MakeScene(R, t, 40, 12, 5);
  ExpectCapBoundsHold(d, R, t, 2);
}

TEST(EpipoleSearch, AgreesWithTheRotationSearch) {
  // Two independent proofs of the same optimum (scenes the rotation search certifies quickly).
  for (std::uint64_t seed : {0u, 1u, 5u}) {
    const SyntheticScene s = MakeSyntheticScene(8, 0.15, 0.5, 0.004, seed);
    SolveOptions o;
    o.num_threads = 1;
    o.time_limit_s = 60;
    const SolveResult a = SolveRelativePose(s.data, o);
    o.rotation_search = true;
    const SolveResult b = SolveRelativePose(s.data, o);
    ASSERT_EQ(a.status, "optimal") << seed << " " << a.message;
    ASSERT_EQ(b.status, "optimal") << seed << " " << b.message;
    EXPECT_EQ(a.num_inliers, b.num_inliers) << seed;
    EXPECT_EQ(a.upper_bound, b.upper_bound) << seed;
  }
}

TEST(EpipoleSearch, ForwardMotionIsCertifiedAndNoSampledModelBeatsIt) {
  const Eigen::Matrix3d R = RotationFromAngleAxis(Eigen::Vector3d(-0.03, 0.04, 0.01));
  const Eigen::Vector3d t = Eigen::Vector3d(-0.08, 0.1, -1.0).normalized();
  const RelativePoseData d = MakeScene(R, t, 25, 6, 9);
  SolveOptions o;
  o.num_threads = 2;
  o.time_limit_s = 120;
  const SolveResult r = SolveRelativePose(d, o);
  ASSERT_EQ(r.status, "optimal") << r.message;
  EXPECT_EQ(r.num_inliers, r.upper_bound);
  EXPECT_GE(r.num_inliers, Count(d, R, t));
  EXPECT_GE(r.num_inliers, r.ransac_inliers);
  std::mt19937_64 rng(4);
  std::normal_distribution<double> g(0.0, 0.02);
  for (int k = 0; k < 3000; ++k) {
    const Eigen::Matrix3d Rk = RotationFromAngleAxis(Eigen::Vector3d(g(rng), g(rng), g(rng))) * R;
    EXPECT_LE(Count(d, Rk, Within(t, 0.1, rng)), r.num_inliers);
  }
}

TEST(EpipoleSearch, HalfOutliersAtThirtyMatchesIsCertified) {
  const SyntheticScene s = MakeSyntheticScene(30, 0.5, 0.5, 0.004, 3);
  SolveOptions o;
  o.num_threads = 2;
  o.time_limit_s = 120;
  const SolveResult r = SolveRelativePose(s.data, o);
  ASSERT_EQ(r.status, "optimal") << r.message;
  EXPECT_EQ(r.num_inliers, r.upper_bound);
  EXPECT_GE(r.num_inliers, static_cast<int>(InlierSet(s.data, s.truth.E).size()));
  EXPECT_EQ(r.inliers, InlierSet(s.data, r.model.E));
}

}  // namespace
}  // namespace certigeo::relative_pose
