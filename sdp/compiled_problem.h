// certigeo::sdp (internal) — the problem rearranged for the interior-point loop.
//
// The user's ConicProblem is stored by variable (A_i as a list of blocks).  The Schur complement
// and the residuals are computed block by block, so here every block keeps the list of variables
// that touch it, with their entries expanded as the loop needs them.  Built once per Setup().
#pragma once

#include <utility>
#include <vector>

#include <Eigen/Core>

#include "sdp/problem.h"

namespace certigeo::sdp::internal {

/// A_i restricted to one block.  `full` lists both triangles of a PSD block (for the
/// F3-style Schur formula); `upper` is the stored triangle.
struct BlockCoef {
  int var = 0;
  std::vector<Entry> upper;
  std::vector<Entry> full;
  std::vector<int> cols;      ///< distinct column indices of `full` (PSD only)
  std::vector<int> col_slot;  ///< per entry of `full`: index of its column in `cols`
  double norm_fro = 0.0;
  bool dense_schur = false;   ///< form X A_i Z^-1 densely instead of the entrywise formula
};

/// One scalar coefficient in the block's dense storage: value at data()[offset], times y[var].
/// PSD off-diagonal entries appear twice (both triangles), so A(D) and A'(y) are plain sums.
struct FlatEntry {
  int var = 0;
  int offset = 0;
  double value = 0.0;
};

struct CompiledBlock {
  Cone cone;
  std::vector<FlatEntry> flat;           ///< every coef's entries, in coef order
  std::vector<FlatEntry> flat_a0;        ///< A0's entries (var unused)
  std::vector<BlockCoef> coefs;          ///< one per variable touching the block, by var
  std::vector<Entry> a0;                 ///< A0 restricted to this block (upper triangle)
  double a0_norm = 0.0;
  // Vector cones: coefs as a dense (dim x coefs.size()) matrix, column j = coefs[j].
  Eigen::MatrixXd dense_coefs;
  /// Second-order cones: B'JB for B = dense_coefs, J = diag(1, -1, ..., -1).  Constant, so the
  /// Schur term B'W^-2 B = (2 g g' - B'JB) / eta^2 (g = B'u) costs O(nc^2) per iteration.
  Eigen::MatrixXd soc_bjb;
  /// PSD blocks with dense enough coefficients: the Schur term is formed as M_pq = <B_p, B_q>
  /// from the scaled coefficients B_q = L_Z^-1 A_q L_X (AddPsdSchurFactored): dense products
  /// and one rank-k update instead of the per-entry formulas of AddPsdSchur.
  bool factored_schur = false;
  /// Estimated cost of this block's share of the Schur complement per iterate, in dgemm flops
  /// (the cost model of ChooseSchurPaths, for the path chosen).
  double schur_flops = 0.0;
  /// factored_schur: [A_1; ...; A_nc] stacked vertically ((n nc) x n, A_q(i, j) at
  /// i + n q + n nc j), both triangles of every coef.
  Eigen::MatrixXd stacked_coefs;
  /// factored_schur: coefs[q].var == q for every q, so the update goes straight into M.
  bool coef_vars_leading = false;
  /// factored_schur with coef_vars_leading: the upper triangles packed (n (n+1)/2 x nc; entry
  /// (i, j), i <= j, at row j (j+1)/2 + i), so that A(D) and A'(y) are one dgemv each over half
  /// the memory of stacked_coefs; `packed_scratch` holds one packed matrix for them (scratch of
  /// the const ApplyForward / ApplyAdjoint; a CompiledProblem serves one solve at a time).
  Eigen::MatrixXd packed_coefs;
  mutable Eigen::VectorXd packed_scratch;
  /// Vector cones: for each pair p <= q of coefs (q outer, p inner), the offset of the Schur
  /// entry M(min(var_p, var_q), max(..)) in the column-major m x m matrix.
  std::vector<long> schur_offset;
  /// Nonnegative blocks whose rows are sparse (the sum over rows of nnz^2 is under a quarter
  /// of dim nc^2): dense_coefs by rows, row r's (coef index, value) pairs at
  /// [diag_row_start[r], diag_row_start[r + 1]) of diag_row_entries, coef indices increasing.
  /// AddDiagonalSchur then forms B' diag(h) B from these instead of a dense product: the LP
  /// block of a branch-and-bound relaxation (two rows per binary) made that product cubic.
  /// Empty when the block takes the dense product.
  std::vector<int> diag_row_start;
  std::vector<std::pair<int, double>> diag_row_entries;
};

struct CompiledProblem {
  int m = 0;
  int degree = 0;                        ///< barrier degree: sum of PSD orders, LP dims, #SOC
  std::vector<CompiledBlock> blocks;
  Eigen::VectorXd c;
  double c_norm = 0.0;
  double a0_norm = 0.0;
  int num_zero_rows = 0;                 ///< total dimension of Zero blocks
};

/// Builds the block-wise view; `problem` must be valid and normalized.
CompiledProblem Compile(const ConicProblem& problem);

/// out = sum_i y_i A_i (- A0 when subtract_a0), for every block (dense).
void ApplyAdjoint(const CompiledProblem& cp, const Eigen::VectorXd& y, BlockMatrix* out,
                  bool subtract_a0 = true);
/// out_i = <A_i, D> for a dense block matrix D.
void ApplyForward(const CompiledProblem& cp, const BlockMatrix& D, Eigen::VectorXd* out);

}  // namespace certigeo::sdp::internal
