// certigeo::sdp (internal) — step lengths of large PSD blocks from a Lanczos estimate of the
// smallest eigenvalue of L^-1 D L^-T, verified by one Cholesky factorization.
//
// The exact eigenvalue (dsygst + dsyevr, ~2.3 n^3 flops, half of them BLAS-2) was 30% of an
// mcp500 solve.  A few dozen Lanczos steps cost 4 n^2 flops each (plus 4 n k to reorthogonalize
// step k) and never form L^-1 D L^-T; one Cholesky factorization (n^3 / 3) then proves the
// estimate (SDPT3 and CSDP also take their step lengths from Lanczos; the proof is ours).  The proof matters: the Ritz value is never below
// lambda_min, and with a cluster of eigenvalues Lanczos can converge to a member of the cluster
// while the smallest eigenvalue's eigenvector is still hidden in round-off.
#pragma once

#include <vector>

#include <Eigen/Core>

namespace certigeo::sdp::internal {

/// Orders from which a PSD block's step length is taken from Lanczos.  Below, the exact path is
/// as cheap, and the ill-posed small SDPLIB solves keep their bits.
constexpr int kLanczosMinDim = 100;

/// Lanczos stops at a relative residual of kLanczosTol; a step is accepted once proven within a
/// factor 1 + kVerifiedStepTol of the true one.
constexpr double kLanczosTol = 1e-6;
constexpr double kVerifiedStepTol = 1e-3;

/// The largest fraction of a step the solver takes (it takes min(1, gamma a), gamma <= this):
/// the proof keeps a full step as far from the boundary as the exact step length would.
constexpr double kLanczosMaxStepFraction = 0.995;
static_assert(kLanczosMaxStepFraction * (1.0 + kVerifiedStepTol) < 1.0,
              "a step proven to 1 + kVerifiedStepTol must stay inside after the fraction");

/// Scratch of SmallestEigenvalueLanczos and VerifiedStepLanczos, sized once for order n.
struct LanczosWorkspace {
  int n = 0;
  Eigen::MatrixXd Q;            // n x (steps + 1) Lanczos basis
  Eigen::VectorXd w, tmp, h;    // operator result and scratch, orthogonalization coefficients
  std::vector<double> alpha, beta;
  std::vector<double> td, te, tz, twork;  // dstevr on the Lanczos tridiagonal
  std::vector<int> tiwork;
  Eigen::MatrixXd shifted, factor;        // V + t D and its Cholesky factor
  void Allocate(int order);
};

/// Estimates lambda_min(S), S = L^-1 D L^-T (L lower triangular, D symmetric, lower triangle
/// read), by Lanczos with full reorthogonalization from LanczosStartVector.  Returns false when
/// the smallest Ritz value has not reached |residual| <= rel_tol |theta| within the step budget.
/// The Ritz value is never below lambda_min but can be above it by more than the residual
/// (see the top of this file): not a step length by itself.
bool SmallestEigenvalueLanczos(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D,
                               double rel_tol, LanczosWorkspace* ws, double* lmin);

/// The largest a_true with V + a_true D PSD (V = L L'), or infinity, proven to a factor.  On
/// true, *step >= a_true up to round-off (a Ritz value), and a Cholesky factor of V + t D with
/// t = min(*step / (1 + kVerifiedStepTol), 1 / kLanczosMaxStepFraction) proves a_true > t:
/// either *step <= (1 + kVerifiedStepTol) a_true, or a full step is at most
/// kLanczosMaxStepFraction a_true.  So min(1, gamma *step) with gamma <= kLanczosMaxStepFraction
/// keeps a margin to the boundary whichever eigenvalue Lanczos converged to.  False when
/// Lanczos does not converge or the proof fails: the caller computes the eigenvalue exactly.
bool VerifiedStepLanczos(const Eigen::MatrixXd& V, const Eigen::MatrixXd& L,
                         const Eigen::MatrixXd& D, LanczosWorkspace* ws, double* step);

/// The start vector of SmallestEigenvalueLanczos (unit norm; exposed for tests).
void LanczosStartVector(int n, double* q);

}  // namespace certigeo::sdp::internal
