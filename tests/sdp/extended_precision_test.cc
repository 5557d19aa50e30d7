// The extended-precision re-solve (sdp/extended_precision.h): what it computes, when it applies,
// and when the solver runs it.
#include "sdp/extended_precision.h"

#include <cmath>
#include <string>
#include <vector>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "sdp/builders.h"
#include "sdp/certificate.h"
#include "sdp/solver.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp {
namespace {

using internal::ExtendedPrecisionApplies;
using internal::HaveExtendedPrecision;
using internal::SolveExtendedPrecision;
using testing::RandomSpd;
using testing::RandomSymmetric;
using testing::TestRng;

// The upper triangle of a dense symmetric matrix as block `block` of a sparse block matrix.
void AddDense(int block, const Eigen::MatrixXd& M, SparseBlockMatrix* out) {
  for (int r = 0; r < M.rows(); ++r) {
    for (int c = r; c < M.cols(); ++c) out->Add(block, r, c, M(r, c));
  }
}

// min t s.t. t I - S >= 0: the value is lambda_max(S), known to round-off from Eigen.
ConicProblem MaxEigenvalueProblem(const Eigen::MatrixXd& S) {
  const int n = static_cast<int>(S.rows());
  SparseBlockMatrix F0, F1;
  AddDense(0, -S, &F0);
  for (int i = 0; i < n; ++i) F1.Add(0, i, i, 1.0);
  return FromLmiForm({{ConeKind::PSD, n}}, Eigen::VectorXd::Ones(1), F0, {F1});
}

// A strictly feasible primal-dual pair with several variables, a PSD block and an LP block:
// F0 positive definite makes y = 0 strictly feasible; c_i = <F_i, X0> with X0 positive
// definite makes X0 strictly feasible for the dual.  So the optimum is attained on both sides.
ConicProblem RandomMixedProblem(std::mt19937_64& rng, int n, int lp, int m) {
  std::normal_distribution<double> g;
  SparseBlockMatrix F0;
  AddDense(0, RandomSpd(rng, n, 0.5), &F0);
  for (int r = 0; r < lp; ++r) F0.Add(1, r, r, 1.0 + std::abs(g(rng)));
  const Eigen::MatrixXd X0 = RandomSpd(rng, n, 0.5);
  Eigen::VectorXd x0(lp);
  for (int r = 0; r < lp; ++r) x0[r] = 0.5 + std::abs(g(rng));
  std::vector<SparseBlockMatrix> F(static_cast<size_t>(m));
  Eigen::VectorXd c(m);
  for (int i = 0; i < m; ++i) {
    const Eigen::MatrixXd Fi = RandomSymmetric(rng, n);
    Eigen::VectorXd fi(lp);
    for (int r = 0; r < lp; ++r) fi[r] = g(rng);
    AddDense(0, Fi, &F[static_cast<size_t>(i)]);
    for (int r = 0; r < lp; ++r) F[static_cast<size_t>(i)].Add(1, r, r, fi[r]);
    c[i] = (Fi.cwiseProduct(X0)).sum() + fi.dot(x0);
  }
  return FromLmiForm({{ConeKind::PSD, n}, {ConeKind::Nonnegative, lp}}, c, F0, F);
}

TEST(ExtendedPrecision, ReachesGapsBeyondDoublePrecision) {
  if (!HaveExtendedPrecision()) GTEST_SKIP() << "no 113-bit floating-point type in this build";
  auto rng = TestRng();
  for (int n : {3, 8}) {
    const Eigen::MatrixXd S = RandomSymmetric(rng, n);
    const ConicProblem p = MaxEigenvalueProblem(S);
    Settings s;
    s.tol_gap_rel = s.tol_feas = 1e-24;  // far below what double could measure
    const auto r = SolveExtendedPrecision(p, s, 0.0);
    ASSERT_FALSE(r.points.empty()) << r.stop_reason;
    const auto& best = r.points.front();
    // Double precision stalls near 1e-12 on such problems; 113 bits go far beyond (the step
    // lengths, taken from double eigenvalues, end the progress at ~1e-18).
    EXPECT_LT(best.gap_rel, 1e-16) << "n = " << n << ", " << r.stop_reason;
    const double lambda_max = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues()
                                  .maxCoeff();
    // The rounded y is within round-off of the eigenvalue (Eigen's own error is ~n eps |S|).
    EXPECT_NEAR(best.y[0], lambda_max, 1e-13 * (1.0 + std::abs(lambda_max))) << "n = " << n;
    // history_y[k] is iterate k, the initial point being iterate 0.
    EXPECT_EQ(static_cast<int>(r.history_y.size()), r.iterations + 1);
    EXPECT_EQ(r.history_y[static_cast<size_t>(best.iteration)], best.y);
  }
}

TEST(ExtendedPrecision, AgreesWithTheDoubleSolverAndCertifiesInDouble) {
  if (!HaveExtendedPrecision()) GTEST_SKIP() << "no 113-bit floating-point type in this build";
  auto rng = TestRng();
  for (int trial = 0; trial < 3; ++trial) {
    const ConicProblem p = RandomMixedProblem(rng, 6 + 2 * trial, 3, 5 + trial);
    const Settings s;
    const Solution ref = Solve(p, s);
    ASSERT_EQ(ref.status, Status::Solved) << ref.message;
    EXPECT_FALSE(ref.extended_precision) << "the fallback runs only after a numerical_error";
    const auto r = SolveExtendedPrecision(p, s, 0.0);
    ASSERT_FALSE(r.points.empty()) << r.stop_reason;
    const auto& best = r.points.front();
    EXPECT_EQ(r.stop_reason, "tolerances met");
    Solution ext;
    ext.status = Status::Solved;
    ext.y = best.y;
    ext.X = best.X;
    ext.cert = ComputeCertificate(p, ext.y, ext.X, 0.0);
    std::string why;
    EXPECT_TRUE(VerifyCertificate(p, ext, s, &why)) << "trial " << trial << ": " << why;
    const double scale = 1.0 + std::abs(ref.cert.primal_obj);
    EXPECT_NEAR(ext.cert.primal_obj, ref.cert.primal_obj, 1e-7 * scale) << "trial " << trial;
    EXPECT_NEAR(ext.cert.dual_obj, ref.cert.dual_obj, 1e-7 * scale) << "trial " << trial;
    // The listed points are the best iterate and earlier ones, in that order.
    for (size_t k = 1; k < r.points.size(); ++k) {
      EXPECT_LT(r.points[k].iteration, r.points[k - 1].iteration);
    }
  }
}

TEST(ExtendedPrecision, StopsAtItsTimeLimit) {
  if (!HaveExtendedPrecision()) GTEST_SKIP() << "no 113-bit floating-point type in this build";
  auto rng = TestRng();
  const ConicProblem p = RandomMixedProblem(rng, 10, 2, 8);
  const auto r = SolveExtendedPrecision(p, Settings(), 1e-9);
  EXPECT_EQ(r.stop_reason, "time limit");
  EXPECT_LE(r.iterations, 1);
}

TEST(ExtendedPrecision, AppliesToSmallPsdAndLpProblemsOnly) {
  auto rng = TestRng();
  std::string why;
  const bool have = HaveExtendedPrecision();
  EXPECT_EQ(ExtendedPrecisionApplies(RandomMixedProblem(rng, 6, 3, 5), &why), have) << why;

  // Second-order and zero cones: not implemented, refused with the cone's name.
  ConicProblem soc;
  soc.cones = {{ConeKind::SecondOrder, 3}};
  soc.c = Eigen::VectorXd::Ones(1);
  soc.A.resize(1);
  soc.A[0].Add(0, 0, 0, 1.0);
  soc.A0.Add(0, 1, 1, 1.0);
  soc.Normalize();
  why.clear();
  EXPECT_FALSE(ExtendedPrecisionApplies(soc, &why));
  EXPECT_FALSE(why.empty());
  ConicProblem zero = soc;
  zero.cones = {{ConeKind::Zero, 3}};
  why.clear();
  EXPECT_FALSE(ExtendedPrecisionApplies(zero, &why));
  EXPECT_FALSE(why.empty());

  // A 120 x 120 block with 400 variables: ~m n^3 = 7e8 multiplications per iteration.
  if (have) {
    ConicProblem big;
    big.cones = {{ConeKind::PSD, 120}};
    big.c = Eigen::VectorXd::Ones(400);
    big.A.resize(400);
    for (int i = 0; i < 400; ++i) big.A[static_cast<size_t>(i)].Add(0, i % 120, (i * 7) % 120, 1.0);
    big.A0.Add(0, 0, 0, 1.0);
    big.Normalize();
    why.clear();
    EXPECT_FALSE(ExtendedPrecisionApplies(big, &why));
    EXPECT_NE(why.find("too large"), std::string::npos) << why;
  }
}

}  // namespace
}  // namespace certigeo::sdp
