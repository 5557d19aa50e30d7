// certigeo::sdp (internal) — the constraint matrix in svec coordinates.
#pragma once

#include <vector>

#include <Eigen/Core>
#include <Eigen/SparseCore>

#include "sdp/problem.h"

namespace certigeo::sdp::internal {

/// Dimension of the cone product in svec coordinates (n (n + 1) / 2 per PSD block of order n).
long SvecDimension(const std::vector<Cone>& cones);

/// Row i is A_i in svec coordinates of the cone product (PSD blocks: upper triangle, column by
/// column, off-diagonal entries scaled by sqrt 2; vector cones: their entries), so that
/// S S' is the Gram matrix of the trace inner products <A_i, A_j>.
Eigen::SparseMatrix<double> SvecConstraintRows(const ConicProblem& p);

/// True when S S' (S = SvecConstraintRows(p)) is better formed densely: always for small S (at
/// most 4096 cells, where the sparse product and a sparse LDL' cost more than a tiny solve);
/// above that when at least a tenth of S is nonzero and S fits in 32 MB as a dense matrix
/// (Eigen's sparse product then costs ~10x a dense rank-k update: 3 ms against 0.1 ms for 43
/// dense constraints on a 22 x 22 block, and building the sparse S costs as much again).
bool GramIsDense(const ConicProblem& p);

/// S S' as a dense symmetric matrix (both triangles), S' formed densely straight from the
/// problem's entries, then Eigen's product (small S) or one dsyrk.
Eigen::MatrixXd DenseGram(const ConicProblem& p);

/// S S' as a dense symmetric matrix (both triangles): DenseGram when GramIsDense, else
/// SparseGram.
Eigen::MatrixXd GramMatrix(const ConicProblem& p);

/// S S' as a dense symmetric matrix (both triangles) for a sparse S: the same products as the
/// sparse product S S', summed position by position (m^2 doubles of memory, no sparse matrix).
Eigen::MatrixXd SparseGram(const ConicProblem& p);

}  // namespace certigeo::sdp::internal
