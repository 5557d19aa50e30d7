// certigeo::triangulation (internal) — a homogeneous QCQP in a lifted monomial vector z and
// its Shor relaxation as an sdp::ConicProblem.
//
//   min z'Mz  s.t.  z'A_k z = b_k,  z'B_j z >= r_j          ->   min <M,Z>  s.t. ..., Z >= 0
//
// Optionally with an exact facial reduction Z = V W V' (V: d x d', full column rank) for
// relaxations whose constraints force Z q = 0 for known vectors q (TF, RTF: the fraction
// constraints "times every z_j"); the reduced problem is in W and those constraints vanish.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "sdp/problem.h"

namespace certigeo::triangulation::internal {

/// A sparse symmetric matrix as upper-triangle triplets: (r, c, v) with r <= c means
/// A_rc = A_cr = v.
struct SymSparse {
  std::vector<sdp::Entry> entries;
  /// Adds alpha * z_a * z_b to the quadratic form z'Az.
  void AddBilinear(int a, int b, double alpha);
  /// z'Az.
  double Quadratic(const Eigen::VectorXd& z) const;
  /// A z.
  Eigen::VectorXd Apply(const Eigen::VectorXd& z) const;
  /// Dense (both triangles).
  Eigen::MatrixXd Dense(int dim) const;
  /// <A, Z> for a dense symmetric Z.
  double Inner(const Eigen::MatrixXd& Z) const;
  void Merge();  ///< sums duplicates, drops zeros
};

struct Qcqp {
  int dim = 0;
  SymSparse cost;
  std::vector<SymSparse> eq;
  std::vector<double> eq_rhs;
  std::vector<SymSparse> geq;     ///< z'B_j z >= r_j
  std::vector<double> geq_rhs;
  /// Facial reduction basis (empty: none).  Columns span the face {Z : Z q = 0}.
  Eigen::SparseMatrix<double> V;
  /// Equalities of the paper's formulation that the reduction makes redundant (for sizes).
  int num_implied_eq = 0;
  /// The last num_cheirality entries of geq are the cheirality inequalities (solved RTF form).
  int num_cheirality = 0;

  int reduced_dim() const { return V.cols() > 0 ? static_cast<int>(V.cols()) : dim; }
};

/// The relaxation as a ConicProblem: standard form (block 0: W or Z, PSD; block 1: slacks of
/// the inequalities, Nonnegative) via sdp::FromStandardForm, so the conic optimum is
/// -(relaxation optimum).  Constraints that vanish under the reduction are dropped, and (with
/// `drop_dependent_rows`, which the interior-point solver needs) so are the linearly dependent
/// rows the reduction leaves in TF/RTF (a sparse rank-revealing QR, ~0.6 s at RTF n = 7).
/// `with_cheirality = false` leaves the cheirality inequalities out (a weaker, still valid
/// relaxation): the dual-certificate search, whose affine projections do not keep inequality
/// multipliers signed, cannot use them (they are active at every outlier view).
sdp::ConicProblem ToConic(const Qcqp& q, bool drop_dependent_rows = true,
                          bool with_cheirality = true);

/// Z = V W V' from block 0 of a conic X (identity without reduction).
Eigen::MatrixXd LiftedMatrix(const Qcqp& q, const Eigen::MatrixXd& W);

}  // namespace certigeo::triangulation::internal
