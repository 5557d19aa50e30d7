// certigeo::sdp (internal) — the smallest eigenvalues of two symmetric matrices of the same
// order at once, one per SIMD lane.
//
// Why: every iteration needs lambda_min of the X-side and of the Z-side step matrices of each
// PSD block, two independent problems of the same size.  At orders 20-39 both halves of the
// work, the Householder tridiagonalization and the Laguerre iteration on the tridiagonal, are
// bound by latency and short loops, not by flops: run side by side in the two lanes of a
// 16-byte register they cost little more than one of them (rand22, 22 x 22: 4.2 us for the
// pair against 2 x 3.8 us for Eigen's tridiagonalization).  Each lane performs exactly the
// operations a one-matrix version would, so a lane's result does not depend on the other.
#pragma once

namespace certigeo::sdp::internal {

/// Householder reduction of the symmetric n x n matrices A0 and A1 (column-major, leading
/// dimension n, lower triangles read) to tridiagonal form: diagonals d0, d1 (n entries) and
/// subdiagonals e0, e1 (n - 1 entries; only their squares matter to the callers).  `work` holds
/// 2 n^2 + 2 n doubles.  A lane whose column is already reduced (tail norm^2 <= DBL_MIN) takes
/// no reflection, as in LAPACK's dlarfg and Eigen.  Non-finite input gives non-finite output.
void TridiagonalizePair(int n, const double* A0, const double* A1, double* d0, double* e0,
                        double* d1, double* e1, double* work);

/// SmallestEigenvalueTridiagonal (cones.h) of two tridiagonals of order n at once: *l0 and *l1
/// are bit for bit what it returns for (d0, e0) and (d1, e1).  e0 and e1 are overwritten by
/// their squares.
void SmallestEigenvalueTridiagonalPair(int n, const double* d0, double* e0, const double* d1,
                                       double* e1, double* l0, double* l1);

/// Lower Cholesky factors of A0 + cap D0 and A1 + cap D1 (symmetric n x n, column-major,
/// lower triangles read; D0 and D1 may be null for cap 0) in one pass, right-looking, both
/// lanes at once.  *ok0 and *ok1 tell which are numerically positive definite (every pivot
/// > 0).  When L0 / L1 is not null and that side succeeded, it receives the factor with a zero
/// strict upper triangle.  `work` holds 2 n^2 doubles.  The pass stops as soon as both sides
/// have failed.
void CholeskyLowerPair(int n, const double* A0, const double* D0, const double* A1,
                       const double* D1, double cap, double* L0, double* L1, bool* ok0, bool* ok1,
                       double* work);

}  // namespace certigeo::sdp::internal
