// The products of large PSD blocks whose coefficients touch few entries (sdp/newton.cc,
// `sparse_pattern`): H(Rz) and the corrector's G formed on the pattern only, and the corrector's
// dX from one fused product, must give the Newton directions of the full products.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/compiled_problem.h"
#include "sdp/ipm_state.h"
#include "tests/sdp/test_util.h"

namespace certigeo::sdp::internal {
namespace {

using certigeo::sdp::testing::TestRng;
using certigeo::sdp::testing::RandomSpd;
using certigeo::sdp::testing::RandomSymmetric;

// One PSD block of order n with m coefficient matrices of `entries` random entries each.
ConicProblem SparseBlockProblem(std::mt19937_64& rng, int n, int m, int entries) {
  std::uniform_int_distribution<int> pos(0, n - 1);
  std::normal_distribution<double> g;
  ConicProblem p;
  p.cones = {{ConeKind::PSD, n}};
  p.c = Eigen::VectorXd::NullaryExpr(m, [&] { return g(rng); });
  p.A.resize(static_cast<size_t>(m));
  for (int i = 0; i < n; ++i) p.A[0].Add(0, i, i, 1.0);  // a trace row keeps M definite
  for (int k = 1; k < m; ++k) {
    for (int e = 0; e < entries; ++e) {
      const int a = pos(rng), b = pos(rng);
      p.A[static_cast<size_t>(k)].Add(0, std::min(a, b), std::max(a, b), g(rng));
    }
  }
  for (int i = 0; i < n; ++i) p.A0.Add(0, i, i, -1.0);
  return p;
}



struct Directions {
  Eigen::VectorXd dy_aff, dy;
  Eigen::MatrixXd dX_aff, dX, dZ;
};

// Predictor and corrector of one iterate (X, Z, Rz, rb given), with the pattern path on or off.
Directions Newton(const CompiledProblem& cp, const Eigen::MatrixXd& X, const Eigen::MatrixXd& Z,
                  const Eigen::MatrixXd& Rz, const Eigen::VectorXd& rb, bool pattern_path) {
  IpmState s;
  s.Allocate(cp);
  EXPECT_EQ(s.scaling[0].sparse_pattern, true) << "the problem should take the pattern path";
  s.scaling[0].sparse_pattern = pattern_path;
  s.X.blocks[0] = X;
  s.Z.blocks[0] = Z;
  s.Rz.blocks[0] = Rz;
  s.rb = rb;
  EXPECT_TRUE(FactorNewtonSystem(cp, &s));
  FormComplementarityRhs(cp, &s, 0.0, false);
  SolveNewton(cp, &s, &s.dy_aff, &s.dX_aff, &s.dZ_aff);
  const double sigma_mu = 0.3 * X.cwiseProduct(Z).sum() / static_cast<double>(X.rows());
  FormComplementarityRhs(cp, &s, sigma_mu, true);
  SolveNewton(cp, &s, &s.dy, &s.dX, &s.dZ);
  return {s.dy_aff, s.dy, s.dX_aff.blocks[0], s.dX.blocks[0], s.dZ.blocks[0]};
}

TEST(FusedProducts, PatternPathGivesTheDirectionsOfTheFullProducts) {
  auto rng = TestRng();
  const int n = 120, m = 10;
  const CompiledProblem cp = Compile(SparseBlockProblem(rng, n, m, 6));
  const Eigen::MatrixXd X = RandomSpd(rng, n, 0.5), Z = RandomSpd(rng, n, 0.5);
  const Eigen::MatrixXd Rz = 0.1 * RandomSymmetric(rng, n);  // infeasible start: H(Rz) counts
  std::normal_distribution<double> g;
  const Eigen::VectorXd rb = Eigen::VectorXd::NullaryExpr(m, [&] { return g(rng); });
  const Directions full = Newton(cp, X, Z, Rz, rb, false);
  const Directions fused = Newton(cp, X, Z, Rz, rb, true);
  auto rel = [](const auto& a, const auto& b) { return (a - b).norm() / std::max(1.0, b.norm()); };
  EXPECT_LT(rel(fused.dy_aff, full.dy_aff), 1e-10);
  EXPECT_LT(rel(fused.dX_aff, full.dX_aff), 1e-10);
  EXPECT_LT(rel(fused.dy, full.dy), 1e-10);
  EXPECT_LT(rel(fused.dX, full.dX), 1e-10);
  EXPECT_LT(rel(fused.dZ, full.dZ), 1e-10);
  // The fused corrector's dX is exactly symmetric, as the full products' is.
  EXPECT_EQ((fused.dX - fused.dX.transpose()).cwiseAbs().maxCoeff(), 0.0);
  EXPECT_GT(full.dX.norm(), 0.0);
}

}  // namespace
}  // namespace certigeo::sdp::internal
