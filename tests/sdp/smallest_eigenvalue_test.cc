// lambda_min by Sturm-count multisection (SmallestTridiagonalEigenvalue) and through a
// tridiagonalization (SmallestSymmetricEigenvalue), which the certificate uses for PSD blocks of
// order 20-99, against Eigen's full symmetric eigensolver.
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/cones.h"
#include "sdp/dense_la.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::TestRng;

constexpr double kEps = std::numeric_limits<double>::epsilon();

Eigen::MatrixXd RandomOrthogonal(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g;
  const Eigen::MatrixXd A = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  return A.householderQr().householderQ();
}

// Spectra of the kinds the certificate meets: a rank-deficient optimum (a cluster just above
// zero), a point just outside the cone, a multiple eigenvalue, and plain random ones, at scales
// from 1e-8 to 1e8.
Eigen::VectorXd TestSpectrum(std::mt19937_64& rng, int n, int kind) {
  std::normal_distribution<double> g;
  Eigen::VectorXd lambda(n);
  for (int i = 0; i < n; ++i) {
    switch (kind) {
      case 0: lambda[i] = g(rng); break;
      case 1:
        lambda[i] = i < 3 * n / 4 ? 1e-9 * (1.0 + std::abs(g(rng))) : 1.0 + std::abs(g(rng));
        break;
      case 2: lambda[i] = i < n / 2 ? -1e-12 * std::abs(g(rng)) : 2.0 + g(rng) * g(rng); break;
      default: lambda[i] = i + 1 < n ? 5.0 : -3.0; break;
    }
  }
  return lambda;
}

TEST(SmallestSymmetricEigenvalue, MatchesEigenWithinTheEigensolversError) {
  std::mt19937_64 rng = TestRng();
  for (int trial = 0; trial < 600; ++trial) {
    const int n = 1 + trial % 60;
    const double scale = std::pow(10.0, trial % 17 - 8);
    const Eigen::MatrixXd Q = RandomOrthogonal(rng, n);
    Eigen::MatrixXd A = scale * Q * TestSpectrum(rng, n, trial % 4).asDiagonal() * Q.transpose();
    A = (0.5 * (A + A.transpose())).eval();
    const double ref =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(A, Eigen::EigenvaluesOnly).eigenvalues()[0];
    const double got = SmallestSymmetricEigenvalue(A);
    // Both are backward stable: within a small multiple of n eps |A|_F of each other (the
    // certificate charges 16 n eps |A|_F).
    EXPECT_NEAR(got, ref, 2.0 * n * kEps * A.norm()) << "trial " << trial << " n " << n;
  }
}

TEST(SmallestTridiagonalEigenvalue, IsTheSmallestOfAClusterAndNeverAboveIt) {
  // A tridiagonal whose bottom eigenvalues form a tight cluster: the answer must be the
  // smallest member, not any member, to the tolerance 4 eps |lambda| + eps |T|.
  std::mt19937_64 rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 2 + trial % 40;
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i) {
      const double cluster = std::pow(10.0, -4 - trial % 8);
      lambda[i] = i < n - 2 ? cluster * (1.0 + g(rng)) : 1.0 + std::abs(g(rng));
    }
    const Eigen::MatrixXd Q = RandomOrthogonal(rng, n);
    const Eigen::MatrixXd S = Q * lambda.asDiagonal() * Q.transpose();
    const Eigen::Tridiagonalization<Eigen::MatrixXd> tri(S);
    const Eigen::VectorXd d = tri.diagonal();
    Eigen::VectorXd e = tri.subDiagonal();  // overwritten by its squares
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
    T.diagonal() = d;
    for (int i = 0; i + 1 < n; ++i) T(i, i + 1) = T(i + 1, i) = tri.subDiagonal()[i];
    const Eigen::VectorXd ev =
        Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(T, Eigen::EigenvaluesOnly).eigenvalues();
    const double tnorm = ev.cwiseAbs().maxCoeff();
    const double got = SmallestTridiagonalEigenvalue(n, d.data(), e.data());
    const double tol = 8.0 * kEps * tnorm;
    EXPECT_NEAR(got, ev[0], tol) << "trial " << trial << " n " << n;
    EXPECT_LE(got, ev[0] + tol) << "trial " << trial;
  }
}

TEST(SmallestTridiagonalEigenvalue, SplitAndTrivialCases) {
  // A zero off-diagonal splits T: the smallest eigenvalue may sit in either part.
  const double d[] = {3.0, 1.0, -2.0, 4.0};
  double e_split[] = {0.5, 0.0, 1.0};
  Eigen::MatrixXd T = Eigen::MatrixXd::Zero(4, 4);
  T.diagonal() << 3.0, 1.0, -2.0, 4.0;
  T(0, 1) = T(1, 0) = 0.5;
  T(2, 3) = T(3, 2) = 1.0;
  const double ref =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(T, Eigen::EigenvaluesOnly).eigenvalues()[0];
  EXPECT_NEAR(SmallestTridiagonalEigenvalue(4, d, e_split), ref, 16.0 * kEps * 5.0);
  const double one[] = {-7.5};
  EXPECT_EQ(SmallestTridiagonalEigenvalue(1, one, nullptr), -7.5);
  EXPECT_EQ(SmallestTridiagonalEigenvalue(0, nullptr, nullptr),
            std::numeric_limits<double>::infinity());
  const double bad[] = {1.0, std::numeric_limits<double>::quiet_NaN()};
  double e_bad[] = {1.0};
  EXPECT_TRUE(std::isnan(SmallestTridiagonalEigenvalue(2, bad, e_bad)));
  // The step lengths' Laguerre iteration shares the bracket set-up and its finiteness test (a
  // NaN used to slip past std::min / std::max there and give a finite "eigenvalue").
  double e_bad2[] = {1.0};
  EXPECT_TRUE(std::isnan(SmallestEigenvalueTridiagonal(2, bad, e_bad2)));
  Eigen::MatrixXd A = Eigen::MatrixXd::Identity(25, 25);
  A(3, 4) = A(4, 3) = std::numeric_limits<double>::infinity();
  EXPECT_TRUE(std::isnan(SmallestSymmetricEigenvalue(A)));
}

}  // namespace
}  // namespace certigeo::sdp::internal
