// Triangulate(): exactness on noise-free tracks, outliers, bound validity, the certificate's
// invariant (certified => cost equals bound) and the coplanar-cameras trap of Appendix A.
#include <cmath>
#include <random>
#include <string>

#include <gtest/gtest.h>

#include "problems/triangulation/triangulation.h"
#include "tests/triangulation/scene_util.h"

namespace certigeo::triangulation {
namespace {

TriangulationResult SolveWith(TriangulationProblem p, Relaxation r, bool fast = true) {
  p.relaxation = r;
  SolveOptions o;
  o.dual_certificate_first = fast;
  return Triangulate(p, o);
}

TEST(Triangulate, NoiseFreeTracksAreCertifiedWithTheExactPoint) {
  for (Relaxation r : {Relaxation::T, Relaxation::RT, Relaxation::TF, Relaxation::Auto}) {
    for (int seed = 0; seed < 3; ++seed) {
      const SyntheticTrack tr = MakeSyntheticTrack(4, 0, 0.0, 10 + seed);
      const TriangulationResult res = SolveWith(tr.problem, r, /*fast=*/false);
      EXPECT_TRUE(res.certified) << RelaxationName(r) << " seed " << seed << ": " << res.message;
      EXPECT_LT((res.point - tr.truth).norm(), 1e-6) << RelaxationName(r);
      EXPECT_LT(res.cost, 1e-6);
      EXPECT_EQ(res.inliers.size(), 4u);
    }
  }
}

TEST(Triangulate, PlantedOutliersAreFound) {
  for (int seed = 0; seed < 4; ++seed) {
    SyntheticTrack tr = MakeSyntheticTrack(7, 2, 1.0, 100 + seed);
    // 20 px instead of 200: a uniform outlier then almost never lands near the projection.
    tr.problem.threshold_px.assign(7, 20.0);
    const TriangulationResult res = SolveWith(tr.problem, Relaxation::Auto);
    ASSERT_TRUE(res.certified) << res.message;
    EXPECT_EQ(res.inliers, tr.planted_inliers);
    EXPECT_LT((res.point - tr.truth).norm(), 0.05);
    EXPECT_LE(res.cost, TlsCost(tr.problem, tr.truth) + 1e-9);
    EXPECT_NEAR(res.cost, TlsCost(tr.problem, res.point), 1e-9 * (1.0 + res.cost));
  }
}

TEST(Triangulate, LowerBoundIsValidForTruthAndRandomPoints) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> cube(-1.0, 1.0);
  for (Relaxation r : {Relaxation::RT, Relaxation::RTF}) {
    for (int seed = 0; seed < 3; ++seed) {
      const int n = r == Relaxation::RTF ? 3 : 6;
      const SyntheticTrack tr = MakeSyntheticTrack(n, 1, 30.0, 200 + seed);
      const TriangulationResult res = SolveWith(tr.problem, r, /*fast=*/false);
      ASSERT_TRUE(std::isfinite(res.lower_bound)) << res.message;
      const double slack = 1e-6 * (1.0 + res.lower_bound);
      EXPECT_LE(res.lower_bound, TlsCost(tr.problem, tr.truth) + slack);
      EXPECT_LE(res.lower_bound, res.cost + slack);
      for (int k = 0; k < 50; ++k) {
        const Eigen::Vector3d X(cube(rng), cube(rng), cube(rng));
        EXPECT_LE(res.lower_bound, TlsCost(tr.problem, X) + slack);
      }
    }
  }
}

TEST(Triangulate, CertifiedMeansCostEqualsBound) {
  int certified = 0;
  for (int seed = 0; seed < 8; ++seed) {
    const SyntheticTrack tr = MakeSyntheticTrack(5, seed % 3, 20.0, 300 + seed);
    const TriangulationResult res = SolveWith(tr.problem, Relaxation::RT);
    if (!res.certified) continue;
    ++certified;
    EXPECT_NEAR(res.cost, res.lower_bound, 1e-5 * std::max(res.cost, 1.0));
    EXPECT_NEAR(res.cost, TlsCost(tr.problem, res.point), 1e-9 * (1.0 + res.cost));
  }
  EXPECT_GE(certified, 4);
}

TEST(Triangulate, CoplanarCamerasAreNotFalselyCertified) {
  // All centres and the point in one plane: the epipolar relaxations are rank one at
  // reprojections that no 3D point explains (Appendix A).  Certification must fail or, when it
  // succeeds, the point must really attain the bound.
  for (Relaxation r : {Relaxation::T, Relaxation::RT}) {
    for (unsigned seed = 0; seed < 3; ++seed) {
      Eigen::Vector3d truth;
      const TriangulationProblem p = testing::CoplanarScene(4, 5.0, seed, &truth);
      const TriangulationResult res = SolveWith(p, r, /*fast=*/false);
      EXPECT_LE(res.lower_bound, res.cost + 1e-6);
      if (r == Relaxation::T) {
        // the bound is the sum of squared distances to the plane's image lines: well below
        // what any point attains with 5 px noise in both coordinates
        EXPECT_FALSE(res.certified) << "seed " << seed << ": " << res.message;
      }
      if (res.certified) {
        EXPECT_NEAR(res.cost, res.lower_bound, 1e-5 * std::max(res.cost, 1.0));
      }
    }
  }
}

TEST(Triangulate, FastPathAgreesWithFullSolve) {
  for (int seed = 0; seed < 4; ++seed) {
    const SyntheticTrack tr = MakeSyntheticTrack(6, 1, 5.0, 400 + seed);
    const TriangulationResult fast = SolveWith(tr.problem, Relaxation::RT, true);
    const TriangulationResult full = SolveWith(tr.problem, Relaxation::RT, false);
    ASSERT_TRUE(full.certified) << full.message;
    ASSERT_TRUE(fast.certified) << fast.message;
    EXPECT_LT((fast.point - full.point).norm(), 1e-6);
    EXPECT_NEAR(fast.lower_bound, full.lower_bound, 1e-5 * std::max(full.cost, 1.0));
    EXPECT_EQ(fast.inliers, full.inliers);
  }
}

// RTF at n = 25 (the paper's MOSEK ran out of memory there): the fast path certifies it
// without the full SDP (~32000 constraints).  When the dual certificate is not found (here:
// no multiplier search), the full solve is not attempted past max_sdp_constraints; the answer
// is uncertified with a bound that is still valid.
TEST(Triangulate, LargeRtfIsCertifiedByTheFastPathAndNeverAttemptsTheHugeSdp) {
  SyntheticTrack tr = MakeSyntheticTrack(25, 8, 20.0, 4242);
  tr.problem.relaxation = Relaxation::RTF;
  SolveOptions o;
  const TriangulationResult res = Triangulate(tr.problem, o);
  ASSERT_TRUE(res.certified) << res.message;
  EXPECT_TRUE(res.dual_certificate);
  EXPECT_EQ(res.sdp_iterations, 0);
  EXPECT_NEAR(res.cost, res.lower_bound, 1e-5 * res.cost);
  EXPECT_LE(res.lower_bound, TlsCost(tr.problem, tr.truth, nullptr) * (1.0 + 1e-9));

  o.multiplier_search_iters = 0;
  const TriangulationResult capped = Triangulate(tr.problem, o);
  EXPECT_FALSE(capped.certified);
  EXPECT_EQ(capped.sdp_iterations, 0);
  EXPECT_NE(capped.message.find("full-solve limit"), std::string::npos) << capped.message;
  if (std::isfinite(capped.lower_bound)) {
    EXPECT_LE(capped.lower_bound, res.cost * (1.0 + 1e-9));
  }
}

TEST(Triangulate, RejectsBadInput) {
  SyntheticTrack tr = MakeSyntheticTrack(3, 0, 1.0, 1);
  std::string why;
  TriangulationProblem one = tr.problem;
  one.cameras.resize(1);
  one.observations.resize(1);
  one.threshold_px.resize(1);
  EXPECT_FALSE(one.Validate(&why));
  EXPECT_NE(why.find("at least 2 views"), std::string::npos);

  TriangulationProblem nan = tr.problem;
  nan.observations[1].x() = std::nan("");
  EXPECT_FALSE(nan.Validate(&why));

  TriangulationProblem badR = tr.problem;
  badR.cameras[0].R *= 1.1;
  EXPECT_FALSE(badR.Validate(&why));
  EXPECT_NE(why.find("rotation"), std::string::npos);

  TriangulationProblem badK = tr.problem;
  badK.cameras[2].K(1, 1) = -5.0;
  EXPECT_FALSE(badK.Validate(&why));
  EXPECT_EQ(Triangulate(badK, SolveOptions()).status, "invalid_input");

  // Observations of a point behind three forward-looking cameras (projected ignoring the
  // sign of the depth): the only explanation lies behind every camera.
  TriangulationProblem behind;
  const Eigen::Vector3d Xb(0.1, 0.2, -3.0);
  for (const Eigen::Vector3d& c : {Eigen::Vector3d(-0.5, 0, 0), Eigen::Vector3d(0.5, 0, 0),
                                  Eigen::Vector3d(0, 0.5, 0)}) {
    Camera cam;
    cam.K << 1000, 0, 500, 0, 1000, 400, 0, 0, 1;
    cam.t = -c;
    const Eigen::Vector3d u = cam.K * (Xb + cam.t);
    behind.cameras.push_back(cam);
    behind.observations.push_back(u.head<2>() / u.z());
    behind.threshold_px.push_back(5.0);
  }
  const TriangulationResult res = Triangulate(behind, SolveOptions());
  EXPECT_EQ(res.status, "invalid_input") << res.message;
  EXPECT_FALSE(res.certified);
  // Without the depth test (the paper's TLS) the same observations are simply consistent.
  behind.cheirality = false;
  const TriangulationResult free = Triangulate(behind, SolveOptions());
  ASSERT_TRUE(free.certified) << free.status << ": " << free.message;
  EXPECT_LT((free.point - Xb).norm(), 1e-6);
  EXPECT_LT(free.cost, 1e-6);
  EXPECT_EQ(free.inliers.size(), 3u);
}

}  // namespace
}  // namespace certigeo::triangulation

namespace certigeo::triangulation {
namespace {

// RTF solved by the interior-point method (no fast path) on a track whose relaxation optimum
// is not unique: the solver's solution has rank > 1 (lambda2/lambda1 ~ 4e-4, far above
// rank_tol), yet the recovered point's lift is feasible and attains the bound, which certifies
// it.  The cost must agree with the independent inlier-set route (auto).  (Seed 5024, used
// before, ended at lambda2/lambda1 ~ 2e-5 and became rank one by round-off after a solver change:
// where the interior-point method lands on a non-unique optimal face is not part of the contract.)
TEST(Triangulate, NonUniqueRelaxationOptimumIsCertifiedByThePointsLift) {
  SyntheticTrack tr = MakeSyntheticTrack(4, 2, 1.0, 5020);
  const TriangulationResult rtf = SolveWith(tr.problem, Relaxation::RTF, /*fast=*/false);
  ASSERT_TRUE(rtf.certified) << rtf.message;
  EXPECT_NE(rtf.message.find("lift"), std::string::npos) << rtf.message;
  ASSERT_EQ(rtf.eigenvalues.size(), 2u);  // the lift's: rank one
  EXPECT_EQ(rtf.eigenvalues[1], 0.0);
  EXPECT_NEAR(rtf.cost, rtf.lower_bound, 1e-5 * std::max(rtf.cost, 1.0));
  const TriangulationResult reference = SolveWith(tr.problem, Relaxation::Auto);
  ASSERT_TRUE(reference.certified) << reference.message;
  EXPECT_NEAR(rtf.cost, reference.cost, 2e-5 * std::max(rtf.cost, 1.0));
  EXPECT_EQ(rtf.inliers, reference.inliers);
}

// The depth test decides the optimum.  Sec. 6.1 track (n = 3, one outlier, sigma = 80 px; the
// `bench triangulation --sweep` seed of trial 7) whose best two-view point lies behind a camera:
// the paper's TLS (cheirality = false) scores that point by its projections, and RTF without the
// cheirality rows is tight there; with the depth test (the default) that point is not an inlier
// of its views and its cost is worse (RTF with the cheirality rows does not certify it today).
// Both results must stay consistent: the depth-free optimum bounds the depth-tested cost.
TEST(Triangulate, CheiralityOffIsThePapersTls) {
  SyntheticTrack tr = MakeSyntheticTrack(3, 1, 80.0, 66552031);
  TriangulationProblem paper = tr.problem;
  paper.cheirality = false;
  const TriangulationResult free = SolveWith(paper, Relaxation::RTF);
  ASSERT_TRUE(free.certified) << free.message;
  EXPECT_NEAR(free.cost, TlsCost(paper, free.point), 1e-9 * free.cost);
  EXPECT_NEAR(free.cost, free.lower_bound, 1e-5 * free.cost);
  ASSERT_GE(free.inliers.size(), 2u);
  bool behind = false;
  for (int i : free.inliers) {
    const Camera& cam = paper.cameras[i];
    behind |= (cam.R * free.point + cam.t).z() < 0.0;
  }
  EXPECT_TRUE(behind) << "the paper's optimum here is a point behind an inlier camera";
  // The same point under the depth test: the views it is behind no longer count.
  EXPECT_GT(TlsCost(tr.problem, free.point), free.cost);

  const TriangulationResult depth = SolveWith(tr.problem, Relaxation::RTF);
  EXPECT_GE(depth.cost, free.cost);
  EXPECT_GE(depth.lower_bound, free.cost - 1e-5 * free.cost);  // cheirality rows: stronger
  EXPECT_LE(depth.lower_bound, depth.cost);
  for (int i : depth.inliers) {
    const Camera& cam = tr.problem.cameras[i];
    EXPECT_GT((cam.R * depth.point + cam.t).z(), 0.0) << "inlier " << i << " behind its camera";
  }
}

// A track on which no two views agree (every observation moved 300 px in its own direction,
// 10 px threshold): the optimum has one inlier, a point on a view's ray with every other view
// truncated, cost 2 c.  The relaxations' bounds are capped by exactly that cost, so the ray point
// attains the bound and is certified (auto and RTF alike).
TEST(Triangulate, NoTwoViewsAgreeGivesTheCertifiedOneViewPoint) {
  SyntheticTrack tr = MakeSyntheticTrack(3, 0, 0.0, 31);
  const double shift[3][2] = {{300.0, 0.0}, {-220.0, 250.0}, {0.0, -300.0}};
  for (int i = 0; i < 3; ++i) tr.problem.observations[i] += Eigen::Vector2d(shift[i][0], shift[i][1]);
  tr.problem.threshold_px.assign(3, 10.0);
  for (Relaxation r : {Relaxation::Auto, Relaxation::RTF}) {
    const TriangulationResult res = SolveWith(tr.problem, r);
    ASSERT_TRUE(res.certified) << RelaxationName(r) << ": " << res.message;
    EXPECT_NEAR(res.cost, 200.0, 1e-9) << RelaxationName(r);
    EXPECT_NEAR(res.lower_bound, 200.0, 2e-3) << RelaxationName(r);
    EXPECT_EQ(res.inliers.size(), 1u) << RelaxationName(r);
    EXPECT_NE(res.message.find("ray"), std::string::npos) << res.message;
    EXPECT_NEAR(res.cost, TlsCost(tr.problem, res.point), 1e-9);
  }
}

}  // namespace
}  // namespace certigeo::triangulation
