// Per-cone kernels: step lengths against bisection, NT scaling identities, Jordan algebra.
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/cones.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::TestRng;

Eigen::VectorXd RandomInteriorSoc(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g;
  Eigen::VectorXd x(n);
  for (int i = 0; i < n; ++i) x[i] = g(rng);
  x[0] = x.tail(n - 1).norm() + std::abs(g(rng)) + 0.1;
  return x;
}

bool InSoc(const Eigen::VectorXd& x) { return x[0] >= x.tail(x.size() - 1).norm(); }

double BisectStep(const std::function<bool(double)>& inside) {
  double lo = 0.0, hi = 1.0;
  while (inside(hi) && hi < 1e6) hi *= 2.0;
  if (inside(hi)) return kInfStep;
  for (int i = 0; i < 200; ++i) {
    const double mid = 0.5 * (lo + hi);
    (inside(mid) ? lo : hi) = mid;
  }
  return lo;
}

TEST(Cones, SecondOrderStepMatchesBisection) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 2 + trial % 5;
    const Eigen::VectorXd x = RandomInteriorSoc(rng, n);
    Eigen::VectorXd d(n);
    for (int i = 0; i < n; ++i) d[i] = g(rng);
    const double alpha = MaxStepSecondOrder(x, d);
    const double ref = BisectStep([&](double a) { return InSoc(x + a * d); });
    if (std::isinf(ref)) {
      EXPECT_TRUE(std::isinf(alpha) || alpha > 1e5) << trial;
    } else {
      EXPECT_NEAR(alpha, ref, 1e-7 * std::max(1.0, ref)) << trial;
    }
  }
}

TEST(Cones, NonnegativeStep) {
  Eigen::VectorXd x(3), d(3);
  x << 1.0, 2.0, 3.0;
  d << -1.0, 1.0, -6.0;
  EXPECT_DOUBLE_EQ(MaxStepNonnegative(x, d), 0.5);
  d << 1.0, 1.0, 1.0;
  EXPECT_TRUE(std::isinf(MaxStepNonnegative(x, d)));
}

TEST(Cones, PsdStepMatchesBisection) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 1 + trial % 6;
    Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    const Eigen::MatrixXd X = B * B.transpose() + 0.1 * Eigen::MatrixXd::Identity(n, n);
    Eigen::MatrixXd D = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    D = 0.5 * (D + D.transpose()).eval();
    const Eigen::MatrixXd L = X.llt().matrixL();
    Eigen::MatrixXd work(n, n);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(n);
    const double alpha = MaxStepPsd(L, D, &work, &eig);
    const double ref = BisectStep([&](double a) {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(X + a * D, Eigen::EigenvaluesOnly);
      return es.eigenvalues().minCoeff() >= 0.0;
    });
    if (std::isinf(ref)) {
      EXPECT_TRUE(std::isinf(alpha) || alpha > 1e5);
    } else {
      EXPECT_NEAR(alpha, ref, 1e-7 * std::max(1.0, ref)) << trial;
    }
  }
}

TEST(Cones, NesterovToddScalingIdentities) {
  auto rng = TestRng();
  for (int trial = 0; trial < 100; ++trial) {
    const int n = 2 + trial % 6;
    const Eigen::VectorXd x = RandomInteriorSoc(rng, n);
    const Eigen::VectorXd z = RandomInteriorSoc(rng, n);
    SocScaling s;
    ASSERT_TRUE(ComputeSocScaling(x, z, &s));
    Eigen::VectorXd wx(n), winv_z(n), back(n);
    SocApplyW(s, x, wx);
    SocApplyWinv(s, z, winv_z);
    EXPECT_LT((wx - winv_z).norm(), 1e-10 * (1.0 + wx.norm())) << "W x = W^-1 z";
    EXPECT_LT((wx - s.lambda).norm(), 1e-10 * (1.0 + wx.norm()));
    SocApplyWinv(s, wx, back);
    EXPECT_LT((back - x).norm(), 1e-10 * (1.0 + x.norm())) << "W^-1 W = I";
    Eigen::VectorXd t1(n), t2(n);
    SocApplyWinv(s, z, t1);
    SocApplyWinv(s, t1, t2);
    // W^-2 in the low-rank form the Schur complement and the Newton solves use, against W^-1
    // applied twice.
    Eigen::VectorXd u, t3(n);
    double inv_eta2 = 0.0;
    SocWinvSquaredFactors(s, &u, &inv_eta2);
    SocApplyWinvSquared(u, inv_eta2, z, t3);
    EXPECT_LT((t3 - t2).norm(), 1e-9 * (1.0 + t2.norm())) << "W^-2 = (2uu' - J) / eta^2";
    Eigen::MatrixXd J = -Eigen::MatrixXd::Identity(n, n);
    J(0, 0) = 1.0;
    EXPECT_NEAR(u.dot(J * u), 1.0, 1e-9 * u.squaredNorm()) << "det u = 1";
  }
  SocScaling s;
  Eigen::VectorXd outside(3);
  outside << 1.0, 2.0, 0.0;
  EXPECT_FALSE(ComputeSocScaling(outside, outside, &s));
}

TEST(Cones, ArrowSolveInvertsJordanProduct) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 2 + trial % 5;
    const Eigen::VectorXd lambda = RandomInteriorSoc(rng, n);
    Eigen::VectorXd v(n), u(n), back(n);
    for (int i = 0; i < n; ++i) v[i] = g(rng);
    ArrowSolve(lambda, v, u);
    JordanProduct(lambda, u, back);
    EXPECT_LT((back - v).norm(), 1e-9 * (1.0 + v.norm()));
  }
}

// The tridiagonal eigenvalue behind the step lengths of blocks of order 20-39 (Laguerre with a
// Sturm bracket): against Eigen's solver on random, PSD with a spread spectrum, clustered
// (nearly repeated smallest eigenvalue) and split (a zero off-diagonal) tridiagonals.  It must
// never exceed the true value by more than its tolerance: that would overestimate a step.
TEST(SmallestEigenvalueTridiagonal, MatchesEigenAndNeverOvershoots) {
  std::mt19937_64 rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 400; ++trial) {
    const int n = 20 + trial % 21;
    Eigen::VectorXd d(n), e(n - 1);
    for (int i = 0; i < n; ++i) d[i] = g(rng);
    for (int i = 0; i + 1 < n; ++i) e[i] = g(rng);
    switch (trial % 4) {
      case 1:  // spread positive spectrum: Gershgorin far below lambda_min
        for (int i = 0; i < n; ++i) d[i] = std::abs(d[i]) * 1e6 + 2e6;
        e *= 1e6;
        break;
      case 2:  // clustered: a tiny coupling between two equal leading entries
        d[0] = d[1] = -10.0;
        e[0] = 1e-9;
        break;
      case 3:  // split
        e[n / 2] = 0.0;
        break;
      default: break;
    }
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
    T.diagonal() = d;
    for (int i = 0; i + 1 < n; ++i) T(i, i + 1) = T(i + 1, i) = e[i];
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(T, Eigen::EigenvaluesOnly);
    const double ref = eig.eigenvalues()[0];
    const double scale = eig.eigenvalues().cwiseAbs().maxCoeff();
    Eigen::VectorXd e_work = e;
    const double got = SmallestEigenvalueTridiagonal(n, d.data(), e_work.data());
    const double tol = 64.0 * std::numeric_limits<double>::epsilon() * scale;
    EXPECT_NEAR(got, ref, tol) << "trial " << trial << " n " << n;
    EXPECT_LE(got, ref + tol) << "trial " << trial;
  }
}

// A cluster at the bottom of the spectrum (a predictor direction near -X gives S ~ -I): the
// case where Laguerre's step reaches the bracket's upper end and the solver probes just below
// it instead of bisecting.
TEST(SmallestEigenvalueTridiagonal, ClusterAtTheBottom) {
  std::mt19937_64 rng = TestRng();
  std::normal_distribution<double> g;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 20 + trial % 21;
    Eigen::VectorXd lambda(n);
    for (int i = 0; i < n; ++i) {
      lambda[i] = i < n - 5 ? -1.0 + std::pow(10.0, -3 - trial % 10) * g(rng) : 3.0 + g(rng);
    }
    const Eigen::MatrixXd Q = Eigen::MatrixXd::Random(n, n).householderQr().householderQ();
    const Eigen::MatrixXd S = Q * lambda.asDiagonal() * Q.transpose();
    const Eigen::Tridiagonalization<Eigen::MatrixXd> tri(S);
    Eigen::VectorXd d = tri.diagonal();
    Eigen::VectorXd e = tri.subDiagonal();
    Eigen::MatrixXd T = Eigen::MatrixXd::Zero(n, n);
    T.diagonal() = d;
    for (int i = 0; i + 1 < n; ++i) T(i, i + 1) = T(i + 1, i) = e[i];
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(T, Eigen::EigenvaluesOnly);
    const double ref = eig.eigenvalues()[0];
    const double tol = 64.0 * std::numeric_limits<double>::epsilon() *
                       eig.eigenvalues().cwiseAbs().maxCoeff();
    const double got = SmallestEigenvalueTridiagonal(n, d.data(), e.data());
    EXPECT_NEAR(got, ref, tol) << "trial " << trial << " n " << n;
    EXPECT_LE(got, ref + tol) << "trial " << trial;
  }
}

}  // namespace
}  // namespace certigeo::sdp::internal
