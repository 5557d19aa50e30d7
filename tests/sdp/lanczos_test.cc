// Lanczos step lengths of large PSD blocks (sdp/lanczos.h): the estimate against the exact
// eigenvalue, and the Cholesky proof rejecting an estimate that missed the smallest eigenvalue.
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/lanczos.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::TestRng;
using certigeo::sdp::testing::RandomSpd;
using certigeo::sdp::testing::RandomSymmetric;



double ExactSmallest(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D) {
  Eigen::MatrixXd S = L.triangularView<Eigen::Lower>().solve(D);
  S = L.triangularView<Eigen::Lower>().solve(S.transpose().eval());
  const Eigen::MatrixXd Ssym = 0.5 * (S + S.transpose());
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(Ssym, Eigen::EigenvaluesOnly)
      .eigenvalues()[0];
}

TEST(Lanczos, SmallestEigenvalueMatchesExactAndIsNeverBelowIt) {
  auto rng = TestRng();
  for (int n : {100, 150, 240}) {
    const Eigen::MatrixXd V = RandomSpd(rng, n, 0.1);
    const Eigen::MatrixXd L = V.llt().matrixL();
    const Eigen::MatrixXd D = RandomSymmetric(rng, n);
    LanczosWorkspace ws;
    ws.Allocate(n);
    double lmin = 0.0;
    ASSERT_TRUE(SmallestEigenvalueLanczos(L, D, 1e-8, &ws, &lmin)) << n;
    const double exact = ExactSmallest(L, D);
    EXPECT_NEAR(lmin, exact, 1e-7 * std::abs(exact)) << n;
    EXPECT_GE(lmin, exact - 1e-10 * std::abs(exact)) << n;  // a Ritz value
  }
}

TEST(Lanczos, WorkspaceOfAnotherOrderIsRefused) {
  auto rng = TestRng();
  const Eigen::MatrixXd V = RandomSpd(rng, 120, 0.1);
  const Eigen::MatrixXd L = V.llt().matrixL();
  LanczosWorkspace ws;
  ws.Allocate(119);
  double lmin = 0.0, step = 0.0;
  EXPECT_FALSE(SmallestEigenvalueLanczos(L, RandomSymmetric(rng, 120), 1e-6, &ws, &lmin));
  EXPECT_FALSE(VerifiedStepLanczos(V, L, RandomSymmetric(rng, 120), &ws, &step));
}

TEST(Lanczos, VerifiedStepBracketsTheTrueStep) {
  auto rng = TestRng();
  int accepted = 0;
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 100 + 20 * trial;
    const Eigen::MatrixXd V = RandomSpd(rng, n, 0.05);
    const Eigen::MatrixXd L = V.llt().matrixL();
    // Scaled so that the true steps are 2, 1.33, 1, 0.8, 0.67 and 0.57: around the caps the
    // solver uses.
    Eigen::MatrixXd D = RandomSymmetric(rng, n);
    const double exact0 = ExactSmallest(L, D);
    D *= (0.5 + 0.25 * trial) / -exact0;
    const double truth = -1.0 / ExactSmallest(L, D);
    LanczosWorkspace ws;
    ws.Allocate(n);
    double step = 0.0;
    if (!VerifiedStepLanczos(V, L, D, &ws, &step)) continue;  // refusing is always allowed
    ++accepted;
    EXPECT_GE(step, truth * (1.0 - 1e-9)) << n;
    // What the solver relies on: its largest step stays a margin inside.
    EXPECT_LE(std::min(1.0, kLanczosMaxStepFraction * step),
              kLanczosMaxStepFraction * (1.0 + kVerifiedStepTol) * truth) << n;
  }
  EXPECT_GE(accepted, 4) << "the estimate should usually be proven";
}

// A symmetric D whose eigenvector for `hidden` is orthogonal to the Krylov space of the start
// vector, which only sees the eigenvalues 0.5 and `seen`: Lanczos reports `seen`.
Eigen::MatrixXd HiddenEigenvalueMatrix(int n, double hidden, double seen) {
  Eigen::VectorXd q0(n);
  LanczosStartVector(n, q0.data());
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  B.col(0) = q0;
  const Eigen::MatrixXd Q = Eigen::HouseholderQR<Eigen::MatrixXd>(B).householderQ();
  // Eigenvectors: W = Q with columns 0 and 2 rotated, so that q0 = +-(W0 + W2) / sqrt(2).
  Eigen::MatrixXd W = Q;
  W.col(0) = (Q.col(0) + Q.col(2)) / std::sqrt(2.0);
  W.col(2) = (Q.col(0) - Q.col(2)) / std::sqrt(2.0);
  Eigen::VectorXd lambda = Eigen::VectorXd::Constant(n, 0.5);
  lambda[1] = hidden;  // W1 = Q1, orthogonal to q0
  lambda[2] = seen;
  const Eigen::MatrixXd D = W * lambda.asDiagonal() * W.transpose();
  return 0.5 * (D + D.transpose());
}

// With V = L = I and D = HiddenEigenvalueMatrix(hidden, seen): the true step, the eigenvalue
// Lanczos reports (it must report `seen`: else the construction failed), and the proof's verdict.
struct HiddenCase {
  double truth = 0.0, lmin = 0.0, step = 0.0;
  bool accepted = false;
};

HiddenCase RunHidden(double hidden, double seen) {
  const int n = 120;
  const Eigen::MatrixXd D = HiddenEigenvalueMatrix(n, hidden, seen);
  const Eigen::MatrixXd V = Eigen::MatrixXd::Identity(n, n);
  LanczosWorkspace ws;
  ws.Allocate(n);
  HiddenCase c;
  c.truth = -1.0 / ExactSmallest(V, D);
  EXPECT_NEAR(c.truth, -1.0 / hidden, 1e-12);
  EXPECT_TRUE(SmallestEigenvalueLanczos(V, D, kLanczosTol, &ws, &c.lmin));
  EXPECT_NEAR(c.lmin, seen, 1e-9) << "the construction should hide the eigenvalue " << hidden;
  c.accepted = VerifiedStepLanczos(V, V, D, &ws, &c.step);
  return c;
}

TEST(Lanczos, StartVectorHasUnitNorm) {
  Eigen::VectorXd q0(120);
  LanczosStartVector(120, q0.data());
  EXPECT_NEAR(q0.norm(), 1.0, 1e-14);
}

// The smallest eigenvalue -2 is hidden, Lanczos reports -1: the step 1 against a true 1 / 2.
// The proof must refuse it.
TEST(Lanczos, EstimateThatMissedTheSmallestEigenvalueIsRejected) {
  const HiddenCase c = RunHidden(-2.0, -1.0);
  EXPECT_FALSE(c.accepted) << "accepted step " << c.step;
}

// Near a full step: the hidden eigenvalue -0.999 allows 1.001, Lanczos sees -0.5 (step 2).  A
// check at t = 1 would pass (I + D has the eigenvalue 0.001) and let the solver take the full
// step at 0.999 of the distance; the proof must keep the margin of the largest fraction.
TEST(Lanczos, EstimateThatMissedTheSmallestEigenvalueNearTheFullStepIsRejected) {
  const HiddenCase c = RunHidden(-0.999, -0.5);
  if (c.accepted) {
    EXPECT_LE(std::min(1.0, kLanczosMaxStepFraction * c.step), kLanczosMaxStepFraction * c.truth)
        << "accepted step " << c.step;
  }
}

}  // namespace
}  // namespace certigeo::sdp::internal
