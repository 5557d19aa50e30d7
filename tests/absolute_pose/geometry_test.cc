// Building blocks of the absolute-pose module: criterion, scenes, P3P, and the validity of every
// bound against the planted pose (a bound below the truth's consensus would be a bug).
#include <algorithm>
#include <cmath>
#include <random>

#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "problems/absolute_pose/absolute_pose.h"
#include "problems/absolute_pose/conflict_graph.h"
#include "problems/absolute_pose/incumbent_search.h"
#include "problems/absolute_pose/pose_fit.h"
#include "problems/absolute_pose/pose_geometry.h"
#include "problems/absolute_pose/pose_module.h"
#include "problems/absolute_pose/pose_space_bound.h"
#include "problems/absolute_pose/relaxation.h"
#include "sdp/solver.h"

namespace certigeo::absolute_pose {
namespace {

TEST(AbsolutePoseCriterion, ErrorsAndDepth) {
  AbsolutePoseData d;
  d.K << 100, 0, 50, 0, 100, 40, 0, 0, 1;
  d.epsilon = 1.0;
  d.points = {{0, 0, 2}, {0.01, 0, 2}, {0, 0, -2}, {1, 1, 4}};
  d.pixels = {{50, 40}, {50, 40}, {50, 40}, {75, 65}};
  const PoseModel id;
  const std::vector<double> e = ReprojectionErrors(d, id);
  EXPECT_NEAR(e[0], 0.0, 1e-12);
  EXPECT_NEAR(e[1], 0.5, 1e-12);
  EXPECT_TRUE(std::isinf(e[2]));  // behind the camera
  EXPECT_NEAR(e[3], 0.0, 1e-12);
  EXPECT_EQ(InlierSet(d, id), (std::vector<int>{0, 1, 3}));
}

TEST(AbsolutePoseScene, PlantedInliersAreInliersOfTheTruth) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.45, 0.5, 2.0, 7);
  EXPECT_EQ(s.planted_inliers.size(), 22u);
  const std::vector<int> in = InlierSet(s.data, s.truth);
  EXPECT_TRUE(std::includes(in.begin(), in.end(), s.planted_inliers.begin(),
                            s.planted_inliers.end()));
  std::string why;
  EXPECT_TRUE(s.data.Validate(&why)) << why;
  // Deterministic in the seed.
  const SyntheticScene again = MakeSyntheticScene(40, 0.45, 0.5, 2.0, 7);
  EXPECT_EQ(again.data.pixels[5], s.data.pixels[5]);
}

TEST(AbsolutePoseP3P, RecoversTheTruthFromExactData) {
  const SyntheticScene s = MakeSyntheticScene(3, 0.0, 0.0, 2.0, 3);
  const Eigen::Matrix3d Kinv = s.data.K.inverse();
  Eigen::Vector3d X[3], f[3];
  for (int k = 0; k < 3; ++k) {
    X[k] = s.data.points[k];
    f[k] = (Kinv * s.data.pixels[k].homogeneous()).normalized();
  }
  const std::vector<PoseModel> sols = SolveP3P(X, f);
  ASSERT_FALSE(sols.empty());
  double best = 1e9;
  for (const PoseModel& m : sols) {
    best = std::min(best, (m.R - s.truth.R).norm() + (m.t - s.truth.t).norm());
  }
  EXPECT_LT(best, 1e-6);
}

TEST(AbsolutePoseRansac, FindsThePlantedConsensus) {
  const SyntheticScene s = MakeSyntheticScene(40, 0.45, 0.5, 2.0, 11);
  RansacOptions o;
  o.seed = 1;
  const Candidate c = RansacPose(s.data, o);
  EXPECT_GE(c.inliers.size(), s.planted_inliers.size());
  EXPECT_EQ(c.inliers, InlierSet(s.data, c.model));
}

TEST(AbsolutePoseRelaxation, YBoundHoldsForTheTruthAndTheRelaxedOptimum) {
  // layout.y_bound turns the solver's safe lower bound into a proof, so it must bound every
  // feasible y: the planted pose (with z = 0 on its inliers) and the relaxation's optimum.
  for (int seed = 0; seed < 4; ++seed) {
    const SyntheticScene s = MakeSyntheticScene(12, 0.3, 0.5, 2.0, 300 + seed);
    const CameraCenterBall dom = DefaultDomain(s.data, {CameraCenter(s.truth)});
    const PoseGeometry geo(s.data, dom);
    std::vector<bnb::Fix> state(s.data.size(), bnb::Fix::Free);
    for (int i : InlierSet(s.data, s.truth)) {
      if (i % 3 == 0) state[i] = bnb::Fix::Zero;
    }
    RelaxationLayout layout;
    const sdp::ConicProblem p = BuildRelaxation(s.data, geo, state, RelaxationOptions(), &layout);
    ASSERT_GT(layout.y_bound, 0.0);
    const double truth_max =
        std::max(s.truth.R.cwiseAbs().maxCoeff(), s.truth.t.cwiseAbs().maxCoeff());
    EXPECT_LE(truth_max, layout.y_bound) << seed;
    const sdp::Solution sol = sdp::Solve(p);
    ASSERT_TRUE(sdp::IsOptimal(sol.status)) << sol.message;
    EXPECT_LE(sol.y.lpNorm<Eigen::Infinity>(), layout.y_bound) << seed;
    EXPECT_LT(layout.y_bound, 1e3) << "a bound this loose would make the charge useless";
  }
}

class BoundValidity : public ::testing::TestWithParam<int> {};

TEST_P(BoundValidity, NoBoundCutsTheTruth) {
  const SyntheticScene s = MakeSyntheticScene(14, 0.35, 0.5, 2.0, 100 + GetParam());
  const std::vector<int> truth_in = InlierSet(s.data, s.truth);
  const int n = s.data.size();
  const CameraCenterBall dom = DefaultDomain(s.data, {CameraCenter(s.truth)});
  ASSERT_TRUE(InDomain(dom, s.truth));
  const PoseGeometry geo(s.data, dom);
  // Truth inliers never conflict; their pair cuts hold for the true rotation.
  const ConflictGraph graph(s.data, geo);
  for (size_t a = 0; a < truth_in.size(); ++a) {
    for (size_t b = a + 1; b < truth_in.size(); ++b) {
      EXPECT_FALSE(graph.Conflict(truth_in[a], truth_in[b]));
      PairCut cut;
      if (MakePairCut(s.data, geo, truth_in[a], truth_in[b], &cut)) {
        EXPECT_GE(cut.h.dot(s.truth.R * cut.g), cut.c);
      }
    }
  }
  // Nodes consistent with the truth: random fixings that agree with its inlier set.
  std::mt19937_64 rng(GetParam());
  ModuleOptions mo;
  mo.pose_space_boxes = 20000;
  mo.leaf_max_cubes = 200;
  const PoseModule module(s.data, dom, mo);
  const int truth_outliers = n - static_cast<int>(truth_in.size());
  for (int trial = 0; trial < 4; ++trial) {
    bnb::Node node;
    node.state.assign(n, bnb::Fix::Free);
    for (int i = 0; i < n; ++i) {
      if (std::uniform_real_distribution<double>(0, 1)(rng) < 0.25) {
        const bool in = std::binary_search(truth_in.begin(), truth_in.end(), i);
        node.state[i] = in ? bnb::Fix::Zero : bnb::Fix::One;
      }
    }
    const auto ev = module.Evaluate(node);
    ASSERT_NE(ev.status, bnb::BoundStatus::Infeasible) << "trial " << trial;
    if (ev.status == bnb::BoundStatus::Valid) {
      EXPECT_LE(ev.lower_bound, truth_outliers + 1e-9);
    }
    EXPECT_LE(module.CombinatorialBound(node), truth_outliers + 1e-9);
    // Implied fixings must agree with the truth (no cutoff: only conflicts imply fixings).
    for (const bnb::Fixing& f : ev.implied) {
      EXPECT_FALSE(std::binary_search(truth_in.begin(), truth_in.end(), f.var)) << f.var;
    }
    const PoseSpaceResult ps = PoseSpaceBound(s.data, geo, node.state, -1, 20000);
    int allowed_truth = 0;
    for (int i : truth_in) allowed_truth += node.state[i] != bnb::Fix::One ? 1 : 0;
    EXPECT_GE(ps.upper_bound, allowed_truth);
  }
  // The anchor bound of boxes around the true centre covers the truth's consensus.
  std::vector<int> all(n);
  for (int i = 0; i < n; ++i) all[i] = i;
  for (double half : {2.0, 0.5, 0.05, 0.001}) {
    const Eigen::Vector3d offset = half * Eigen::Vector3d(0.3, -0.7, 0.5);
    EXPECT_GE(AnchorBound(s.data, geo, all, 0, CameraCenter(s.truth) + offset, half, nullptr),
              static_cast<int>(truth_in.size()))
        << half;
    // With truth inliers required the bound stays feasible.
    std::vector<int> cand = {truth_in[0], truth_in[1]};
    for (int i = 0; i < n; ++i) {
      if (i != truth_in[0] && i != truth_in[1]) cand.push_back(i);
    }
    EXPECT_GE(AnchorBound(s.data, geo, cand, 2, CameraCenter(s.truth) + offset, half, nullptr),
              static_cast<int>(truth_in.size()))
        << half;
  }
}

INSTANTIATE_TEST_SUITE_P(Scenes, BoundValidity, ::testing::Range(0, 4));

}  // namespace
}  // namespace certigeo::absolute_pose
