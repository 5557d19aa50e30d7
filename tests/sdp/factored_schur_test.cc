// The factored Schur path (blocks with dense coefficients, docs/sdp.md): M_pq = <B_p, B_q> with
// B_q = L_Z^-1 A_q L_X must equal the per-entry HKM formula <A_p, X A_q Z^-1>; the dense
// ApplyForward / ApplyAdjoint over the stacked coefficients must equal the entrywise sums; the
// dense Gram matrix must equal the sparse product.  And the path must be chosen only where it
// is meant to be (dense coefficients, blocks of order >= 20).
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/compiled_problem.h"
#include "sdp/dense_la.h"
#include "sdp/schur.h"
#include "sdp/svec.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::RandomSpd;
using certigeo::sdp::testing::TestRng;

// One PSD block of order n and m variables with coefficients of the given density; with
// skip_every > 0, variables i with i % skip_every == 1 leave the block alone (they touch a 1x1
// LP block instead), so the block's coefs are not the leading variables.
ConicProblem RandomProblem(std::mt19937_64& rng, int n, int m, double density, int skip_every) {
  std::normal_distribution<double> g;
  std::uniform_real_distribution<double> u(0.0, 1.0);
  ConicProblem p;
  p.cones = {{ConeKind::PSD, n}, {ConeKind::Nonnegative, 1}};
  p.A.resize(static_cast<size_t>(m));
  p.c = Eigen::VectorXd::Zero(m);
  for (int i = 0; i < m; ++i) {
    if (skip_every > 0 && i % skip_every == 1) {
      p.A[static_cast<size_t>(i)].Add(1, 0, 0, 1.0 + u(rng));
      continue;
    }
    p.A[static_cast<size_t>(i)].Add(0, i % n, i % n, 1.0);  // never empty
    for (int r = 0; r < n; ++r) {
      for (int c = r; c < n; ++c) {
        if (u(rng) < density) p.A[static_cast<size_t>(i)].Add(0, r, c, g(rng));
      }
    }
  }
  p.Normalize();
  return p;
}


Eigen::MatrixXd Lower(const Eigen::MatrixXd& A) {
  return A.llt().matrixL().toDenseMatrix();
}

TEST(FactoredSchur, ChosenForDenseCoefficientsOfLargeBlocksOnly) {
  auto rng = TestRng();
  EXPECT_TRUE(Compile(RandomProblem(rng, 22, 43, 1.0, 0)).blocks[0].factored_schur);
  EXPECT_TRUE(Compile(RandomProblem(rng, 45, 30, 0.8, 0)).blocks[0].factored_schur);
  // Sparse coefficients keep the per-entry formulas ...
  EXPECT_FALSE(Compile(RandomProblem(rng, 22, 43, 0.01, 0)).blocks[0].factored_schur);
  // ... and so do blocks below order 20, whatever their density (the hinf solves' round-off).
  EXPECT_FALSE(Compile(RandomProblem(rng, 18, 40, 1.0, 0)).blocks[0].factored_schur);
  const CompiledProblem leading = Compile(RandomProblem(rng, 22, 20, 1.0, 0));
  EXPECT_TRUE(leading.blocks[0].coef_vars_leading);
  const CompiledProblem skipping = Compile(RandomProblem(rng, 22, 20, 1.0, 3));
  EXPECT_TRUE(skipping.blocks[0].factored_schur);
  EXPECT_FALSE(skipping.blocks[0].coef_vars_leading);
}

TEST(FactoredSchur, EqualsThePerEntryFormula) {
  auto rng = TestRng();
  for (const int n : {20, 23, 41}) {
    for (const int skip : {0, 3}) {
      const int m = 25;
      const CompiledProblem cp = Compile(RandomProblem(rng, n, m, 0.9, skip));
      const CompiledBlock& block = cp.blocks[0];
      ASSERT_TRUE(block.factored_schur) << "n = " << n;
      const Eigen::MatrixXd X = RandomSpd(rng, n, 0.1), Z = RandomSpd(rng, n, 0.1);
      const Eigen::MatrixXd LX = Lower(X), LZ = Lower(Z);
      const Eigen::MatrixXd R = LZ.triangularView<Eigen::Lower>().solve(
          Eigen::MatrixXd::Identity(n, n));
      const Eigen::MatrixXd Zinv = Z.inverse();
      Eigen::MatrixXd expected = Eigen::MatrixXd::Zero(m, m);
      Eigen::MatrixXd work = Eigen::MatrixXd::Zero(n, n), work2 = work;
      AddPsdSchur(block, X, Zinv, &expected, &work, &work2);
      const Eigen::Index nc = static_cast<Eigen::Index>(block.coefs.size());
      Eigen::MatrixXd M = Eigen::MatrixXd::Constant(m, m, 0.5);  // the update adds to M
      Eigen::MatrixXd u(n, n * nc), b(static_cast<Eigen::Index>(n) * n, nc), s(nc, nc);
      AddPsdSchurFactored(block, LX, R, &M, &u, &b, &s);
      double scale = 0.0;
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i <= j; ++i) scale = std::max(scale, std::abs(expected(i, j)));
      }
      ASSERT_GT(scale, 0.0);
      for (int j = 0; j < m; ++j) {
        for (int i = 0; i <= j; ++i) {
          EXPECT_NEAR(M(i, j) - 0.5, expected(i, j), 1e-11 * scale)
              << "n = " << n << " skip = " << skip << " at (" << i << ", " << j << ")";
        }
      }
    }
  }
}

TEST(FactoredSchur, DenseForwardAndAdjointEqualTheEntrywiseSums) {
  auto rng = TestRng();
  std::normal_distribution<double> g;
  for (const int skip : {0, 3}) {
    const ConicProblem p = RandomProblem(rng, 24, 30, 1.0, skip);
    const CompiledProblem cp = Compile(p);
    ASSERT_TRUE(cp.blocks[0].factored_schur);
    Eigen::VectorXd y(p.num_vars());
    for (int i = 0; i < y.size(); ++i) y[i] = g(rng);
    BlockMatrix D = BlockMatrix::Zeros(p.cones);
    const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(24, 24, [&] { return g(rng); });
    D.blocks[0] = B + B.transpose();
    D.blocks[1](0, 0) = g(rng);
    Eigen::VectorXd out;
    ApplyForward(cp, D, &out);
    BlockMatrix adj = BlockMatrix::Zeros(p.cones);
    ApplyAdjoint(cp, y, &adj);
    BlockMatrix ref = BlockMatrix::Zeros(p.cones);
    AddTo(p.cones, p.A0, -1.0, &ref);
    for (int i = 0; i < p.num_vars(); ++i) {
      EXPECT_NEAR(out[i], Inner(p.cones, p.A[i], D), 1e-11 * (1.0 + std::abs(out[i])))
          << "skip = " << skip << " var " << i;
      AddTo(p.cones, p.A[i], y[i], &ref);
    }
    for (size_t k = 0; k < p.cones.size(); ++k) {
      EXPECT_LE((adj.blocks[k] - ref.blocks[k]).norm(), 1e-12 * (1.0 + ref.blocks[k].norm()))
          << "skip = " << skip << " block " << k;
    }
  }
}

TEST(FactoredSchur, DenseGramEqualsTheSparseProduct) {
  auto rng = TestRng();
  for (const double density : {0.05, 0.5, 1.0}) {
    const ConicProblem p = RandomProblem(rng, 12, 20, density, 3);
    const Eigen::SparseMatrix<double> S = SvecConstraintRows(p);
    const Eigen::MatrixXd sparse = Eigen::MatrixXd(S * S.transpose());
    const Eigen::MatrixXd dense = DenseGram(p);
    EXPECT_LE((dense - sparse).norm(), 1e-12 * sparse.norm()) << "density " << density;
    // 20 x 78 cells: the dense path, whatever the density.
    EXPECT_TRUE(GramIsDense(p)) << "density " << density;
  }
  for (const double density : {0.02, 0.5}) {
    const ConicProblem p = RandomProblem(rng, 30, 40, density, 3);  // 40 x 466 cells
    const Eigen::SparseMatrix<double> S = SvecConstraintRows(p);
    EXPECT_EQ(GramIsDense(p), 10.0 * static_cast<double>(S.nonZeros()) >=
                                  static_cast<double>(S.rows()) * static_cast<double>(S.cols()))
        << "density " << density;
    EXPECT_LE((DenseGram(p) - Eigen::MatrixXd(S * S.transpose())).norm(),
              1e-12 * Eigen::MatrixXd(S * S.transpose()).norm());
  }
}

// SparseGram (presolve and the certificate's repair on sparse constraints) sums the same
// products position by position; here with several blocks, duplicate entries of one position
// and variables that share positions.
TEST(FactoredSchur, SparseGramEqualsTheSparseProduct) {
  auto rng = TestRng();
  for (const double density : {0.01, 0.05, 0.5}) {
    ConicProblem p = RandomProblem(rng, 25, 60, density, 4);
    p.A[5].Add(0, 3, 7, 0.5);  // a second entry at a stored position
    p.A[5].Add(0, 3, 7, -2.0);
    const Eigen::SparseMatrix<double> S = SvecConstraintRows(p);
    const Eigen::MatrixXd ref = Eigen::MatrixXd(S * S.transpose());
    const Eigen::MatrixXd got = SparseGram(p);
    ASSERT_EQ(got.rows(), 60);
    EXPECT_LE((got - ref).norm(), 1e-13 * ref.norm()) << "density " << density;
    EXPECT_EQ((got - got.transpose()).norm(), 0.0);
  }
}

}  // namespace
}  // namespace certigeo::sdp::internal
