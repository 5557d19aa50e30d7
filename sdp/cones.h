// certigeo::sdp (internal) — per-cone kernels of the interior-point method: step lengths,
// Nesterov-Todd scaling of second-order cones, Jordan-algebra products.
#pragma once

#include <limits>

#include <Eigen/Core>
#include <Eigen/Eigenvalues>

#include "sdp/dense_la.h"

namespace certigeo::sdp::internal {

constexpr double kInfStep = std::numeric_limits<double>::infinity();

/// Largest alpha >= 0 with x + alpha d >= 0 (infinity when d >= 0).
double MaxStepNonnegative(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& d);

/// Largest alpha >= 0 with x + alpha d in the second-order cone; x must be interior.
double MaxStepSecondOrder(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& d);

/// Largest alpha >= 0 with X + alpha D PSD, from the lower Cholesky factor L of X (X = L L'):
/// alpha = -1 / lambda_min(L^-1 D L^-T).  `work` (n x n) and `eig` are caller-owned scratch.
double MaxStepPsd(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D, Eigen::MatrixXd* work,
                  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>* eig);

/// Same, through LAPACK (dsygst + dsyevr for one eigenvalue) for blocks of order >=
/// kEigMinDim when `ws` was allocated for that order; otherwise the overload above with `eig`.
double MaxStepPsd(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D, Eigen::MatrixXd* work,
                  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>* eig, EigWorkspace* ws);

/// Order from which small blocks find lambda_min from a Householder tridiagonalization and a
/// Sturm / Laguerre iteration instead of Eigen's tridiagonal QR (19 of the 22 us of a 22 x 22
/// eigensolve), both run for the X and the Z side at once (sdp/eigen_pair.h).
constexpr int kTridiagLaguerreMinDim = 20;

/// Scratch of the small-block step lengths, sized once for order n.
struct SmallEigWorkspace {
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig;     // n < kTridiagLaguerreMinDim
  // n >= kTridiagLaguerreMinDim: the two tridiagonals, and the scratch of the two-lane
  // kernels (2 n^2 + 2 n; newton.cc's pair Cholesky uses it too).
  Eigen::VectorXd d, e, d1, e1, pair_work;
  bool use_tri = false;
  void Allocate(int order);
};

/// Smallest eigenvalue of the symmetric tridiagonal matrix with diagonal d and subdiagonal e
/// (e is overwritten by its squares), to the accuracy of bisection with tolerance
/// 4 eps |lambda| + eps ||T||; never above the true value by more than that tolerance (step
/// lengths rely on it).
double SmallestEigenvalueTridiagonal(int n, const double* d, double* e);

/// The small-block MaxStepPsd in pieces, for callers that bound before they solve (same
/// arithmetic as MaxStepPsd(L, D, work, eig)): S = L^-1 D L^-T into *work; Gershgorin lower and
/// min-diagonal upper bounds of lambda_min(S) from its lower triangle; lambda_min(S) (NaN when
/// the eigensolver fails; S is rescaled in place by a power of two).
void FormCongruenceSmall(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D,
                         Eigen::MatrixXd* work);
void CongruenceBounds(const Eigen::MatrixXd& S, double* lower, double* upper);
double SmallestEigenvalueFormed(Eigen::MatrixXd* S, SmallEigWorkspace* ws);
/// SmallestEigenvalueFormed of two formed matrices of the workspace's order at once: *l0 and
/// *l1 are bit for bit what it returns for *S0 and *S1 (orders 20-39 share the work; see
/// sdp/eigen_pair.h).
void SmallestEigenvaluesFormed(Eigen::MatrixXd* S0, Eigen::MatrixXd* S1, SmallEigWorkspace* ws,
                               double* l0, double* l1);

/// det(x) = x0^2 - |x1|^2 for the second-order cone.
double SocDet(const Eigen::Ref<const Eigen::VectorXd>& x);

/// Nesterov-Todd scaling of a second-order cone pair (x = X part, z = Z part), both interior:
/// a symmetric W with W x = W^-1 z = lambda.  W = eta (2 w w' - J), J = diag(1, -1, ..., -1).
struct SocScaling {
  double eta = 1.0;
  Eigen::VectorXd w;        ///< unit hyperbolic vector: w' J w = 1
  Eigen::VectorXd lambda;   ///< scaled point
};

/// Fills *s (whose vectors are resized only if needed).  Returns false when x or z is not
/// strictly inside the cone.
bool ComputeSocScaling(const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& z, SocScaling* s);
/// out = W v.
void SocApplyW(const SocScaling& s, const Eigen::Ref<const Eigen::VectorXd>& v,
               Eigen::Ref<Eigen::VectorXd> out);
/// out = W^-1 v.
void SocApplyWinv(const SocScaling& s, const Eigen::Ref<const Eigen::VectorXd>& v,
                  Eigen::Ref<Eigen::VectorXd> out);
/// W^-2 = (2 u u' - J) * inv_eta2 with u = J (w o w): W = eta P(w), so W^2 = eta^2 P(w o w)
/// and P(v)^-1 = P(J v) for det v = 1.  *u is resized only if needed.
void SocWinvSquaredFactors(const SocScaling& s, Eigen::VectorXd* u, double* inv_eta2);
/// out = (2 u (u'v) - J v) * inv_eta2, i.e. W^-2 v from the factors above.
void SocApplyWinvSquared(const Eigen::VectorXd& u, double inv_eta2,
                         const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out);
/// Jordan product a o b = (a'b, a0 b1 + b0 a1).
void JordanProduct(const Eigen::Ref<const Eigen::VectorXd>& a,
                   const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out);
/// Solves lambda o u = v for u (lambda interior).
void ArrowSolve(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> u);

/// Z = L^-1 Z for a lower triangular n x n L, column-major raw arrays; reciprocal pivots in
/// Eigen's order, so small-block results stay bit-identical to the Eigen path.
void LowerSolveInPlace(const double* L, int n, double* Z);

}  // namespace certigeo::sdp::internal
