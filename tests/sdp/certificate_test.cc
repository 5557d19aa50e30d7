// The safe bounds of the certificate hold against rounding: cases where the computed numbers
// alone would prove something false, rank-deficient optima that need the cone shift, and the
// upper bound taken from an earlier iterate.
#include <cmath>
#include <filesystem>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/builders.h"
#include "sdp/certificate.h"
#include "sdp/sdpa_io.h"
#include "sdp/solver.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp {
namespace {

namespace fs = std::filesystem;
using certigeo::sdp::testing::IntervalProblem;
using certigeo::sdp::testing::OneByOneProblem;
using certigeo::sdp::testing::TestRng;
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(Certificate, RoundingCannotMakeAnInfeasibleYAnUpperBound) {
  // Z(y) = a y1 - y2 with a the double just below 0.1, y = (1e17, 1e16): exactly
  // 1e17 a - 1e16 = -0.83 < 0, so y is infeasible; in floating point a y1 rounds to 1e16 and
  // the computed Z is exactly 0, whose eigenvalue 0 "passes" a plain cone test.
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 1}};
  p.c = Eigen::Vector2d(1.0, -1.0);
  p.A.resize(2);
  const double a = std::nextafter(0.1, 0.0);
  p.A[0].Add(0, 0, 0, a);
  p.A[1].Add(0, 0, 0, -1.0);
  p.Normalize();
  const Eigen::Vector2d y(1e17, 1e16);
  ASSERT_EQ(a * y[0] - y[1], 0.0) << "the rounding this test relies on did not happen";
  BlockMatrix X = BlockMatrix::Zeros(p.cones);
  const Certificate cert = ComputeCertificate(p, y, X, 0.0);
  EXPECT_GE(cert.min_eig_Z, 0.0);                 // the computed value looks feasible ...
  EXPECT_EQ(cert.safe_upper_bound, kInf);         // ... but proves nothing
  EXPECT_EQ(cert.upper_bound_y.size(), 0);
}

TEST(Certificate, ClearlyFeasibleYIsAnUpperBoundWithItsRounding) {
  // min y s.t. y - 1 >= 0 at y = 2: Z = 1, far inside.
  const ConicProblem p = OneByOneProblem();
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, 2.0);
  const Certificate cert = ComputeCertificate(p, y, BlockMatrix::Zeros(p.cones), 0.0);
  EXPECT_GT(cert.safe_upper_bound, 2.0);  // c'y = 2 exactly, plus its rounding allowance
  EXPECT_LE(cert.safe_upper_bound, 2.0 + 1e-14);
  ASSERT_EQ(cert.upper_bound_y.size(), 1);
  EXPECT_EQ(cert.upper_bound_y[0], 2.0);
}

// max eigenvalue of a random symmetric S as min t s.t. t I - S >= 0: the optimal X is the
// rank-one projector on the top eigenvector, so its other eigenvalues are zero to round-off
// and only the shift along I lets the repaired X be proven PSD.
struct MaxEigProblem {
  ConicProblem p;
  double opt = 0.0;
};

MaxEigProblem MakeMaxEig(int n, std::mt19937_64* rng) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd S = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(*rng); });
  S = 0.5 * (S + S.transpose()).eval();
  SparseBlockMatrix F0, F1;
  for (int i = 0; i < n; ++i) {
    F1.Add(0, i, i, 1.0);
    for (int j = i; j < n; ++j) F0.Add(0, i, j, -S(i, j));
  }
  MaxEigProblem m;
  m.p = FromLmiForm({{ConeKind::PSD, n}}, Eigen::VectorXd::Ones(1), F0, {F1});
  m.opt = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(S).eigenvalues().maxCoeff();
  return m;
}

TEST(Certificate, RankOneOptimumKeepsTightSafeBounds) {
  auto rng = TestRng();
  for (int trial = 0; trial < 5; ++trial) {
    const MaxEigProblem m = MakeMaxEig(6 + 3 * trial, &rng);
    const Solution sol = Solve(m.p);
    ASSERT_EQ(sol.status, Status::Solved) << sol.message;
    const double tol = 1e-7 * (1.0 + std::abs(m.opt));
    EXPECT_LE(sol.cert.safe_lower_bound, m.opt) << trial;
    EXPECT_GE(sol.cert.safe_lower_bound, m.opt - tol) << trial;
    EXPECT_GE(sol.cert.safe_upper_bound, m.opt) << trial;
    EXPECT_LE(sol.cert.safe_upper_bound, m.opt + tol) << trial;
    // With a true bound on |y*| (here |y*| = |lambda_max| <= 3 sqrt(n) + 1 with room), the lower
    // bound is a proof and stays as tight.
    Settings bounded;
    bounded.y_bound = 10.0 * (std::abs(m.opt) + 1.0);
    const Solution sb = Solve(m.p, bounded);
    EXPECT_LE(sb.cert.safe_lower_bound, m.opt) << trial;
    EXPECT_GE(sb.cert.safe_lower_bound, m.opt - tol) << trial;
  }
}

TEST(Certificate, ExactlyRankOneXGetsALowerBoundThroughTheShift) {
  // X = v v' for the top unit eigenvector v: in exact arithmetic PSD and feasible (tr X = 1)
  // with <A0, X> = lambda_max, the optimum.  Its zero eigenvalues come out of the
  // eigensolver at +-1e-17, below what it can resolve, so no plain test proves X PSD.
  auto rng = TestRng();
  const int n = 12;
  const MaxEigProblem m = MakeMaxEig(n, &rng);
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(n, n);  // S back from F0 = -S
  for (const auto& e : m.p.A0.parts[0].entries) {
    S(e.row, e.col) = S(e.col, e.row) = e.value;
  }
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  const Eigen::VectorXd v = es.eigenvectors().col(n - 1);
  BlockMatrix X = BlockMatrix::Zeros(m.p.cones);
  X.blocks[0] = v * v.transpose();
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, m.opt);
  const Certificate cert = ComputeCertificate(m.p, y, X, 0.0);
  const double eps = std::numeric_limits<double>::epsilon();
  ASSERT_LT(cert.block_min_eig_X[0], 16.0 * n * eps * X.blocks[0].norm())
      << "the premise: the eigensolver alone cannot prove this X PSD";
  EXPECT_LE(cert.safe_lower_bound, m.opt);
  EXPECT_GE(cert.safe_lower_bound, m.opt - 1e-9 * (1.0 + std::abs(m.opt)));
  const Certificate cb = ComputeCertificate(m.p, y, X, 10.0 * (std::abs(m.opt) + 1.0));
  EXPECT_LE(cb.safe_lower_bound, m.opt);
  EXPECT_GE(cb.safe_lower_bound, m.opt - 1e-9 * (1.0 + std::abs(m.opt)));
}

TEST(Certificate, AnXFarOutsideKIsShiftedOnlyWithAYBound) {
  // X = diag(1 + d, -d, 0, ...) meets tr X = 1 but is clearly not PSD.  Shifting it by ~2d I
  // adds a miss of ~2 d n that only a true bound on |y*| can charge: without y_bound no lower
  // bound, with one a bound below the optimum.
  auto rng = TestRng();
  const int n = 6;
  const MaxEigProblem m = MakeMaxEig(n, &rng);
  const double d = 1e-3;
  BlockMatrix X = BlockMatrix::Zeros(m.p.cones);
  X.blocks[0](0, 0) = 1.0 + d;
  X.blocks[0](1, 1) = -d;
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, m.opt);
  EXPECT_EQ(ComputeCertificate(m.p, y, X, 0.0).safe_lower_bound, -kInf);
  const double y_bound = 10.0 * (std::abs(m.opt) + 1.0);  // |y*| = |lambda_max|
  const Certificate cb = ComputeCertificate(m.p, y, X, y_bound);
  ASSERT_TRUE(std::isfinite(cb.safe_lower_bound));
  EXPECT_LE(cb.safe_lower_bound, m.opt);
}

TEST(Certificate, YBoundMustBeFinite) {
  Settings s;
  s.y_bound = kInf;  // inf times a zero miss would make the bound NaN
  std::string why;
  EXPECT_FALSE(s.Validate(&why));
  s.y_bound = 5.0;
  EXPECT_TRUE(s.Validate(&why)) << why;
}

TEST(Certificate, UpperBoundWitnessReproducesItsBound) {
  // control1's optimal Z has eigenvalues from 1e-9 to 1e5: the returned y is on the boundary
  // within the eigensolver's error, and the bound comes from a point the solver passed.
  const fs::path file = fs::path(CERTIGEO_SHARED_DATA_DIR) / "sdplib" / "control1.dat-s";
  if (!fs::exists(file)) GTEST_SKIP() << "SDPLIB data not found at " << file;
  SdpaError err;
  const auto p = ReadSdpa(file.string(), &err);
  ASSERT_TRUE(p) << err.message;
  const Solution sol = Solve(*p);
  ASSERT_TRUE(IsOptimal(sol.status)) << sol.message;
  ASSERT_TRUE(std::isfinite(sol.cert.safe_upper_bound));
  const double published = 17.78463;  // SDPLIB optimal_values.csv, 7 digits
  EXPECT_GE(sol.cert.safe_upper_bound, published - 5e-6);
  EXPECT_LE(sol.cert.safe_upper_bound, published + 1e-4);
  EXPECT_LE(sol.cert.safe_lower_bound, published + 5e-6);
  // The premise: the returned y alone proves nothing, so the witness is an earlier iterate.
  const Certificate final_only = ComputeCertificate(*p, sol.y, sol.X, 0.0);
  ASSERT_EQ(final_only.safe_upper_bound, kInf)
      << "control1's final y now clears the test itself; this case no longer needs the iterates";
  EXPECT_NE(sol.cert.upper_bound_y, sol.y);
  // Anyone can check the bound from the witness alone.
  const Certificate again = ComputeCertificate(*p, sol.cert.upper_bound_y, sol.X, 0.0);
  EXPECT_EQ(again.safe_upper_bound, sol.cert.safe_upper_bound);
}

// The lowest-objective candidate of a stalled solve (ComputeCertificate's lower_candidate) on
// min y s.t. y - 1 >= 0, with the returned y = 2 certified (bound ~2).
Certificate WithLowerCandidate(double candidate, double returned_y = 2.0) {
  const ConicProblem p = OneByOneProblem();
  const Eigen::VectorXd y = Eigen::VectorXd::Constant(1, returned_y);
  const Eigen::VectorXd lower = Eigen::VectorXd::Constant(1, candidate);
  return ComputeCertificate(p, y, BlockMatrix::Zeros(p.cones), 0.0, nullptr, &lower);
}

TEST(Certificate, LowerCandidateInsideKLowersTheUpperBound) {
  const Certificate cert = WithLowerCandidate(1.5);
  EXPECT_GT(cert.safe_upper_bound, 1.5);
  EXPECT_LE(cert.safe_upper_bound, 1.5 + 1e-14);
  ASSERT_EQ(cert.upper_bound_y.size(), 1);
  EXPECT_EQ(cert.upper_bound_y[0], 1.5);
  EXPECT_EQ(cert.upper_bound_blend, 0.0);
}

TEST(Certificate, LowerCandidateOnTheBoundaryIsBlendedWithTheWitness) {
  // y = 1 gives Z = 0 exactly: no proof.  1% of the witness y = 2 moves Z to 0.01, which clears
  // the test: the bound is c'y = 1.01, not the witness's 2.
  const Certificate cert = WithLowerCandidate(1.0);
  ASSERT_EQ(cert.upper_bound_y.size(), 1);
  EXPECT_NEAR(cert.upper_bound_y[0], 1.01, 1e-15);
  EXPECT_EQ(cert.upper_bound_blend, 0.01);
  EXPECT_GE(cert.safe_upper_bound, cert.upper_bound_y[0]);
  EXPECT_LE(cert.safe_upper_bound, 1.01 + 1e-14);
}

TEST(Certificate, LowerCandidateWithoutAWitnessIsTriedAloneAndBlendsNeedOne) {
  // min y1 s.t. Z(y) = diag(y1 - 1, y2) >= 0.  The returned y = (2, -1) is outside K, so there
  // is no witness to blend with.
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 1}, {ConeKind::PSD, 1}};
  p.c = Eigen::Vector2d(1.0, 0.0);
  p.A.resize(2);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A[1].Add(1, 0, 0, 1.0);
  p.A0.Add(0, 0, 0, 1.0);
  p.Normalize();
  const Eigen::VectorXd y = Eigen::Vector2d(2.0, -1.0);
  const BlockMatrix X = BlockMatrix::Zeros(p.cones);
  ASSERT_EQ(ComputeCertificate(p, y, X, 0.0).safe_upper_bound, kInf);
  // A candidate inside K gives the bound by itself.
  const Eigen::VectorXd inside = Eigen::Vector2d(1.5, 1.0);
  const Certificate a = ComputeCertificate(p, y, X, 0.0, nullptr, &inside);
  EXPECT_GT(a.safe_upper_bound, 1.5);
  EXPECT_LE(a.safe_upper_bound, 1.5 + 1e-14);
  EXPECT_EQ(a.upper_bound_y, inside);
  EXPECT_EQ(a.upper_bound_blend, 0.0);
  // One on the boundary (Z = diag(0, 1)) proves nothing, and without a witness no blend is
  // formed: no bound.
  const Eigen::VectorXd boundary = Eigen::Vector2d(1.0, 1.0);
  const Certificate b = ComputeCertificate(p, y, X, 0.0, nullptr, &boundary);
  EXPECT_EQ(b.safe_upper_bound, kInf);
  EXPECT_EQ(b.upper_bound_y.size(), 0);
}

TEST(Certificate, LowerCandidateOutsideKOrHigherChangesNothing) {
  // y = 0.5 (Z = -0.5): every blend up to 30% of the witness is still outside K.
  for (const double candidate : {0.5, 3.0}) {
    const Certificate cert = WithLowerCandidate(candidate);
    ASSERT_EQ(cert.upper_bound_y.size(), 1) << candidate;
    EXPECT_EQ(cert.upper_bound_y[0], 2.0) << candidate;
    EXPECT_GT(cert.safe_upper_bound, 2.0) << candidate;
    EXPECT_LE(cert.safe_upper_bound, 2.0 + 1e-14) << candidate;
  }
}

// Z(y) = (y - 1, -y) >= 0 asks for y >= 1 and y <= 0: infeasible.  The ray X = (1, 1) has
// A(X) = 0 and <A0, X> = 1 > 0, so it proves that no y in any box is feasible.
TEST(Certificate, InfeasibilityIsProvenWithinTheBox) {
  ConicProblem p = IntervalProblem(0.0);
  p.Normalize();
  Settings settings;
  settings.y_bound = 10.0;
  const Solution sol = Solve(p, settings);
  ASSERT_EQ(sol.status, Status::PrimalInfeasible) << sol.message;
  EXPECT_TRUE(sol.cert.infeasibility_proven);
  EXPECT_TRUE(MayDiscardAsInfeasible(sol, settings));
  EXPECT_TRUE(ProvesPrimalInfeasibleInBox(p, sol.X, 1e6));
  // Without a box the ray residual is a tolerance, not a proof.
  const Solution no_box = Solve(p, Settings());
  ASSERT_EQ(no_box.status, Status::PrimalInfeasible);
  EXPECT_FALSE(no_box.cert.infeasibility_proven);
  EXPECT_TRUE(MayDiscardAsInfeasible(no_box, Settings()));
}

TEST(Certificate, NoXProvesAFeasibleProblemInfeasible) {
  // Z(y) = (y - 1, 1e6 - y): feasible for 1 <= y <= 1e6.  Whatever X in K is offered, a box
  // that holds a feasible y must defeat it, even an X whose A(X) is almost zero.
  ConicProblem p = IntervalProblem(1e6);
  p.Normalize();
  auto rng = TestRng();
  std::uniform_real_distribution<double> u(-8.0, 8.0);
  for (int trial = 0; trial < 400; ++trial) {
    // Entries over 16 decades: <A0, X> = x0 - 1e6 x1 of either sign, A(X) = x0 - x1 from
    // tiny (x0 ~ x1) to dominant; the last trials put x1 one ulp-level step from x0.
    BlockMatrix X = BlockMatrix::Zeros(p.cones);
    X.blocks[0](0, 0) = std::pow(10.0, u(rng));
    X.blocks[0](1, 0) = trial < 300 ? std::pow(10.0, u(rng))
                                    : X.blocks[0](0, 0) * (1.0 + 1e-15 * (trial - 350));
    for (double box : {1.0, 2.0, 1e6, 1e9}) {
      EXPECT_FALSE(ProvesPrimalInfeasibleInBox(p, X, box)) << "trial " << trial << " box " << box;
    }
  }
  // A box that excludes every feasible y may be proven empty: y in [-0.5, 0.5] misses [1, 1e6].
  BlockMatrix X = BlockMatrix::Zeros(p.cones);
  X.blocks[0](0, 0) = 1.0;  // <Z(y), X> = y - 1 < 0 for |y| <= 0.5
  EXPECT_TRUE(ProvesPrimalInfeasibleInBox(p, X, 0.5));
  EXPECT_FALSE(ProvesPrimalInfeasibleInBox(p, X, 1.0));  // y = 1 is feasible
}

}  // namespace
}  // namespace certigeo::sdp
