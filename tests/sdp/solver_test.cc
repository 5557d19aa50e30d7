// Known-answer cases for the interior-point solver: every cone kind, mixed blocks,
// infeasibility in both senses, certificates, and workspace reuse.
#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/builders.h"
#include "sdp/certificate.h"
#include "sdp/solver.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp {
namespace {

using certigeo::sdp::testing::IntervalProblem;
using certigeo::sdp::testing::OneByOneProblem;
using certigeo::sdp::testing::TestRng;

// Every optimal result must pass the independent check.
void ExpectVerified(const ConicProblem& p, const Solution& sol, const Settings& s = Settings()) {
  std::string why;
  EXPECT_TRUE(VerifyCertificate(p, sol, s, &why)) << why;
}


TEST(Solver, OneByOne) {
  const ConicProblem p = OneByOneProblem();
  const Solution sol = Solve(p);
  ASSERT_EQ(sol.status, Status::Solved) << sol.message;
  EXPECT_NEAR(sol.cert.primal_obj, 1.0, 1e-7);
  EXPECT_NEAR(sol.cert.dual_obj, 1.0, 1e-7);
  EXPECT_LE(sol.cert.safe_lower_bound, 1.0 + 1e-12);
  EXPECT_GE(sol.cert.safe_lower_bound, 1.0 - 1e-6);
  ExpectVerified(p, sol);
}

TEST(Solver, MaxEigenvalueOfRandomMatrices) {
  // min t s.t. t I - S >= 0  has value lambda_max(S).
  auto rng = TestRng();
  std::normal_distribution<double> g;
  for (int n : {2, 5, 12}) {
    Eigen::MatrixXd S = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
    S = 0.5 * (S + S.transpose()).eval();
    SparseBlockMatrix F0, F1;
    for (int i = 0; i < n; ++i) {
      F1.Add(0, i, i, 1.0);
      for (int j = i; j < n; ++j) F0.Add(0, i, j, -S(i, j));
    }
    const ConicProblem p = FromLmiForm({{ConeKind::PSD, n}}, Eigen::VectorXd::Ones(1), F0, {F1});
    const Solution sol = Solve(p);
    ASSERT_EQ(sol.status, Status::Solved) << sol.message;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
    EXPECT_NEAR(sol.cert.primal_obj, es.eigenvalues().maxCoeff(), 1e-7);
    ExpectVerified(p, sol);
  }
}

TEST(Solver, LinearProgram) {
  // min x1 + 2 x2  s.t.  x1 + x2 >= 1, x1 - x2 >= -0.5, x >= 0  ->  x = (1, 0), value 1.
  ConicProblem p;
  p.cones = {{ConeKind::Nonnegative, 4}};
  p.c = Eigen::Vector2d(1.0, 2.0);
  p.A.resize(2);
  // rows: x1 + x2 - 1, x1 - x2 + 0.5, x1, x2
  p.A0.Add(0, 0, 0, 1.0);
  p.A0.Add(0, 1, 1, -0.5);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A[0].Add(0, 1, 1, 1.0);
  p.A[0].Add(0, 2, 2, 1.0);
  p.A[1].Add(0, 0, 0, 1.0);
  p.A[1].Add(0, 1, 1, -1.0);
  p.A[1].Add(0, 3, 3, 1.0);
  const Solution sol = Solve(p);
  ASSERT_EQ(sol.status, Status::Solved) << sol.message;
  EXPECT_NEAR(sol.cert.primal_obj, 1.0, 1e-7);
  EXPECT_NEAR(sol.y[0], 1.0, 1e-6);
  EXPECT_NEAR(sol.y[1], 0.0, 1e-6);
  ExpectVerified(p, sol);
}

TEST(Solver, SecondOrderConeWithEqualities) {
  // min t  s.t. (t, 3 - a, 4 - b) in SOC, a = 0 and b = 0 (Zero block)  ->  t = 5.
  ConicProblem p;
  p.cones = {{ConeKind::SecondOrder, 3}, {ConeKind::Zero, 2}};
  p.c = Eigen::Vector3d(1.0, 0.0, 0.0);  // y = (t, a, b)
  p.A.resize(3);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A0.Add(0, 1, 1, -3.0);   // Z1 = 3 - a = -a - (-3)
  p.A0.Add(0, 2, 2, -4.0);
  p.A[1].Add(0, 1, 1, -1.0);
  p.A[2].Add(0, 2, 2, -1.0);
  p.A[1].Add(1, 0, 0, 1.0);  // a = 0
  p.A[2].Add(1, 1, 1, 1.0);  // b = 0
  const Solution sol = Solve(p);
  ASSERT_EQ(sol.status, Status::Solved) << sol.message;
  EXPECT_NEAR(sol.cert.primal_obj, 5.0, 1e-7);
  EXPECT_NEAR(sol.y[1], 0.0, 1e-7);
  ExpectVerified(p, sol);
}

TEST(Solver, ZeroBlockFixesFreeDirections) {
  // y1 appears only in an equality: min y0 + y1 s.t. y0 >= 2 (LP), y1 = 3 (Zero).  Value 5.
  ConicProblem p;
  p.cones = {{ConeKind::Nonnegative, 1}, {ConeKind::Zero, 1}};
  p.c = Eigen::Vector2d(1.0, 1.0);
  p.A.resize(2);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A0.Add(0, 0, 0, 2.0);
  p.A[1].Add(1, 0, 0, 1.0);
  p.A0.Add(1, 0, 0, 3.0);
  const Solution sol = Solve(p);
  ASSERT_EQ(sol.status, Status::Solved) << sol.message;
  EXPECT_NEAR(sol.cert.primal_obj, 5.0, 1e-7);
  ExpectVerified(p, sol);
}

TEST(Solver, MixedBlocksStandardForm) {
  // min <C, X> over X = diag(P (3x3 PSD), d (2 LP)) with tr(P) + sum(d) = 1:
  // value = min(lambda_min(C_P), min(C_d)).
  SparseBlockMatrix C, A1;
  C.Add(0, 0, 0, 2.0);
  C.Add(0, 0, 1, -1.0);
  C.Add(0, 1, 1, 2.0);
  C.Add(0, 2, 2, 3.0);
  C.Add(1, 0, 0, 1.5);
  C.Add(1, 1, 1, 0.8);
  for (int i = 0; i < 3; ++i) A1.Add(0, i, i, 1.0);
  for (int i = 0; i < 2; ++i) A1.Add(1, i, i, 1.0);
  const ConicProblem p = FromStandardForm({{ConeKind::PSD, 3}, {ConeKind::Nonnegative, 2}}, C,
                                          {A1}, Eigen::VectorXd::Ones(1));
  const Solution sol = Solve(p);
  ASSERT_EQ(sol.status, Status::Solved) << sol.message;
  EXPECT_NEAR(StandardFormValue(sol.cert.primal_obj), 0.8, 1e-7);  // lambda_min(C_P) = 1
  ExpectVerified(p, sol);
}

TEST(Solver, PrimalInfeasibleInSdpaSense) {
  // y >= 1 and -y >= 0: no y satisfies the LMI.
  const ConicProblem p = IntervalProblem(0.0);
  const Solution sol = Solve(p);
  EXPECT_EQ(sol.status, Status::PrimalInfeasible) << sol.message;
  EXPECT_LT(sol.cert.ray_residual, 1e-8);
  ExpectVerified(p, sol);
  // No feasible y: no upper bound and no witness.
  EXPECT_EQ(sol.cert.safe_upper_bound, std::numeric_limits<double>::infinity());
  EXPECT_EQ(sol.cert.upper_bound_y.size(), 0);
}

TEST(Solver, DualInfeasibleInSdpaSense) {
  // min -y s.t. [[y, 0],[0, 1]] >= 0: unbounded below, so (D) is infeasible.
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 2}};
  p.c = -Eigen::VectorXd::Ones(1);
  p.A.resize(1);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A0.Add(0, 1, 1, -1.0);
  const Solution sol = Solve(p);
  EXPECT_EQ(sol.status, Status::DualInfeasible) << sol.message;
  EXPECT_LT(sol.cert.ray_residual, 1e-8);
  ExpectVerified(p, sol);
  // Unbounded below: no finite lower bound may be claimed.
  EXPECT_EQ(sol.cert.safe_lower_bound, -std::numeric_limits<double>::infinity());
}

TEST(Solver, InvalidInputIsReported) {
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 2}};
  p.c = Eigen::VectorXd::Ones(1);
  p.A.resize(1);
  p.A[0].Add(0, 0, 5, 1.0);  // outside the block
  Solution sol = Solve(p);
  EXPECT_EQ(sol.status, Status::InvalidInput);
  EXPECT_NE(sol.message.find("outside block"), std::string::npos) << sol.message;
  p.A[0] = SparseBlockMatrix();
  p.A[0].Add(0, 0, 0, std::nan(""));
  sol = Solve(p);
  EXPECT_EQ(sol.status, Status::InvalidInput);
  Settings bad;
  bad.step_fraction = 1.5;
  p.A[0] = SparseBlockMatrix();
  p.A[0].Add(0, 0, 0, 1.0);
  EXPECT_EQ(Solve(p, bad).status, Status::InvalidInput);
  Settings negative_threads;
  negative_threads.threads = -1;
  EXPECT_EQ(Solve(p, negative_threads).status, Status::InvalidInput);
}

// Settings::threads = 1 against 2: both solved, the same objective to round-off, and the
// two-thread certificate checks out.
void ExpectSameAnswerOnOneAndTwoThreads(const ConicProblem& p) {
  Settings one, two;
  one.threads = 1;
  two.threads = 2;
  const Solution a = Solve(p, one);
  const Solution b = Solve(p, two);
  ASSERT_EQ(a.status, Status::Solved) << a.message;
  ASSERT_EQ(b.status, Status::Solved) << b.message;
  EXPECT_NEAR(b.cert.primal_obj, a.cert.primal_obj, 1e-7 * (1.0 + std::abs(a.cert.primal_obj)));
  std::string why;
  EXPECT_TRUE(VerifyCertificate(p, b, two, &why)) << why;
}

// A Schur system of order >= 1000 is factored and assembled by the solver's thread team
// (Settings::threads): the same answer as on one thread, to round-off, and a certificate that
// checks out.  One n x n block, m equalities: A_1 = I, the others two entries each, one of them
// at a position of its own; c = A(I) (X = I strictly feasible), dense random A0.
TEST(Solver, ThreadTeamGivesTheSingleThreadAnswer) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> pick(0, 1 << 20);
  const int n = 48, m = 1100;
  ConicProblem p;
  p.cones = {{ConeKind::PSD, n}};
  p.A.resize(m);
  for (int i = 0; i < n; ++i) p.A[0].Add(0, i, i, 1.0);
  int r = 0, c = 1;  // strictly upper positions, in order: one per coefficient
  for (int k = 1; k < m; ++k) {
    p.A[k].Add(0, r, c, 1.0 + std::abs(g(rng)));
    p.A[k].Add(0, pick(rng) % n, pick(rng) % n, g(rng));
    if (++c == n) c = ++r + 1;
  }
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) p.A0.Add(0, i, j, g(rng));
  }
  p.Normalize();
  p.c.resize(m);
  BlockMatrix I = BlockMatrix::Zeros(p.cones);
  I.blocks[0].setIdentity();
  for (int k = 0; k < m; ++k) p.c[k] = Inner(p.cones, p.A[k], I);
  ExpectSameAnswerOnOneAndTwoThreads(p);
}

// A PSD block of order >= 300 starts the team too (its dense products split by columns): the
// max-cut relaxation of a random graph, min sum y_i s.t. Diag(y) - L / 4 >= 0.
TEST(Solver, ThreadTeamOnALargeBlockGivesTheSingleThreadAnswer) {
  auto rng = TestRng();
  std::uniform_real_distribution<double> u(0.0, 1.0);
  const int n = 320;
  ConicProblem p;
  p.cones = {{ConeKind::PSD, n}};
  p.A.resize(n);
  p.c = Eigen::VectorXd::Ones(n);
  Eigen::MatrixXd L = Eigen::MatrixXd::Zero(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < j; ++i) {
      if (u(rng) < 0.05) {
        L(i, j) = L(j, i) = -1.0;
        L(i, i) += 1.0;
        L(j, j) += 1.0;
      }
    }
  }
  for (int i = 0; i < n; ++i) p.A[i].Add(0, i, i, 1.0);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i <= j; ++i) {
      if (L(i, j) != 0.0) p.A0.Add(0, i, j, 0.25 * L(i, j));
    }
  }
  p.Normalize();
  ExpectSameAnswerOnOneAndTwoThreads(p);
}

TEST(Solver, VerifierRejectsTamperedCertificates) {
  const ConicProblem p = OneByOneProblem();
  Solution sol = Solve(p);
  ASSERT_EQ(sol.status, Status::Solved);
  std::string why;
  Solution bad_y = sol;
  bad_y.y[0] = 0.5;  // Z(y) = -0.5: infeasible and a false objective
  EXPECT_FALSE(VerifyCertificate(p, bad_y, Settings(), &why));
  Solution bad_x = sol;
  bad_x.X.blocks[0](0, 0) = 2.0;  // breaks A(X) = c
  EXPECT_FALSE(VerifyCertificate(p, bad_x, Settings(), &why));
  Solution false_infeasible = sol;
  false_infeasible.status = Status::PrimalInfeasible;
  EXPECT_FALSE(VerifyCertificate(p, false_infeasible, Settings(), &why));
}

TEST(Solver, SafeLowerBoundNeverExceedsOptimumOnEarlyStop) {
  // Stopped early, the bound must still be below the optimum (lambda_max here).
  auto rng = TestRng();
  std::normal_distribution<double> g;
  const int n = 8;
  Eigen::MatrixXd S = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  S = 0.5 * (S + S.transpose()).eval();
  SparseBlockMatrix F0, F1;
  for (int i = 0; i < n; ++i) {
    F1.Add(0, i, i, 1.0);
    for (int j = i; j < n; ++j) F0.Add(0, i, j, -S(i, j));
  }
  const ConicProblem p = FromLmiForm({{ConeKind::PSD, n}}, Eigen::VectorXd::Ones(1), F0, {F1});
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(S);
  const double opt = es.eigenvalues().maxCoeff();
  for (int iters = 1; iters <= 8; ++iters) {
    Settings s;
    s.max_iter = iters;
    const Solution sol = Solve(p, s);
    EXPECT_LE(sol.cert.safe_lower_bound, opt + 1e-12) << iters;
    EXPECT_GE(sol.cert.safe_upper_bound, opt - 1e-12) << iters;
  }
}

TEST(Solver, ReusedSolverGivesIdenticalResults) {
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 2}, {ConeKind::SecondOrder, 3}};
  p.c = Eigen::Vector2d(1.0, 1.0);
  p.A.resize(2);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A[0].Add(0, 0, 1, 0.3);
  p.A[1].Add(0, 1, 1, 1.0);
  p.A0.Add(0, 0, 0, 1.0);
  p.A[0].Add(1, 0, 0, 1.0);
  p.A[1].Add(1, 1, 1, 1.0);
  p.A0.Add(1, 2, 2, -1.0);
  p.Normalize();
  Solver solver;
  std::string why;
  ASSERT_TRUE(solver.Setup(p, Settings(), &why)) << why;
  const Solution a = solver.Solve();
  const Solution b = solver.Solve();
  ASSERT_TRUE(IsOptimal(a.status)) << a.message;
  EXPECT_EQ(a.iterations, b.iterations);
  EXPECT_EQ(a.y, b.y);
  ExpectVerified(p, a);
}

}  // namespace
}  // namespace certigeo::sdp
