// The linear map L of the SO(3) orbitope LMI, shared by the problem modules.
//
// For a 3x3 matrix A, L(A) is the 4x4 symmetric matrix of Speciale et al. (CVPR 2017, Eq. 13 /
// Eq. 24, from Saunderson et al.): conv SO(3) = {R : I4 + L(R) >= 0}, scaled rotations are
// {S : alpha I4 + L(S) >= 0}, and the essential-matrix set uses 2 I4 + L(E) >= 0.
#pragma once

#include <vector>

#include "sdp/problem.h"

namespace certigeo::problems {

/// Adds sign * L(A) to PSD block `block` of the constraint matrices, where the entries of A are
/// the variables A(r, c) = y[first_var + 3 r + c] (row-major): A[first_var + k] receives the
/// upper-triangle coefficients of entry k.
void AddOrbitopeMap(int block, int first_var, std::vector<sdp::SparseBlockMatrix>* A,
                    double sign = 1.0);

}  // namespace certigeo::problems
