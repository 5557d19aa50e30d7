// Shared helpers for the sdp tests.
#pragma once

#include <functional>
#include <random>
#include <string>

#include <Eigen/Core>
#include <gtest/gtest.h>

#include "sdp/problem.h"

namespace certigeo::sdp::testing {

/// RNG seeded from the running test's name, so every test is reproducible on its own.
inline std::mt19937_64 TestRng() {
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string name = std::string(info->test_suite_name()) + "." + info->name();
  return std::mt19937_64(std::hash<std::string>{}(name));
}

/// B B' / n + shift I for a standard normal n x n B: symmetric positive definite.
inline Eigen::MatrixXd RandomSpd(std::mt19937_64& rng, int n, double shift) {
  std::normal_distribution<double> g;
  const Eigen::MatrixXd B = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  return B * B.transpose() / n + shift * Eigen::MatrixXd::Identity(n, n);
}

/// The symmetric part of a standard normal n x n matrix.
inline Eigen::MatrixXd RandomSymmetric(std::mt19937_64& rng, int n) {
  std::normal_distribution<double> g;
  const Eigen::MatrixXd D = Eigen::MatrixXd::NullaryExpr(n, n, [&] { return g(rng); });
  return 0.5 * (D + D.transpose());
}

/// min y s.t. y - 1 >= 0 (PSD 1x1); value 1.
inline ConicProblem OneByOneProblem() {
  ConicProblem p;
  p.cones = {{ConeKind::PSD, 1}};
  p.c = Eigen::VectorXd::Ones(1);
  p.A0.Add(0, 0, 0, 1.0);
  p.A.resize(1);
  p.A[0].Add(0, 0, 0, 1.0);
  return p;
}

// Z(y) = (y - 1, upper - y) in the nonnegative orthant: feasible for 1 <= y <= upper, empty for
// upper < 1 (upper = 0: the ray X = (1, 1) has A(X) = 0 and <A0, X> = 1).
inline ConicProblem IntervalProblem(double upper) {
  ConicProblem p;
  p.cones = {{ConeKind::Nonnegative, 2}};
  p.c = Eigen::VectorXd::Ones(1);
  p.A.resize(1);
  p.A[0].Add(0, 0, 0, 1.0);
  p.A[0].Add(0, 1, 1, -1.0);
  p.A0.Add(0, 0, 0, 1.0);
  if (upper != 0.0) p.A0.Add(0, 1, 1, -upper);
  return p;
}

/// p.A0 += the dense block matrix A0 (upper triangles of PSD blocks; element r of a vector cone
/// as its entry (r, r)).
inline void AddDenseA0(const BlockMatrix& A0, ConicProblem* p) {
  for (size_t b = 0; b < p->cones.size(); ++b) {
    const Eigen::MatrixXd& B = A0.blocks[b];
    const int k = static_cast<int>(b);
    for (int r = 0; r < B.rows(); ++r) {
      if (p->cones[b].kind == ConeKind::PSD) {
        for (int c = r; c < B.cols(); ++c) p->A0.Add(k, r, c, B(r, c));
      } else {
        p->A0.Add(k, r, r, B(r, 0));
      }
    }
  }
}

}  // namespace certigeo::sdp::testing
