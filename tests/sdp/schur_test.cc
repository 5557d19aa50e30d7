// The Schur matrix's Cholesky factor and solves: own loops below kSchurLapackMinDim, LAPACK
// from it.  Both must solve SPD systems to round-off and refuse indefinite matrices.
#include <algorithm>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/compiled_problem.h"
#include "sdp/schur.h"
#include "sdp/thread_team.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::TestRng;

// A random SPD matrix with condition number about `cond`, only its upper triangle set (as
// FactorNewtonSystem leaves M); the lower triangle holds garbage the factor must not read.
Eigen::MatrixXd RandomSpdUpper(std::mt19937_64& rng, int n, double cond, Eigen::MatrixXd* full) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) B(i, j) = g(rng);
  }
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
  const Eigen::MatrixXd Q = qr.householderQ();
  Eigen::VectorXd d(n);
  for (int i = 0; i < n; ++i) d[i] = std::pow(cond, -static_cast<double>(i) / std::max(1, n - 1));
  *full = Q * d.asDiagonal() * Q.transpose();
  *full = 0.5 * (*full + full->transpose());
  Eigen::MatrixXd upper = *full;
  for (int j = 0; j < n; ++j) {
    for (int i = j + 1; i < n; ++i) upper(i, j) = 1e300;
  }
  return upper;
}

TEST(SchurCholesky, SolvesSpdSystemsOnBothPaths) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  for (const int n : {1, 2, 3, 7, 8, 9, 43, 91, kSchurLapackMinDim - 1, kSchurLapackMinDim, 150}) {
    Eigen::MatrixXd A;
    Eigen::MatrixXd F = RandomSpdUpper(rng, n, 1e6, &A);
    ASSERT_TRUE(CholeskyUpper(&F)) << "n = " << n;
    Eigen::MatrixXd b(n, 3);
    for (int j = 0; j < 3; ++j) {
      for (int i = 0; i < n; ++i) b(i, j) = g(rng);
    }
    Eigen::MatrixXd x = b;
    CholeskySolveUpper(F, x);  // three right-hand sides at once
    const Eigen::MatrixXd expected = A.llt().solve(b);
    // Backward error at round-off: |A x - b| <= c n eps |A| |x|.
    const double eps = std::numeric_limits<double>::epsilon();
    for (int j = 0; j < 3; ++j) {
      const double resid = (A * x.col(j) - b.col(j)).norm();
      EXPECT_LE(resid, 64.0 * n * eps * A.norm() * x.col(j).norm()) << "n = " << n;
      EXPECT_LE((x.col(j) - expected.col(j)).norm(), 1e-6 * expected.col(j).norm()) << "n = " << n;
    }
    // Own loops: one column alone gives the same bits as within a block of columns (LAPACK's
    // dpotrs takes other kernels for several right-hand sides).
    if (n < kSchurLapackMinDim) {
      Eigen::VectorXd v = b.col(1);
      CholeskySolveUpper(F, v);
      EXPECT_EQ((v - x.col(1)).cwiseAbs().maxCoeff(), 0.0) << "n = " << n;
    }
  }
}

TEST(SchurCholesky, RefusesIndefiniteMatrices) {
  auto rng = TestRng();
  for (const int n : {2, 5, 43, kSchurLapackMinDim + 3}) {
    Eigen::MatrixXd A;
    Eigen::MatrixXd F = RandomSpdUpper(rng, n, 10.0, &A);
    // Subtract twice the smallest eigenvalue along its eigenvector's direction: one negative
    // eigenvalue, the rest positive.
    const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A);
    const Eigen::VectorXd u = eig.eigenvectors().col(0);
    const Eigen::MatrixXd shifted = A - 2.0 * eig.eigenvalues()[0] * u * u.transpose();
    F.triangularView<Eigen::Upper>() = shifted.triangularView<Eigen::Upper>();
    EXPECT_FALSE(CholeskyUpper(&F)) << "n = " << n;
  }
  Eigen::MatrixXd Z = Eigen::MatrixXd::Zero(4, 4);
  EXPECT_FALSE(CholeskyUpper(&Z));
  Eigen::MatrixXd N = Eigen::MatrixXd::Constant(3, 3, std::nan(""));
  EXPECT_FALSE(CholeskyUpper(&N));
}

// The assembly split over coef ranges (what FactorNewtonSystem hands to its threads) must add
// exactly the bits of the whole AddPsdSchur, for any split and in any order of the parts: every
// pair of coefs is formed once, by one of its members.
TEST(SchurAssembly, CoefRangesAddTheSameBitsAsTheWholeBlock) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  std::uniform_int_distribution<int> pick(0, 1 << 20);
  // Orders of the raw-array path (<= 8), of Eigen's products and of dgemm (>= kBlasMinDim).
  for (const int n : {6, 9, 22}) {
    const int m = 30;
    ConicProblem p;
    p.cones = {{ConeKind::PSD, n}};
    p.A.resize(m);
    for (int i = 0; i < m; ++i) {
      const int entries = i % 7 == 3 ? n * (n + 1) / 2 : 1 + i % 4;  // a few dense coefs
      for (int e = 0; e < entries; ++e) p.A[i].Add(0, pick(rng) % n, pick(rng) % n, g(rng));
      p.A[i].Add(0, i % n, (i + 1) % n, 1.0);
    }
    p.c = Eigen::VectorXd::Zero(m);
    p.Normalize();
    internal::CompiledProblem cp = internal::Compile(p);
    internal::CompiledBlock& block = cp.blocks[0];
    const size_t nc = block.coefs.size();
    ASSERT_EQ(nc, static_cast<size_t>(m));
    // Both formulas in one block, whatever Compile chose.
    for (size_t q = 0; q < nc; ++q) block.coefs[q].dense_schur = q % 4 == 1;
    const Eigen::MatrixXd X = certigeo::sdp::testing::RandomSpd(rng, n, 1.0);
    const Eigen::MatrixXd Zinv = certigeo::sdp::testing::RandomSpd(rng, n, 1.0);
    // M already holds other blocks' terms.
    Eigen::MatrixXd M0(m, m);
    for (int j = 0; j < m; ++j) {
      for (int i = 0; i < m; ++i) M0(i, j) = g(rng);
    }
    Eigen::MatrixXd w1(n, n), w2(n, n);
    Eigen::MatrixXd whole = M0;
    AddPsdSchur(block, X, Zinv, &whole, &w1, &w2);
    ASSERT_GT((whole - M0).cwiseAbs().maxCoeff(), 0.0);
    const std::vector<std::vector<size_t>> splits = {
        {0, nc}, {0, 7, nc}, {0, 1, 2, 15, 29, nc}, {0, 0, 10, 10, nc}};
    for (const auto& cuts : splits) {
      for (const bool reversed : {false, true}) {
        Eigen::MatrixXd M = M0;
        for (size_t r = 0; r + 1 < cuts.size(); ++r) {
          const size_t part = reversed ? cuts.size() - 2 - r : r;
          Eigen::MatrixXd s1 = Eigen::MatrixXd::Constant(n, n, 7.0), s2 = s1;  // own scratch
          AddPsdSchurColumns(block, X, Zinv, cuts[part], cuts[part + 1], &M, &s1, &s2);
        }
        const Eigen::MatrixXd diff = (M - whole).triangularView<Eigen::Upper>();
        EXPECT_EQ(diff.cwiseAbs().maxCoeff(), 0.0)
            << "n = " << n << ", " << cuts.size() - 1 << " parts" << (reversed ? ", reversed" : "");
      }
    }
  }
}

// A well-conditioned SPD matrix of order n, cheap to build at n ~ 1000: B B' / n + I.
Eigen::MatrixXd LargeSpd(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g;
  Eigen::MatrixXd B(n, n);
  for (int j = 0; j < n; ++j) {
    for (int i = 0; i < n; ++i) B(i, j) = g(rng);
  }
  Eigen::MatrixXd A = (B * B.transpose()) / n;
  A.diagonal().array() += 1.0;
  return 0.5 * (A + A.transpose());
}

TEST(SchurCholesky, TeamFactorMatchesLapackOnLargeOrders) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  ThreadTeam team(2);
  ASSERT_EQ(team.size(), 2) << "the test needs one helper thread";
  // Orders at the threshold, one with a last panel narrower than the others, and one beyond.
  for (const int n : {kParallelCholeskyMinDim, kParallelCholeskyMinDim + 37, 1500}) {
    const Eigen::MatrixXd A = LargeSpd(rng, n);
    Eigen::MatrixXd serial = A, parallel = A;
    ASSERT_TRUE(CholeskyUpper(&serial)) << "n = " << n;
    ASSERT_TRUE(CholeskyUpper(&parallel, &team)) << "n = " << n;
    // Both leave U in the upper triangle; another blocking changes only the round-off.
    const Eigen::MatrixXd Us = serial.triangularView<Eigen::Upper>();
    const Eigen::MatrixXd Up = parallel.triangularView<Eigen::Upper>();
    EXPECT_LE((Us - Up).norm(), 1e-12 * Us.norm()) << "n = " << n;
    // And U'U = A to round-off, solved through the same path as the solver's.
    Eigen::VectorXd b(n);
    for (int i = 0; i < n; ++i) b[i] = g(rng);
    Eigen::VectorXd x = b;
    CholeskySolveUpper(parallel, x);
    const double eps = std::numeric_limits<double>::epsilon();
    EXPECT_LE((A * x - b).norm(), 64.0 * n * eps * A.norm() * x.norm()) << "n = " << n;
  }
  // An indefinite matrix is refused on the team path too, whichever panel meets the negative
  // pivot (here the last one).
  const int n = kParallelCholeskyMinDim + 37;
  Eigen::MatrixXd A = LargeSpd(rng, n);
  A(n - 1, n - 1) = -1.0;
  EXPECT_FALSE(CholeskyUpper(&A, &team));
}

// B' diag(h) B for a Nonnegative block: the by-rows path (sparse rows, as in the LP block of
// a branch-and-bound relaxation: two rows per binary) must give the dense product's numbers,
// and the choice must follow the rows' sparsity.
TEST(DiagonalSchur, SparseRowsGiveTheDenseProduct) {
  auto rng = TestRng();
  std::uniform_real_distribution<double> u(0.5, 2.0);
  for (const bool sparse : {true, false}) {
    const int nbin = 30;
    ConicProblem p;
    const int dim = 2 + 2 * nbin;
    p.cones.push_back({ConeKind::Nonnegative, dim});
    p.A.resize(1 + nbin);
    p.c = Eigen::VectorXd::Ones(1 + nbin);
    p.A[0].Add(0, 0, 0, u(rng));  // a shared variable in rows 0 and 1 (alpha)
    p.A[0].Add(0, 1, 1, -u(rng));
    for (int k = 0; k < nbin; ++k) {  // binary k in rows 2 + 2k and 3 + 2k
      p.A[1 + k].Add(0, 2 + 2 * k, 2 + 2 * k, u(rng));
      p.A[1 + k].Add(0, 3 + 2 * k, 3 + 2 * k, -u(rng));
      if (!sparse) {
        for (int r = 0; r < dim; r += 2) p.A[1 + k].Add(0, r + 1, r + 1, 0.25 * u(rng));
      }
      p.A[1 + k].Add(0, 0, 0, 0.5 * u(rng));  // every variable also in row 0: pairs share it
    }
    p.A0.Add(0, 0, 0, 1.0);
    p.Normalize();
    const CompiledProblem cp = Compile(p);
    const CompiledBlock& block = cp.blocks[0];
    EXPECT_EQ(block.diag_row_start.empty(), !sparse);
    Eigen::VectorXd h(dim);
    for (int r = 0; r < dim; ++r) h[r] = u(rng);
    const int nc = static_cast<int>(block.coefs.size());
    Eigen::MatrixXd M = Eigen::MatrixXd::Zero(cp.m, cp.m), sub(nc, nc), tmp(dim, nc);
    AddDiagonalSchur(block, h, &M, &sub, &tmp);
    const Eigen::MatrixXd& B = block.dense_coefs;
    const Eigen::MatrixXd want = B.transpose() * h.asDiagonal() * B;
    for (int q = 0; q < nc; ++q) {
      for (int pp = 0; pp <= q; ++pp) {
        const int a = std::min(block.coefs[pp].var, block.coefs[q].var);
        const int b = std::max(block.coefs[pp].var, block.coefs[q].var);
        EXPECT_NEAR(M(a, b), want(pp, q), 1e-13 * (1.0 + std::abs(want(pp, q)))) << pp << "," << q;
      }
    }
  }
}

}  // namespace
}  // namespace certigeo::sdp::internal
