// certigeo::sdp (internal) — the constraint matrix in svec coordinates.
#pragma once

#include <vector>

#include <Eigen/SparseCore>

#include "sdp/problem.h"

namespace certigeo::sdp::internal {

/// Dimension of the cone product in svec coordinates (n (n + 1) / 2 per PSD block of order n).
long SvecDimension(const std::vector<Cone>& cones);

/// Row i is A_i in svec coordinates of the cone product (PSD blocks: upper triangle, column by
/// column, off-diagonal entries scaled by sqrt 2; vector cones: their entries), so that
/// S S' is the Gram matrix of the trace inner products <A_i, A_j>.
Eigen::SparseMatrix<double> SvecConstraintRows(const ConicProblem& p);

}  // namespace certigeo::sdp::internal
