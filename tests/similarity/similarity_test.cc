// The similarity module end to end: planted outliers, bound validity, formulations, bad input.
#include <algorithm>
#include <random>

#include <Eigen/Eigenvalues>
#include <Eigen/Geometry>
#include <gtest/gtest.h>

#include "problems/similarity/incumbent_search.h"
#include "problems/similarity/minimax.h"
#include "problems/similarity/relaxation.h"
#include "problems/similarity/similarity_module.h"
#include "problems/similarity/solve_similarity.h"
#include "sdp/solver.h"
#include "tests/similarity/scene.h"

namespace certigeo::similarity {
namespace {

using testing::PlantedScene;
using testing::TestRng;

SolveOptions SerialOptions() {
  SolveOptions o;
  o.num_threads = 1;
  o.time_limit_s = 60.0;
  return o;
}

TEST(SimilarityOrbitope, RotationsSatisfyTheLmiAndScaledOnesDoNot) {
  auto rng = TestRng();
  for (int trial = 0; trial < 50; ++trial) {
    const SimilarityModel m = testing::RandomSimilarity(rng);
    std::vector<sdp::SparseBlockMatrix> A(9);
    AddOrbitopeMap(0, 0, &A);
    auto lmi = [&](const Eigen::Matrix3d& R, double alpha) {
      Eigen::Matrix4d M = alpha * Eigen::Matrix4d::Identity();
      for (int k = 0; k < 9; ++k) {
        for (const auto& e : A[k].parts[0].entries) {
          M(e.row, e.col) += R(k / 3, k % 3) * e.value;
          if (e.row != e.col) M(e.col, e.row) += R(k / 3, k % 3) * e.value;
        }
      }
      return Eigen::SelfAdjointEigenSolver<Eigen::Matrix4d>(M).eigenvalues().minCoeff();
    };
    EXPECT_GE(lmi(m.R, 1.0), -1e-12);
    EXPECT_GE(lmi(m.scale * m.R, m.scale), -1e-12 * m.scale);
    EXPECT_LT(lmi(1.1 * m.R, 1.0), -1e-3);  // outside conv SO(3)
  }
}

TEST(SimilaritySolve, PlantedOutliersAreFoundAndCertified) {
  auto rng = TestRng();
  for (double ratio : {0.15, 0.45, 0.75}) {
    for (int n : {30, 50}) {
      const auto scene = PlantedScene(rng, n, ratio);
      const SolveResult r = SolveSimilarity(scene.data, SerialOptions());
      ASSERT_EQ(r.status, "optimal") << n << " " << ratio << " " << r.message;
      EXPECT_EQ(r.inliers, scene.inliers) << n << " " << ratio;
      EXPECT_EQ(r.upper_bound, r.num_inliers);
      for (int i : r.inliers) EXPECT_LE(r.residuals[i], scene.data.epsilon);
      EXPECT_LT((r.model.R - scene.truth.R).norm(), 0.05);
      EXPECT_NEAR(r.model.scale, scene.truth.scale, 0.05 * scene.truth.scale);
    }
  }
}

// Exhaustive minimal samples: a lower bound on the optimum any certified answer must reach.
int ExhaustiveTripleConsensus(const SimilarityData& d) {
  int best = 0;
  for (int a = 0; a < d.size(); ++a) {
    for (int b = a + 1; b < d.size(); ++b) {
      for (int c = b + 1; c < d.size(); ++c) {
        Candidate cand;
        if (!FitSimilarity(d, {a, b, c}, &cand.model)) continue;
        cand.inliers = InlierSet(d, cand.model);
        LocalOptimize(d, &cand);
        best = std::max(best, static_cast<int>(cand.inliers.size()));
      }
    }
  }
  return best;
}

TEST(SimilaritySolve, NeverBelowExhaustiveSearchOnSmallScenes) {
  // Adversarial: outliers sit at 1.6 epsilon from the true model, so pairwise bounds prune
  // little and some inlier sets are feasible or not by a hair.  Every answer must be at least
  // the exhaustive-sample consensus and within its own bound; "optimal" must never be wrong.
  auto rng = TestRng();
  int certified = 0;
  const int trials = 5;
  for (int trial = 0; trial < trials; ++trial) {
    auto scene = PlantedScene(rng, 12, 0.4);
    std::uniform_real_distribution<double> u(-1.0, 1.0);
    for (int i = static_cast<int>(scene.inliers.size()); i < 12; ++i) {
      scene.data.target[i] = scene.truth.Apply(scene.data.source[i]) +
                             Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized() * 0.08;
    }
    const int exhaustive = ExhaustiveTripleConsensus(scene.data);
    const SolveResult r = SolveSimilarity(scene.data, SerialOptions());
    EXPECT_GE(r.num_inliers, exhaustive) << trial;
    EXPECT_GE(r.upper_bound, r.num_inliers) << trial;
    for (int i : r.inliers) EXPECT_LE(r.residuals[i], scene.data.epsilon);
    if (r.status == "optimal") {
      ++certified;
      EXPECT_EQ(r.upper_bound, r.num_inliers);
    } else {
      // Not certified is fine when it says so: numerical trouble, or the 60 s limit (one of
      // these adversarial scenes takes ~10 s in Release and hits it in the sanitizer build).
      EXPECT_TRUE(r.status == "numerical_trouble" || r.status == "time_limit")
          << trial << " " << r.status << " " << r.message;
    }
  }
  EXPECT_GE(certified, trials / 2) << "certified " << certified << " of " << trials;
}

TEST(SimilarityModule, BoundsNeverExceedTheGroundTruthOnConsistentNodes) {
  // For nodes whose fixings agree with the planted labelling, every bound must stay at or below
  // the planted outlier count (a valid bound may never cut the true solution).
  auto rng = TestRng();
  for (int trial = 0; trial < 6; ++trial) {
    const auto scene = PlantedScene(rng, 20, 0.5);
    const int truth_outliers = 20 - static_cast<int>(scene.inliers.size());
    for (Formulation f : {Formulation::PerPointBigM, Formulation::Faithful}) {
      ModuleOptions mo;
      mo.relaxation.formulation = f;
      SimilarityModule module(scene.data, mo);
      std::uniform_int_distribution<int> pick(0, 2);
      for (int k = 0; k < 10; ++k) {
        bnb::Node node;
        node.state.assign(20, bnb::Fix::Free);
        for (int i = 0; i < 20; ++i) {
          const bool in = std::binary_search(scene.inliers.begin(), scene.inliers.end(), i);
          if (pick(rng) == 0) node.state[i] = in ? bnb::Fix::Zero : bnb::Fix::One;
        }
        const auto ev = module.Evaluate(node);
        ASSERT_EQ(ev.status, bnb::BoundStatus::Valid);
        EXPECT_LE(ev.lower_bound, truth_outliers + 1e-6) << trial << " " << k;
        if (ev.incumbent) {
          EXPECT_GE(ev.incumbent->objective, ev.lower_bound - 1e-6);
        }
      }
    }
  }
}

// The relaxation comes out normalized (relaxation.cc writes the residual cones' entries
// straight into new parts and normalizes once), so sdp::Solve takes it without a copy, and
// valid, for both formulations, with and without the LMI, with fixed and free points.
TEST(SimilarityRelaxation, IsNormalizedAndValid) {
  auto rng = TestRng();
  const auto scene = PlantedScene(rng, 20, 0.3);
  std::vector<bnb::Fix> state(20, bnb::Fix::Free);
  for (int i = 0; i < 20; i += 4) state[i] = bnb::Fix::Zero;
  for (int i = 1; i < 20; i += 5) state[i] = bnb::Fix::One;
  for (Formulation f : {Formulation::PerPointBigM, Formulation::Faithful}) {
    for (bool lmi : {true, false}) {
      RelaxationOptions ro;
      ro.formulation = f;
      ro.use_lmi = lmi;
      RelaxationLayout layout;
      const sdp::ConicProblem p = BuildRelaxation(scene.data, state, ro, &layout);
      std::string why;
      EXPECT_TRUE(p.Validate(&why)) << why;
      EXPECT_TRUE(p.IsNormalized());
      // 20 points, 4 fixed as outliers: one residual cone for each of the other 16.
      const int lmi_blocks = lmi ? 1 : 0;
      EXPECT_EQ(static_cast<int>(p.cones.size()), lmi_blocks + 1 + 16);
    }
  }
}

TEST(SimilarityRelaxation, YBoundHoldsForTheTruthAndTheRelaxedOptimum) {
  // layout.y_bound turns the solver's safe lower bound into a proof, so it must bound every
  // feasible y: the planted similarity (S = sR, t, alpha = s) and the relaxation's optimum.
  auto rng = TestRng();
  for (int trial = 0; trial < 4; ++trial) {
    const auto scene = PlantedScene(rng, 14, 0.4);
    for (Formulation f : {Formulation::PerPointBigM, Formulation::Faithful}) {
      std::vector<bnb::Fix> state(14, bnb::Fix::Free);
      for (size_t k = 0; k < scene.inliers.size(); k += 3) state[scene.inliers[k]] = bnb::Fix::Zero;
      RelaxationOptions ro;
      ro.formulation = f;
      RelaxationLayout layout;
      const sdp::ConicProblem p = BuildRelaxation(scene.data, state, ro, &layout);
      ASSERT_GT(layout.y_bound, 0.0);
      const double truth_max = std::max({(scene.truth.scale * scene.truth.R).cwiseAbs().maxCoeff(),
                                         scene.truth.t.cwiseAbs().maxCoeff(), scene.truth.scale});
      EXPECT_LE(truth_max, layout.y_bound) << trial;
      const sdp::Solution sol = sdp::Solve(p);
      ASSERT_TRUE(sdp::IsOptimal(sol.status)) << sol.message;
      EXPECT_LE(sol.y.lpNorm<Eigen::Infinity>(), layout.y_bound) << trial;
      // With the bound passed, as the module does, the lower bound is a proof: at most the
      // planted outliers among the free points.
      sdp::Settings with_bound;
      with_bound.y_bound = layout.y_bound;
      const sdp::Solution sb = sdp::Solve(p, with_bound);
      ASSERT_TRUE(sdp::IsOptimal(sb.status)) << sb.message;
      int free_outliers = 0;
      for (int i = 0; i < 14; ++i) {
        const bool in = std::binary_search(scene.inliers.begin(), scene.inliers.end(), i);
        if (state[i] == bnb::Fix::Free && !in) ++free_outliers;
      }
      EXPECT_TRUE(std::isfinite(sb.cert.safe_lower_bound)) << trial;
      EXPECT_LE(sb.cert.safe_lower_bound, free_outliers + 1e-9) << trial;
    }
    RelaxationOptions no_lmi;
    no_lmi.use_lmi = false;
    RelaxationLayout layout;
    BuildRelaxation(scene.data, std::vector<bnb::Fix>(14, bnb::Fix::Free), no_lmi, &layout);
    EXPECT_EQ(layout.y_bound, 0.0) << "without the LMI no bound is claimed";
  }
}

TEST(SimilarityMinimax, LowerBoundIsBelowTheTruthAndProvesOutlierSetsInfeasible) {
  // The SDP minimax bound (solved with a y_bound from its feasible set) must stay below the
  // planted similarity's largest residual on planted inliers, and exceed epsilon once an
  // outlier (moved far away) joins the set.
  auto rng = TestRng();
  for (int trial = 0; trial < 4; ++trial) {
    const auto scene = PlantedScene(rng, 12, 0.25);
    const std::vector<double> res = Residuals(scene.data, scene.truth);
    double truth_max = 0.0;
    for (int i : scene.inliers) truth_max = std::max(truth_max, res[i]);
    const double lb = MinimaxLowerBound(scene.data, scene.inliers, /*use_lmi=*/true);
    ASSERT_TRUE(std::isfinite(lb)) << trial;
    EXPECT_LE(lb, truth_max) << trial;
    int outlier = -1;
    for (int i = 0; i < 12 && outlier < 0; ++i) {
      if (!std::binary_search(scene.inliers.begin(), scene.inliers.end(), i)) outlier = i;
    }
    ASSERT_GE(outlier, 0);
    std::vector<int> with_outlier = scene.inliers;
    with_outlier.push_back(outlier);
    std::sort(with_outlier.begin(), with_outlier.end());
    EXPECT_GT(MinimaxLowerBound(scene.data, with_outlier, true), scene.data.epsilon) << trial;
  }
}

TEST(SimilaritySolve, StructuredOutliersFromASecondSimilarity) {
  auto rng = TestRng();
  auto scene = PlantedScene(rng, 40, 0.5);  // 20 inliers of the truth
  const SimilarityModel other = testing::RandomSimilarity(rng);
  for (int i = 20; i < 30; ++i) scene.data.target[i] = other.Apply(scene.data.source[i]);
  const SolveResult r = SolveSimilarity(scene.data, SerialOptions());
  ASSERT_EQ(r.status, "optimal");
  EXPECT_EQ(r.inliers, scene.inliers);
}

TEST(SimilaritySolve, FormulationsAgree) {
  auto rng = TestRng();
  const auto scene = PlantedScene(rng, 16, 0.5);
  for (bool lmi : {true, false}) {
    for (Formulation f : {Formulation::PerPointBigM, Formulation::Faithful}) {
      SolveOptions o = SerialOptions();
      o.module.relaxation.use_lmi = lmi;
      o.module.relaxation.formulation = f;
      o.module.use_scale_bounds = false;  // the SDP alone must carry the proof
      const SolveResult r = SolveSimilarity(scene.data, o);
      ASSERT_EQ(r.status, "optimal") << lmi << " " << static_cast<int>(f);
      EXPECT_EQ(r.inliers, scene.inliers);
    }
  }
}

TEST(SimilaritySolve, BadInputIsRejected) {
  SimilarityData d;
  d.source = {{0, 0, 0}, {1, 0, 0}};
  d.target = d.source;
  EXPECT_EQ(SolveSimilarity(d, SolveOptions()).status, "invalid_input");
  d.source.push_back({2, 0, 0});  // collinear
  d.target.push_back({2, 0, 0});
  SolveResult r = SolveSimilarity(d, SolveOptions());
  EXPECT_EQ(r.status, "invalid_input");
  EXPECT_NE(r.message.find("collinear"), std::string::npos);
  d.source[2] = {0, 1, 0};
  d.target.pop_back();
  EXPECT_EQ(SolveSimilarity(d, SolveOptions()).status, "invalid_input");
  d.target.push_back({std::nan(""), 0, 0});
  EXPECT_EQ(SolveSimilarity(d, SolveOptions()).status, "invalid_input");
}

TEST(SimilaritySolve, ResultDoesNotDependOnThreadCount) {
  auto rng = TestRng();
  const auto scene = PlantedScene(rng, 40, 0.6);
  SolveOptions one = SerialOptions();
  SolveOptions two = SerialOptions();
  two.num_threads = 2;
  const SolveResult a = SolveSimilarity(scene.data, one);
  const SolveResult b = SolveSimilarity(scene.data, two);
  EXPECT_EQ(a.inliers, b.inliers);
  EXPECT_EQ(a.nodes, b.nodes);
  EXPECT_EQ(a.upper_bound, b.upper_bound);
}

}  // namespace
}  // namespace certigeo::similarity

namespace certigeo::similarity {
namespace {

double SumSquares(const SimilarityData& d, const SimilarityModel& m, const std::vector<int>& idx) {
  double s = 0.0;
  for (int i : idx) s += (m.Apply(d.source[i]) - d.target[i]).squaredNorm();
  return s;
}

// FitSimilarity is a hand-written Umeyama (fixed-size sums, for speed): it must agree with
// Eigen::umeyama, on noisy scenes, on nearly planar ones and on data whose covariance has a
// negative determinant (the reflection case, where the sign fix matters), and keep refusing
// collinear subsets.
TEST(SimilarityFit, MatchesEigenUmeyama) {
  auto rng = TestRng();
  std::normal_distribution<double> normal(0.0, 1.0);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 3 + trial;
    SimilarityData d;
    d.epsilon = 0.1;
    d.scale_min = 1e-3;
    d.scale_max = 1e3;
    const Eigen::Matrix3d R = Eigen::Quaterniond::UnitRandom().toRotationMatrix();
    const double flat = trial % 3 == 1 ? 1e-4 : 1.0;      // nearly planar clouds
    const double flip = trial % 3 == 2 ? -1.0 : 1.0;      // mirrored targets: reflection case
    for (int i = 0; i < n; ++i) {
      const Eigen::Vector3d u(normal(rng), normal(rng), flat * normal(rng));
      Eigen::Vector3d v = 2.5 * R * u + Eigen::Vector3d(1.0, -2.0, 0.5);
      v.x() *= flip;
      d.source.push_back(u);
      d.target.push_back(v + 0.05 * Eigen::Vector3d(normal(rng), normal(rng), normal(rng)));
    }
    std::vector<int> idx(n);
    for (int i = 0; i < n; ++i) idx[i] = i;
    SimilarityModel m;
    ASSERT_TRUE(FitSimilarity(d, idx, &m)) << trial;
    Eigen::Matrix3Xd src(3, n), dst(3, n);
    for (int i = 0; i < n; ++i) {
      src.col(i) = d.source[i];
      dst.col(i) = d.target[i];
    }
    const Eigen::Matrix4d T = Eigen::umeyama(src, dst, /*with_scaling=*/true);
    const double s = std::cbrt(T.topLeftCorner<3, 3>().determinant());
    EXPECT_NEAR(m.scale, s, 1e-9 * s) << trial;
    EXPECT_LT((m.R - T.topLeftCorner<3, 3>() / s).norm(), 1e-9) << trial;
    EXPECT_LT((m.t - T.topRightCorner<3, 1>()).norm(), 1e-9 * (1.0 + m.t.norm())) << trial;
    EXPECT_NEAR(m.R.determinant(), 1.0, 1e-12) << trial;
  }
  SimilarityData line;
  line.epsilon = 0.1;
  for (int i = 0; i < 5; ++i) {
    line.source.push_back(Eigen::Vector3d(i, 2.0 * i, -i));
    line.target.push_back(Eigen::Vector3d(i, 0.0, 1.0));
  }
  SimilarityModel m;
  EXPECT_FALSE(FitSimilarity(line, {0, 1, 2, 3, 4}, &m));
  EXPECT_FALSE(FitSimilarity(line, {0, 1}, &m));
}

TEST(SimilarityRefine, LmiLeastSquaresMatchesUmeyamaOnCleanData) {
  // Result 4.2 of the paper: the LMI-constrained least squares is a relaxation, so its optimum
  // is a lower bound on the cost of every similarity, Umeyama's included; the refined model is
  // never worse than Umeyama's closed form.
  auto rng = TestRng();
  for (int trial = 0; trial < 5; ++trial) {
    const auto scene = PlantedScene(rng, 30, 0.0);
    SimilarityModel umeyama, refined;
    ASSERT_TRUE(FitSimilarity(scene.data, scene.inliers, &umeyama));
    double relaxed = 0.0;
    ASSERT_TRUE(RefineOnInliers(scene.data, scene.inliers, &refined, &relaxed)) << trial;
    const double a = SumSquares(scene.data, umeyama, scene.inliers);
    const double b = SumSquares(scene.data, refined, scene.inliers);
    EXPECT_LE(b, a * (1.0 + 1e-12) + 1e-15) << trial;
    EXPECT_LE(relaxed, a * (1.0 + 1e-6)) << trial;
    EXPECT_GT(relaxed, 0.5 * a) << trial;  // and not a vacuous bound
    EXPECT_LT((refined.R - scene.truth.R).norm(), 0.05);
  }
}

}  // namespace
}  // namespace certigeo::similarity

#include "problems/similarity/rotation_search.h"

namespace certigeo::similarity {
namespace {

// Brute force: the largest subset for which one similarity makes every point an inlier,
// decided subset by subset with the exact rotation search (independent of the branch and
// bound).  Returns -1 if some decision was undecided before the answer was settled.
int BruteForceConsensus(const SimilarityData& d) {
  const int n = d.size();
  for (int k = n; k >= 3; --k) {
    for (unsigned mask = 0; mask < (1u << n); ++mask) {
      if (__builtin_popcount(mask) != k) continue;
      std::vector<int> idx;
      for (int i = 0; i < n; ++i) {
        if (mask & (1u << i)) idx.push_back(i);
      }
      SimilarityModel witness;
      const Decision dec = DecideCommonInliers(d, idx, RotationSearchOptions(), &witness);
      if (dec == Decision::Feasible) return k;
      if (dec == Decision::Undecided) return -1;
    }
  }
  return 0;
}

TEST(SimilaritySolve, AgreesWithBruteForceOverSubsets) {
  auto rng = TestRng();
  int compared = 0;
  for (int trial = 0; trial < 4; ++trial) {
    auto scene = PlantedScene(rng, 9, 0.45);
    // One outlier just outside the threshold, so the answer is not decided by distance alone.
    const int near = static_cast<int>(scene.inliers.size());
    scene.data.target[near] = scene.truth.Apply(scene.data.source[near]) +
                              Eigen::Vector3d(0.0, 0.0, 2.5 * scene.data.epsilon);
    const int brute = BruteForceConsensus(scene.data);
    if (brute < 0) continue;  // the brute force itself could not decide: nothing to compare
    ++compared;
    const SolveResult r = SolveSimilarity(scene.data, SerialOptions());
    ASSERT_EQ(r.status, "optimal") << trial;
    EXPECT_EQ(r.num_inliers, brute) << trial;
  }
  EXPECT_GE(compared, 3);
}

}  // namespace
}  // namespace certigeo::similarity
