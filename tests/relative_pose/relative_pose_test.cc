// relative_pose: criterion, geometry, the sphere subproblem, bound validity and the certified
// search on small scenes (larger ones are the benchmark's job).
#include <algorithm>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "problems/relative_pose/geometry.h"
#include "problems/relative_pose/incumbent_search.h"
#include "problems/relative_pose/refinement.h"
#include "problems/relative_pose/relative_pose.h"
#include "problems/relative_pose/rotation_search.h"
#include "problems/relative_pose/sphere_consensus.h"

namespace certigeo::relative_pose {
namespace {

// Best consensus of one rotation over all t (exact, by the sphere sweep).
int ConsensusAt(const RelativePoseData& data, const Eigen::Matrix3d& R) {
  const auto f1 = data.Bearings1(), f2 = data.Bearings2();
  std::vector<Eigen::Vector3d> n;
  for (int i = 0; i < data.size(); ++i) n.push_back((R * f1[i]).cross(f2[i]));
  const SphereConsensus s =
      MaxBandConsensus(n, std::vector<double>(n.size(), data.epsilon * (1 - 1e-9)), 0.0);
  return static_cast<int>(InlierSet(data, ModelFromPose(R, s.t).E).size());
}

TEST(RelativePose, SyntheticSceneSatisfiesTheCriterion) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.25, 0.0, 0.004, 1);
  EXPECT_EQ(s.data.size(), 40);
  EXPECT_EQ(s.planted_inliers.size(), 30u);
  EXPECT_NEAR(s.truth.t.norm(), 1.0, 1e-12);
  const std::vector<double> r = AlgebraicErrors(s.data, s.truth.E);
  const std::vector<double> px = SampsonErrorsPx(s.data, s.truth.E);
  for (int i : s.planted_inliers) {
    EXPECT_LT(r[i], 1e-9);
    EXPECT_LT(px[i], 1e-6);
  }
  const std::vector<int> in = InlierSet(s.data, s.truth.E);
  EXPECT_TRUE(std::includes(in.begin(), in.end(), s.planted_inliers.begin(), s.planted_inliers.end()));
}

TEST(RelativePose, CheiralityPicksTheTruePose) {
  for (std::uint64_t seed = 0; seed < 5; ++seed) {
    const SyntheticScene s = MakeSyntheticScene(30, 0.0, 0.3, 0.004, seed);
    const RelativePoseModel m =
        SelectByCheirality(-s.truth.E, s.data.Bearings1(), s.data.Bearings2(), s.planted_inliers);
    EXPECT_LT((m.R - s.truth.R).norm(), 1e-9) << seed;
    EXPECT_LT((m.t - s.truth.t).norm(), 1e-9) << seed;
    EXPECT_LT((m.E - s.truth.E).norm(), 1e-9) << seed;
  }
}

TEST(RelativePose, SphereSweepIsExactAgainstSampling) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Eigen::Vector3d> n;
    std::vector<double> c;
    for (int i = 0; i < 12; ++i) {
      n.push_back(Eigen::Vector3d(g(rng), g(rng), g(rng)));
      c.push_back(0.05 + 0.2 * std::abs(g(rng)));
    }
    const SphereConsensus bound = MaxBandConsensus(n, c, 1e-12);
    const SphereConsensus best = MaxBandConsensus(n, c, 0.0);
    auto depth = [&](const Eigen::Vector3d& t) {
      int d = 0;
      for (size_t i = 0; i < n.size(); ++i) d += std::abs(t.dot(n[i])) <= c[i] ? 1 : 0;
      return d;
    };
    EXPECT_EQ(depth(best.t), best.count) << trial;  // the witness has the claimed depth
    int sampled = 0;
    for (int k = 0; k < 20000; ++k) {
      sampled = std::max(sampled, depth(Eigen::Vector3d(g(rng), g(rng), g(rng)).normalized()));
    }
    EXPECT_GE(bound.count, sampled) << trial;  // no sampled point is deeper than the bound
    EXPECT_GE(best.count, sampled) << trial;   // and the witness is as deep as any sample
    EXPECT_LE(best.count, bound.count) << trial;
  }
}

TEST(RelativePose, CubeBoundsHoldForRotationsInside) {
  const SyntheticScene s = MakeSyntheticScene(15, 0.3, 0.5, 0.004, 3);
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::AngleAxisd aa(s.truth.R);
  const Eigen::Vector3d truth = aa.angle() * aa.axis();
  // The cube holding the true rotation can never be bounded below the truth's consensus.
  const int truth_count = static_cast<int>(InlierSet(s.data, s.truth.E).size());
  for (double half : {1.0, 0.1, 0.01, 0.001}) {
    EXPECT_GE(CubeUpperBound(s.data, truth + half * Eigen::Vector3d(0.3, -0.5, 0.9), half),
              truth_count);
  }
  for (double half : {0.5, 0.1, 0.02, 0.004}) {
    for (int k = 0; k < 10; ++k) {
      // Cubes around the truth (where the consensus is high) and random ones.
      const Eigen::Vector3d centre =
          (k < 5 ? truth : Eigen::Vector3d(2 * u(rng), 2 * u(rng), 2 * u(rng))) +
          half * Eigen::Vector3d(u(rng), u(rng), u(rng));
      const int bound = CubeUpperBound(s.data, centre, half);
      for (int m = 0; m < 10; ++m) {
        const Eigen::Vector3d r = centre + half * Eigen::Vector3d(u(rng), u(rng), u(rng));
        EXPECT_GE(bound, ConsensusAt(s.data, RotationFromAngleAxis(r))) << half;
      }
    }
  }
}

TEST(RelativePose, SmallScenesAreCertifiedAndNeverWorseThanAnyRotation) {
  // Fixed seeds that certify in about a second (seeds 1 and 5 need the search: RANSAC finds
  // fewer inliers than the optimum); larger scenes are the benchmark's job.
  for (std::uint64_t seed : {0u, 1u, 3u, 5u}) {
    const SyntheticScene s = MakeSyntheticScene(8, 0.15, 0.5, 0.004, seed);
    SolveOptions o;
    o.num_threads = 1;
    o.time_limit_s = 30;
    const SolveResult r = SolveRelativePose(s.data, o);
    ASSERT_EQ(r.status, "optimal") << seed << " " << r.message;
    EXPECT_EQ(r.num_inliers, r.upper_bound);
    EXPECT_EQ(r.inliers, InlierSet(s.data, r.model.E));
    EXPECT_GE(r.num_inliers, r.ransac_inliers);
    EXPECT_GE(r.num_inliers, static_cast<int>(InlierSet(s.data, s.truth.E).size()));
    EXPECT_EQ(r.sdp_solves, 9);
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> g(0.0, 0.05);
    const Eigen::AngleAxisd aa(s.truth.R);
    for (int k = 0; k < 200; ++k) {  // rotations near the truth: none beats "optimal"
      const Eigen::Vector3d rv = aa.angle() * aa.axis() + Eigen::Vector3d(g(rng), g(rng), g(rng));
      EXPECT_LE(ConsensusAt(s.data, RotationFromAngleAxis(rv)), r.num_inliers);
    }
    EXPECT_NEAR(r.model.R.determinant(), 1.0, 1e-9);
    EXPECT_NEAR(r.model.t.norm(), 1.0, 1e-9);
    EXPECT_LT((r.model.E - Skew(r.model.t) * r.model.R).norm(), 1e-9);
  }
}

TEST(RelativePose, LeafDecisionFindsAWitnessForAConsistentSet) {
  // Noise-free planted inliers are consistent: the exact decision must say so with a true
  // essential matrix that has every required match as an inlier.
  const SyntheticScene s = MakeSyntheticScene(8, 0.0, 0.0, 0.004, 1);
  RotationSearchOptions ro;
  ro.required.assign(s.data.size(), false);
  for (int i : s.planted_inliers) ro.required[i] = true;
  ro.max_nodes = 300000;
  ro.time_limit_s = 30.0;
  const RotationSearchResult d = SearchRotations(s.data, RelativePoseModel{}, ro);
  ASSERT_GE(d.best_count, static_cast<int>(s.planted_inliers.size()));
  const std::vector<int> in = InlierSet(s.data, d.best.E);
  EXPECT_TRUE(std::includes(in.begin(), in.end(), s.planted_inliers.begin(), s.planted_inliers.end()));
  EXPECT_NEAR(d.best.R.determinant(), 1.0, 1e-9);
  EXPECT_NEAR(d.best.t.norm(), 1.0, 1e-9);
}

TEST(RelativePose, ThreadCountDoesNotChangeTheResult) {
  const SyntheticScene s = MakeSyntheticScene(8, 0.15, 0.3, 0.004, 1);
  SolveOptions o;
  o.num_threads = 1;
  const SolveResult a = SolveRelativePose(s.data, o);
  o.num_threads = 2;
  const SolveResult b = SolveRelativePose(s.data, o);
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.upper_bound, b.upper_bound);
}

TEST(RelativePose, BudgetNeverClaimsOptimal) {
  const SyntheticScene s = MakeSyntheticScene(30, 0.5, 0.5, 0.004, 2);
  SolveOptions o;
  o.max_nodes = 200;
  const SolveResult r = SolveRelativePose(s.data, o);
  EXPECT_EQ(r.status, "node_limit");
  EXPECT_GE(r.upper_bound, r.num_inliers);
  EXPECT_GE(r.num_inliers, r.ransac_inliers);
  EXPECT_EQ(r.inliers, InlierSet(s.data, r.model.E));
}

TEST(RelativePose, LmiLeastSquaresRecoversTheEssentialMatrix) {
  const SyntheticScene s = MakeSyntheticScene(30, 0.0, 0.0, 0.004, 6);
  std::vector<int> all(s.data.size());
  for (int i = 0; i < s.data.size(); ++i) all[i] = i;
  const auto off = [&](const Eigen::Matrix3d& E) {
    return std::min((E - s.truth.E).norm(), (E + s.truth.E).norm());
  };
  Eigen::Matrix3d E;
  ASSERT_TRUE(LmiLeastSquares(s.data, all, s.truth.E, &E));
  EXPECT_LT(off(E), 1e-5);  // noise-free: the least squares optimum is the truth
  // Started from a perturbed model (2 degrees, 3 degrees of translation), it returns to it.
  const RelativePoseModel start =
      ModelFromPose(RotationFromAngleAxis(Eigen::Vector3d(0.02, -0.02, 0.01)) * s.truth.R,
                    s.truth.t + Eigen::Vector3d(0.0, 0.05, -0.02));
  ASSERT_TRUE(LmiLeastSquares(s.data, all, start.E, &E));
  EXPECT_LT(off(E), 1e-5);
  EXPECT_GT(off(start.E), 1e-2);
  // With noise, the refinement (LMI least squares, then the local Sampson minimization) never
  // loses a certified inlier and lowers the Sampson cost of the input model.
  const SyntheticScene n = MakeSyntheticScene(30, 0.0, 0.5, 0.004, 6);
  RelativePoseModel m = start;
  const std::vector<int> in = InlierSet(n.data, m.E);
  const double before = SampsonCost(n.data, m.E, in);
  if (RefineOnInliers(n.data, in, &m)) {
    EXPECT_LT(SampsonCost(n.data, m.E, in), before);
    const std::vector<int> after = InlierSet(n.data, m.E);
    EXPECT_TRUE(std::includes(after.begin(), after.end(), in.begin(), in.end()));
  }
  EXPECT_LE(SampsonCost(n.data, m.E, in), before);
}

TEST(RelativePose, RansacFindsThePlantedSetWithoutOutliers) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.0, 0.3, 0.004, 4);
  const RansacResult r = RansacEssential(s.data, 0);
  EXPECT_EQ(r.inliers, 40);
}

TEST(RelativePose, BadInputIsRejectedWithAMessage) {
  const SyntheticScene s = MakeSyntheticScene(20, 0.0, 0.3, 0.004, 0);
  auto expect_invalid = [](const RelativePoseData& d, const std::string& word) {
    const SolveResult r = SolveRelativePose(d, SolveOptions{});
    EXPECT_EQ(r.status, "invalid_input");
    EXPECT_NE(r.message.find(word), std::string::npos) << r.message;
  };
  RelativePoseData few = s.data;
  few.pixels1.resize(4);
  few.pixels2.resize(4);
  expect_invalid(few, "at least 5");
  RelativePoseData mismatch = s.data;
  mismatch.pixels2.pop_back();
  expect_invalid(mismatch, "pixels2");
  RelativePoseData nan = s.data;
  nan.pixels1[3].x() = std::nan("");
  expect_invalid(nan, "non-finite");
  RelativePoseData badk = s.data;
  badk.K2(0, 0) = -1.0;
  expect_invalid(badk, "K1 and K2");
  RelativePoseData eps = s.data;
  eps.epsilon = 0.0;
  expect_invalid(eps, "epsilon");
  RelativePoseData same = s.data;
  for (auto& p : same.pixels1) p = same.pixels1[0];
  expect_invalid(same, "identical");
  // Pure rotation: view 2 is view 1 rotated, no translation.
  RelativePoseData rot = s.data;
  const Eigen::Matrix3d R = RotationFromAngleAxis(Eigen::Vector3d(0.02, -0.05, 0.01));
  const auto f1 = rot.Bearings1();
  for (int i = 0; i < rot.size(); ++i) rot.pixels2[i] = (rot.K2 * (R * f1[i])).hnormalized();
  expect_invalid(rot, "zero parallax");
  // Planar scene: points on the plane Z = 5 in view 1.
  RelativePoseData plane = s.data;
  for (int i = 0; i < plane.size(); ++i) {
    const Eigen::Vector3d X1 = 5.0 / f1[i].z() * f1[i];
    plane.pixels2[i] = (plane.K2 * (s.truth.R * X1 + s.truth.t)).hnormalized();
  }
  expect_invalid(plane, "homography");
}

}  // namespace
}  // namespace certigeo::relative_pose
