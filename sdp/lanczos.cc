#include "sdp/lanczos.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sdp/dense_la.h"

extern "C" {
void dtrsv_(const char* uplo, const char* trans, const char* diag, const int* n, const double* a,
            const int* lda, double* x, const int* incx);
void dstevr_(const char* jobz, const char* range, const int* n, double* d, double* e,
             const double* vl, const double* vu, const int* il, const int* iu,
             const double* abstol, int* m, double* w, double* z, const int* ldz, int* isuppz,
             double* work, const int* lwork, int* iwork, const int* liwork, int* info);
void dsymv_(const char* uplo, const int* n, const double* alpha, const double* a, const int* lda,
            const double* x, const int* incx, const double* beta, double* y, const int* incy);
}

namespace certigeo::sdp::internal {

namespace {

constexpr int kMaxSteps = 60;
constexpr int kFirstCheck = 8;   // Ritz values are checked from this step on, every other step

// The smallest eigenvalue of the m x m tridiagonal (alpha, beta[1..m-1]) and the last component
// of its unit eigenvector (dstevr, one eigenpair).  False if LAPACK fails.
bool SmallestRitzPair(LanczosWorkspace* ws, int m, double* theta, double* last) {
  std::copy(ws->alpha.begin(), ws->alpha.begin() + m, ws->td.begin());
  std::copy(ws->beta.begin() + 1, ws->beta.begin() + m, ws->te.begin());
  const char jobz = 'V', range = 'I';
  const int il = 1, iu = 1, ldz = m;
  const int lwork = static_cast<int>(ws->twork.size());
  const int liwork = static_cast<int>(ws->tiwork.size());
  const double vl = 0.0, vu = 0.0, abstol = 0.0;
  int found = 0, info = 0, isuppz[2] = {0, 0};
  double w = 0.0;
  dstevr_(&jobz, &range, &m, ws->td.data(), ws->te.data(), &vl, &vu, &il, &iu, &abstol, &found,
          &w, ws->tz.data(), &ldz, isuppz, ws->twork.data(), &lwork, ws->tiwork.data(), &liwork,
          &info);
  if (info != 0 || found < 1) return false;
  *theta = w;
  *last = ws->tz[static_cast<size_t>(m - 1)];
  return true;
}

// w = L^-1 D L^-T v.
void ApplyCongruence(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D, const double* v,
                     double* w, double* tmp, int n) {
  const int one = 1;
  const double a = 1.0, b = 0.0;
  std::copy(v, v + n, tmp);
  dtrsv_("L", "T", "N", &n, L.data(), &n, tmp, &one);    // tmp = L^-T v
  dsymv_("L", &n, &a, D.data(), &n, tmp, &one, &b, w, &one);
  dtrsv_("L", "N", "N", &n, L.data(), &n, w, &one);      // w = L^-1 D tmp
}

}  // namespace

void LanczosWorkspace::Allocate(int order) {
  n = order;
  Q.resize(order, kMaxSteps + 1);
  w.resize(order);
  tmp.resize(order);
  h.resize(kMaxSteps + 1);
  alpha.assign(kMaxSteps, 0.0);
  beta.assign(kMaxSteps + 1, 0.0);
  td.assign(kMaxSteps, 0.0);
  te.assign(kMaxSteps, 0.0);
  tz.assign(kMaxSteps, 0.0);
  twork.assign(20 * kMaxSteps, 0.0);
  tiwork.assign(10 * kMaxSteps, 0);
  shifted.resize(order, order);
  factor.resize(order, order);
}

void LanczosStartVector(int n, double* q) {
  // Fixed and without structure: results do not depend on the call history, and a vector like
  // (1, ..., 1) could be orthogonal to the wanted eigenvector by a symmetry of the problem.
  double norm2 = 0.0;
  for (int i = 0; i < n; ++i) {
    q[i] = 1.0 + 0.5 * std::sin(1.0 + 2.3 * i);
    norm2 += q[i] * q[i];
  }
  const double inv = 1.0 / std::sqrt(norm2);
  for (int i = 0; i < n; ++i) q[i] *= inv;
}

bool SmallestEigenvalueLanczos(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D,
                               double rel_tol, LanczosWorkspace* ws, double* lmin) {
  const int n = static_cast<int>(L.rows());
  if (n == 0 || ws->n != n) return false;
  LanczosStartVector(n, ws->Q.col(0).data());
  Eigen::VectorXd& coef = ws->h;
  const int kmax = std::min(kMaxSteps, n);
  ws->beta[0] = 0.0;
  double snorm = 0.0;
  for (int k = 0; k < kmax; ++k) {
    ApplyCongruence(L, D, ws->Q.col(k).data(), ws->w.data(), ws->tmp.data(), n);
    // Full reorthogonalization, twice (classical Gram-Schmidt is stable when repeated).
    auto basis = ws->Q.leftCols(k + 1);
    coef.head(k + 1).noalias() = basis.transpose() * ws->w;
    ws->alpha[k] = coef[k];
    ws->w.noalias() -= basis * coef.head(k + 1);
    coef.head(k + 1).noalias() = basis.transpose() * ws->w;
    ws->alpha[k] += coef[k];
    ws->w.noalias() -= basis * coef.head(k + 1);
    double b = ws->w.norm();
    // An invariant Krylov subspace: the round-off left in w is no new direction (normalizing it
    // would restart from noise).  |alpha_k| + beta_k bounds |S| from below.
    snorm = std::max(snorm, std::abs(ws->alpha[k]) + ws->beta[k]);
    if (b <= 1e-12 * snorm) b = 0.0;
    ws->beta[k + 1] = b;
    const int m = k + 1;
    const bool last = m == kmax || !(b > 0.0);
    if (last || (m >= kFirstCheck && m % 2 == 0)) {
      double theta = 0.0, s_last = 0.0;
      if (!SmallestRitzPair(ws, m, &theta, &s_last) || !std::isfinite(theta)) return false;
      // |S u - theta u| = b |s_m| for the Ritz vector u = Q s (Paige).
      const double resid = std::abs(b * s_last);
      if (resid <= rel_tol * std::abs(theta) || !(b > 0.0)) {
        *lmin = theta;
        return true;
      }
      if (m == kmax) return false;
    }
    ws->Q.col(k + 1) = ws->w / b;
  }
  return false;
}

bool VerifiedStepLanczos(const Eigen::MatrixXd& V, const Eigen::MatrixXd& L,
                         const Eigen::MatrixXd& D, LanczosWorkspace* ws, double* step) {
  double lmin = 0.0;
  if (!SmallestEigenvalueLanczos(L, D, kLanczosTol, ws, &lmin)) return false;
  const double a = lmin < 0.0 ? -1.0 / lmin : std::numeric_limits<double>::infinity();
  // V + t D > 0 means a_true > t: with t = a / (1 + tol), a <= (1 + tol) a_true; with the cap,
  // a full step keeps the margin of the largest fraction.  (a >= a_true holds anyway, the Ritz
  // value being >= lambda_min.)
  const double t = std::min(a / (1.0 + kVerifiedStepTol), 1.0 / kLanczosMaxStepFraction);
  ws->shifted = V;
  ws->shifted.noalias() += t * D;
  if (!CholeskyLowerLapack(ws->shifted, &ws->factor)) return false;
  *step = a;
  return true;
}

}  // namespace certigeo::sdp::internal
