// The two-lane kernels behind the step lengths of PSD blocks of order 20-39 (sdp/eigen_pair.h):
// the Householder tridiagonalization of two matrices at once, and the Laguerre iteration on two
// tridiagonals at once.  Each lane must give what a one-matrix computation gives (the other lane
// must not leak into it), the tridiagonal must keep the spectrum, and the eigenvalue must never
// exceed the true one by more than its tolerance (that would overestimate a step).
#include <cmath>
#include <cstring>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/cones.h"
#include "sdp/eigen_pair.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::RandomSymmetric;
using certigeo::sdp::testing::TestRng;

constexpr double kEps = std::numeric_limits<double>::epsilon();

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof a) == 0; }

Eigen::VectorXd SortedEigenvalues(const Eigen::MatrixXd& A) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues();
}

Eigen::MatrixXd TridiagonalMatrix(const Eigen::VectorXd& d, const Eigen::VectorXd& e) {
  const Eigen::Index n = d.size();
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
  T.diagonal() = d;
  for (Eigen::Index i = 0; i + 1 < n; ++i) T(i, i + 1) = T(i + 1, i) = e[i];
  return T;
}

struct Tridiagonals {
  Eigen::VectorXd d0, e0, d1, e1;
};

Tridiagonals Reduce(const Eigen::MatrixXd& A0, const Eigen::MatrixXd& A1) {
  const int n = static_cast<int>(A0.rows());
  Tridiagonals t{Eigen::VectorXd(n), Eigen::VectorXd(std::max(1, n - 1)), Eigen::VectorXd(n),
                 Eigen::VectorXd(std::max(1, n - 1))};
  std::vector<double> work(2 * n * n + 2 * n);
  TridiagonalizePair(n, A0.data(), A1.data(), t.d0.data(), t.e0.data(), t.d1.data(), t.e1.data(),
                     work.data());
  t.e0.conservativeResize(std::max(0, n - 1));
  t.e1.conservativeResize(std::max(0, n - 1));
  return t;
}

// Matrices of the kinds the step lengths meet: random, a spread spectrum, a cluster at the
// bottom (a predictor direction near -X), already tridiagonal or diagonal (columns that need
// no reflection), at scales 1e-6..1e6.
Eigen::MatrixXd TestMatrix(std::mt19937_64& rng, int n, int kind) {
  std::normal_distribution<double> g;
  const double scale = std::pow(10.0, static_cast<double>(kind % 13) - 6.0);
  Eigen::MatrixXd A = RandomSymmetric(rng, n);
  switch (kind % 5) {
    case 1: {
      const Eigen::MatrixXd Q = Eigen::MatrixXd(A.householderQr().householderQ());
      Eigen::VectorXd lambda(n);
      for (int i = 0; i < n; ++i) lambda[i] = i < n - 4 ? -1.0 + 1e-7 * g(rng) : 3.0 + g(rng);
      A = Q * lambda.asDiagonal() * Q.transpose();
      A = (0.5 * (A + A.transpose())).eval();
      break;
    }
    case 2:
      for (int j = 0; j < n; ++j) {
        for (int i = 0; i < n; ++i) {
          if (std::abs(i - j) > 1) A(i, j) = 0.0;
        }
      }
      break;
    case 3: A = Eigen::MatrixXd(A.diagonal().asDiagonal()); break;
    case 4: A.diagonal().array() += 1e3; break;
    default: break;
  }
  return scale * A;
}

TEST(TridiagonalizePair, KeepsTheSpectrumOfBothLanes) {
  std::mt19937_64 rng = TestRng();
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 1 + trial % 40;
    const Eigen::MatrixXd A0 = TestMatrix(rng, n, trial);
    const Eigen::MatrixXd A1 = TestMatrix(rng, n, trial / 5 + 3);
    const Tridiagonals t = Reduce(A0, A1);
    const Eigen::VectorXd ref0 = SortedEigenvalues(A0), ref1 = SortedEigenvalues(A1);
    const Eigen::VectorXd got0 = SortedEigenvalues(TridiagonalMatrix(t.d0, t.e0));
    const Eigen::VectorXd got1 = SortedEigenvalues(TridiagonalMatrix(t.d1, t.e1));
    // Householder reduction is backward stable: within a small multiple of n eps |A|_F.
    EXPECT_LE((got0 - ref0).cwiseAbs().maxCoeff(), 4.0 * n * kEps * A0.norm()) << "trial " << trial;
    EXPECT_LE((got1 - ref1).cwiseAbs().maxCoeff(), 4.0 * n * kEps * A1.norm()) << "trial " << trial;
  }
}

TEST(TridiagonalizePair, ALaneDoesNotDependOnTheOther) {
  std::mt19937_64 rng = TestRng();
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 38;
    const Eigen::MatrixXd A = TestMatrix(rng, n, trial);
    Eigen::MatrixXd other = TestMatrix(rng, n, trial + 1);
    if (trial % 3 == 0) other(n - 1, 0) = other(0, n - 1) = std::numeric_limits<double>::quiet_NaN();
    const Tridiagonals alone = Reduce(A, A);
    const Tridiagonals left = Reduce(A, other);
    const Tridiagonals right = Reduce(other, A);
    for (int i = 0; i < n; ++i) {
      EXPECT_TRUE(SameBits(left.d0[i], alone.d0[i]) && SameBits(right.d1[i], alone.d0[i]))
          << "trial " << trial << " d[" << i << "]";
      EXPECT_TRUE(SameBits(alone.d1[i], alone.d0[i]));
    }
    for (int i = 0; i + 1 < n; ++i) {
      EXPECT_TRUE(SameBits(left.e0[i], alone.e0[i]) && SameBits(right.e1[i], alone.e0[i]))
          << "trial " << trial << " e[" << i << "]";
    }
    if (trial % 3 == 0) {
      EXPECT_FALSE(left.d1.allFinite() && left.e1.allFinite()) << "trial " << trial;
    }
  }
}

TEST(SmallestEigenvalueTridiagonalPair, EachLaneIsTheOneLaneResult) {
  std::mt19937_64 rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 400; ++trial) {
    // Orders past the pair's stack buffers (64) take the one-lane path; included on purpose.
    const int n = trial < 380 ? 1 + trial % 40 : 60 + trial % 10;
    const Eigen::MatrixXd A0 = TestMatrix(rng, n, trial);
    const Eigen::MatrixXd A1 = TestMatrix(rng, n, trial + 2);
    Tridiagonals t = Reduce(A0, A1);
    if (trial % 7 == 3 && n > 1) t.d1[n / 2] = std::numeric_limits<double>::infinity();
    Eigen::VectorXd e0 = t.e0, e1 = t.e1, e0_alone = t.e0, e1_alone = t.e1;
    double l0 = 0.0, l1 = 0.0;
    SmallestEigenvalueTridiagonalPair(n, t.d0.data(), e0.data(), t.d1.data(), e1.data(), &l0,
                                      &l1);
    const double ref0 = SmallestEigenvalueTridiagonal(n, t.d0.data(), e0_alone.data());
    const double ref1 = SmallestEigenvalueTridiagonal(n, t.d1.data(), e1_alone.data());
    EXPECT_TRUE(SameBits(l0, ref0)) << "trial " << trial << ": " << l0 << " vs " << ref0;
    EXPECT_TRUE(SameBits(l1, ref1)) << "trial " << trial << ": " << l1 << " vs " << ref1;
    if (trial % 7 == 3 && n > 1) {
      EXPECT_TRUE(std::isnan(l1)) << "trial " << trial;
      EXPECT_TRUE(std::isfinite(l0)) << "trial " << trial;
    }
    // And the value itself: never above the true lambda_min by more than the tolerance.
    const Eigen::VectorXd ev = SortedEigenvalues(TridiagonalMatrix(t.d0, t.e0));
    const double tol = 64.0 * kEps * ev.cwiseAbs().maxCoeff();
    EXPECT_NEAR(l0, ev[0], tol) << "trial " << trial;
    EXPECT_LE(l0, ev[0] + tol) << "trial " << trial;
  }
}

// The step-length entry point: both sides at once give the one-side results, bit for bit, and
// lambda_min within the reduction's error.
TEST(SmallestEigenvaluesFormed, PairIsTheSingleResult) {
  std::mt19937_64 rng = TestRng();
  for (int n : {20, 22, 31, 39}) {
    SmallEigWorkspace ws;
    ws.Allocate(n);
    for (int trial = 0; trial < 40; ++trial) {
      const Eigen::MatrixXd S0 = TestMatrix(rng, n, trial);
      const Eigen::MatrixXd S1 = TestMatrix(rng, n, trial + 1);
      Eigen::MatrixXd a0 = S0, a1 = S1, b0 = S0, b1 = S1;
      double l0 = 0.0, l1 = 0.0;
      SmallestEigenvaluesFormed(&a0, &a1, &ws, &l0, &l1);
      EXPECT_TRUE(SameBits(l0, SmallestEigenvalueFormed(&b0, &ws))) << "n " << n << " trial " << trial;
      EXPECT_TRUE(SameBits(l1, SmallestEigenvalueFormed(&b1, &ws))) << "n " << n << " trial " << trial;
      EXPECT_NEAR(l0, SortedEigenvalues(S0)[0], 8.0 * n * kEps * S0.norm()) << "n " << n;
      EXPECT_NEAR(l1, SortedEigenvalues(S1)[0], 8.0 * n * kEps * S1.norm()) << "n " << n;
    }
  }
}

// The two-lane Cholesky behind the X / Z factors and the step lengths' cap tests (orders
// 20-39): each lane's factor reproduces its matrix, and each lane's verdict is its own (an
// indefinite or NaN side must not fail or pass the other).
TEST(CholeskyLowerPair, FactorsAndVerdictsPerLane) {
  std::mt19937_64 rng = TestRng();
  for (int trial = 0; trial < 120; ++trial) {
    const int n = 1 + trial % 39;
    const Eigen::MatrixXd V0 = certigeo::sdp::testing::RandomSpd(rng, n, 0.1);
    const Eigen::MatrixXd V1 = certigeo::sdp::testing::RandomSpd(rng, n, 1.0);
    const Eigen::MatrixXd D0 = RandomSymmetric(rng, n), D1 = RandomSymmetric(rng, n);
    const double cap = trial % 3 == 0 ? 0.0 : 0.05 * (trial % 7);
    // 1: a NaN in lane 1; 2: lane 0 indefinite before the cap term; else as drawn (the cap
    // term makes some of them indefinite too).
    const int kind = trial % 4;
    Eigen::MatrixXd W1 = V1;
    if (kind == 1) W1(n - 1, 0) = W1(0, n - 1) = std::numeric_limits<double>::quiet_NaN();
    Eigen::MatrixXd W0 = V0;
    if (kind == 2) W0(n / 2, n / 2) = -1.0;
    const Eigen::MatrixXd A0 = W0 + cap * D0, A1 = W1 + cap * D1;
    Eigen::MatrixXd L0 = Eigen::MatrixXd::Constant(n, n, 7.0), L1 = L0;
    std::vector<double> work(2 * n * n);
    bool ok0 = false, ok1 = false;
    CholeskyLowerPair(n, W0.data(), cap > 0.0 ? D0.data() : nullptr, W1.data(),
                      cap > 0.0 ? D1.data() : nullptr, cap, L0.data(), L1.data(), &ok0, &ok1,
                      work.data());
    const Eigen::LLT<Eigen::MatrixXd> ref0(A0), ref1(A1);
    const bool pd0 = ref0.info() == Eigen::Success;
    const bool pd1 = ref1.info() == Eigen::Success && A1.allFinite();
    EXPECT_EQ(ok0, pd0) << "trial " << trial;
    EXPECT_EQ(ok1, pd1) << "trial " << trial;
    if (ok0) {
      EXPECT_LE((L0 * L0.transpose() - A0).norm(), 64.0 * n * kEps * A0.norm()) << "trial " << trial;
      EXPECT_EQ(Eigen::MatrixXd(L0.triangularView<Eigen::StrictlyUpper>()).norm(), 0.0);
    }
    if (ok1) {
      EXPECT_LE((L1 * L1.transpose() - A1).norm(), 64.0 * n * kEps * A1.norm()) << "trial " << trial;
    }
    // Verdicts alone (no factors written), as the cap tests call it.
    bool v0 = !ok0, v1 = !ok1;
    CholeskyLowerPair(n, W0.data(), cap > 0.0 ? D0.data() : nullptr, W1.data(),
                      cap > 0.0 ? D1.data() : nullptr, cap, nullptr, nullptr, &v0, &v1,
                      work.data());
    EXPECT_EQ(v0, ok0);
    EXPECT_EQ(v1, ok1);
  }
}

}  // namespace
}  // namespace certigeo::sdp::internal
