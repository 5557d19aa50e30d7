#include "sdp/cones.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

#include "sdp/eigen_pair.h"

namespace certigeo::sdp::internal {

double MaxStepNonnegative(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& d) {
  double alpha = kInfStep;
  for (Eigen::Index i = 0; i < x.size(); ++i) {
    if (d[i] < 0.0) alpha = std::min(alpha, -x[i] / d[i]);
  }
  return alpha;
}

double SocDet(const Eigen::Ref<const Eigen::VectorXd>& x) {
  return x[0] * x[0] - x.tail(x.size() - 1).squaredNorm();
}

double MaxStepSecondOrder(const Eigen::Ref<const Eigen::VectorXd>& x,
                          const Eigen::Ref<const Eigen::VectorXd>& d) {
  // det(x + a d) = qa a^2 + 2 qb a + qc with qc > 0; the first positive root is where the ray
  // leaves the cone (it cannot reach -K without crossing the boundary).
  const Eigen::Index n = x.size();
  const double qa = d[0] * d[0] - d.tail(n - 1).squaredNorm();
  const double qb = x[0] * d[0] - x.tail(n - 1).dot(d.tail(n - 1));
  const double qc = SocDet(x);
  double alpha = kInfStep;
  if (d[0] < 0.0) alpha = -x[0] / d[0];  // x0 + a d0 >= 0 is part of the cone
  const double scale = std::max({std::abs(qa), std::abs(qb), std::abs(qc), 1e-300});
  if (std::abs(qa) <= 1e-15 * scale) {
    if (qb < 0.0) alpha = std::min(alpha, -qc / (2.0 * qb));
    return alpha;
  }
  const double disc = qb * qb - qa * qc;
  if (disc < 0.0) return alpha;  // det never vanishes (qa > 0 here)
  const double sq = std::sqrt(disc);
  const double q = -(qb + std::copysign(sq, qb));
  const double r1 = q / qa;
  const double r2 = q != 0.0 ? qc / q : kInfStep;
  for (double r : {r1, r2}) {
    if (r > 0.0) alpha = std::min(alpha, r);
  }
  return alpha;
}

double MaxStepPsd(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D, Eigen::MatrixXd* work,
                  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>* eig) {
  // S = L^-1 D L^-T, computed as T = L^-1 D, S = L^-1 T' (S is symmetric).
  Eigen::MatrixXd& S = *work;
  S = D;
  L.triangularView<Eigen::Lower>().solveInPlace(S);
  S.transposeInPlace();
  L.triangularView<Eigen::Lower>().solveInPlace(S);
  eig->compute(S, Eigen::EigenvaluesOnly);
  if (eig->info() != Eigen::Success) return 0.0;
  const double lmin = eig->eigenvalues()[0];
  return lmin < 0.0 ? -1.0 / lmin : kInfStep;
}

namespace {

// Blocks up to this order form S on raw arrays.  The loops repeat the operations of Eigen's
// triangular_solve_matrix (column-oriented, reciprocal pivots) in the same order, which is
// bitwise the same result up to order 4 (beyond, Eigen's panel blocking reorders the sums);
// step lengths of the ill-posed hinf problems flip on that round-off.
constexpr int kRawCongruenceDim = 4;


}  // namespace

// Small blocks: the same operations as MaxStepPsd(L, D, work, eig) above, split so that MaxSteps
// can bound every block before it pays for eigenvalues.
void FormCongruenceSmall(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D,
                         Eigen::MatrixXd* work) {
  Eigen::MatrixXd& S = *work;
  if (L.rows() <= kRawCongruenceDim) {
    const int n = static_cast<int>(L.rows());
    double* s = S.data();
    const double* d = D.data();
    for (int i = 0; i < n * n; ++i) s[i] = d[i];
    LowerSolveInPlace(L.data(), n, s);
    for (int j = 0; j < n; ++j) {
      for (int i = j + 1; i < n; ++i) std::swap(s[i + j * n], s[j + i * n]);
    }
    LowerSolveInPlace(L.data(), n, s);
    return;
  }
  S = D;
  L.triangularView<Eigen::Lower>().solveInPlace(S);
  S.transposeInPlace();
  L.triangularView<Eigen::Lower>().solveInPlace(S);
}

void CongruenceBounds(const Eigen::MatrixXd& S, double* lower, double* upper) {
  // The eigensolver reads the lower triangle only; so do these bounds.
  const Eigen::Index n = S.rows();
  double lb = kInfStep, ub = kInfStep;
  for (Eigen::Index j = 0; j < n; ++j) {
    double r = 0.0;
    for (Eigen::Index i = 0; i < j; ++i) r += std::abs(S(j, i));       // row j, left of diagonal
    for (Eigen::Index i = j + 1; i < n; ++i) r += std::abs(S(i, j));   // column j, below
    lb = std::min(lb, S(j, j) - r);
    ub = std::min(ub, S(j, j));
  }
  *lower = lb;
  *upper = ub;
}

namespace {

// Eigen's tridiagonal QR deflates when |e_i| <= eps sqrt(|d_i| + |d_i+1|), which is not scale
// invariant: for ||S|| >> 1 it keeps iterating far below round-off (most of the solve time on
// small problems), for ||S|| << 1 it stops early.  Scaling S by a power of two (exact) to
// norm ~1 makes the test the usual eps ||S||; the eigenvalue is scaled back exactly.  The
// Laguerre path's tolerances are relative anyway; it is scaled the same way.  Returns the
// exponent.
int ScaleToUnitMax(Eigen::MatrixXd* S) {
  double amax = 0.0;
  const Eigen::Index n = S->rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) amax = std::max(amax, std::abs((*S)(i, j)));
  }
  if (!(amax > 0.0) || !std::isfinite(amax)) return 0;
  const int expo = std::ilogb(amax);
  if (expo != 0) *S *= std::ldexp(1.0, -expo);
  return expo;
}

double SmallestEigenvalueQr(const Eigen::MatrixXd& S, SmallEigWorkspace* ws) {
  ws->eig.compute(S, Eigen::EigenvaluesOnly);
  if (ws->eig.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return ws->eig.eigenvalues()[0];
}

}  // namespace

double SmallestEigenvalueFormed(Eigen::MatrixXd* S, SmallEigWorkspace* ws) {
  const int expo = ScaleToUnitMax(S);
  if (!ws->use_tri) return std::ldexp(SmallestEigenvalueQr(*S, ws), expo);
  // The pair reduction with S in both lanes: the same bits as S next to any other matrix.
  const int n = static_cast<int>(S->rows());
  TridiagonalizePair(n, S->data(), S->data(), ws->d.data(), ws->e.data(), ws->d1.data(),
                     ws->e1.data(), ws->pair_work.data());
  return std::ldexp(SmallestEigenvalueTridiagonal(n, ws->d.data(), ws->e.data()), expo);
}

void SmallestEigenvaluesFormed(Eigen::MatrixXd* S0, Eigen::MatrixXd* S1, SmallEigWorkspace* ws,
                               double* l0, double* l1) {
  if (!ws->use_tri) {
    *l0 = SmallestEigenvalueFormed(S0, ws);
    *l1 = SmallestEigenvalueFormed(S1, ws);
    return;
  }
  const int expo0 = ScaleToUnitMax(S0), expo1 = ScaleToUnitMax(S1);
  const int n = static_cast<int>(S0->rows());
  TridiagonalizePair(n, S0->data(), S1->data(), ws->d.data(), ws->e.data(), ws->d1.data(),
                     ws->e1.data(), ws->pair_work.data());
  double m0 = 0.0, m1 = 0.0;
  SmallestEigenvalueTridiagonalPair(n, ws->d.data(), ws->e.data(), ws->d1.data(), ws->e1.data(),
                                    &m0, &m1);
  *l0 = std::ldexp(m0, expo0);
  *l1 = std::ldexp(m1, expo1);
}

void SmallEigWorkspace::Allocate(int order) {
  use_tri = order >= kTridiagLaguerreMinDim;
  if (use_tri) {
    d = Eigen::VectorXd::Zero(order);
    e = Eigen::VectorXd::Zero(std::max(1, order));
    d1 = Eigen::VectorXd::Zero(order);
    e1 = Eigen::VectorXd::Zero(std::max(1, order));
    pair_work = Eigen::VectorXd::Zero(2 * order * order + 2 * order);
  } else if (order > 0) {
    // Sizes the solver's workspace by one (cheap) solve.  Not `eig = SelfAdjointEigenSolver(
    // order)`: that constructor leaves the status member uninitialized and the assignment
    // reads it (undefined behaviour, reported by UBSan).
    eig.compute(Eigen::MatrixXd::Zero(order, order), Eigen::EigenvaluesOnly);
  }
}

// SmallestEigenvalueTridiagonal: sdp/eigen_pair.cc, next to its two-lane version.

double MaxStepPsd(const Eigen::MatrixXd& L, const Eigen::MatrixXd& D, Eigen::MatrixXd* work,
                  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>* eig, EigWorkspace* ws) {
  if (L.rows() < kEigMinDim || ws->n != L.rows()) return MaxStepPsd(L, D, work, eig);
  double lmin = 0.0;
  if (!SmallestEigenvalueCongruence(L, D, work, ws, &lmin)) return 0.0;
  return lmin < 0.0 ? -1.0 / lmin : kInfStep;
}

bool ComputeSocScaling(const Eigen::Ref<const Eigen::VectorXd>& x,
                       const Eigen::Ref<const Eigen::VectorXd>& z, SocScaling* s) {
  const Eigen::Index n = x.size();
  const double dx = SocDet(x);
  const double dz = SocDet(z);
  if (!(dx > 0.0) || !(dz > 0.0) || x[0] <= 0.0 || z[0] <= 0.0) return false;
  const double sx = std::sqrt(dx);
  const double sz = std::sqrt(dz);
  // Normalized points xb = x / sqrt(det x), zb = z / sqrt(det z).
  const double xz = (x.dot(z)) / (sx * sz);
  const double gamma = std::sqrt(0.5 * (1.0 + xz));
  if (s->w.size() != n) s->w.resize(n);
  if (s->lambda.size() != n) s->lambda.resize(n);
  // w = (zb + J xb) / (2 gamma): the point with P(w) xb = zb.
  s->w[0] = (z[0] / sz + x[0] / sx) / (2.0 * gamma);
  s->w.tail(n - 1) = (z.tail(n - 1) / sz - x.tail(n - 1) / sx) / (2.0 * gamma);
  // W must be P(w)^(1/2) = P(v) with v the Jordan square root of w: v = (w + e)/sqrt(2(w0+1)).
  s->w[0] += 1.0;
  s->w /= std::sqrt(2.0 * s->w[0]);
  s->eta = std::sqrt(sz / sx);
  SocApplyW(*s, x, s->lambda);
  return true;
}

void SocApplyW(const SocScaling& s, const Eigen::Ref<const Eigen::VectorXd>& v,
               Eigen::Ref<Eigen::VectorXd> out) {
  // W v = eta (2 w (w'v) - J v)
  const Eigen::Index n = v.size();
  const double wv = s.w.dot(v);
  out[0] = s.eta * (2.0 * s.w[0] * wv - v[0]);
  out.tail(n - 1) = s.eta * (2.0 * wv * s.w.tail(n - 1) + v.tail(n - 1));
}

void SocApplyWinv(const SocScaling& s, const Eigen::Ref<const Eigen::VectorXd>& v,
                  Eigen::Ref<Eigen::VectorXd> out) {
  // W^-1 v = (1/eta) (2 (Jw) ((Jw)'v) - J v)
  const Eigen::Index n = v.size();
  const double jwv = s.w[0] * v[0] - s.w.tail(n - 1).dot(v.tail(n - 1));
  out[0] = (2.0 * s.w[0] * jwv - v[0]) / s.eta;
  out.tail(n - 1) = (-2.0 * jwv * s.w.tail(n - 1) + v.tail(n - 1)) / s.eta;
}

void SocWinvSquaredFactors(const SocScaling& s, Eigen::VectorXd* u, double* inv_eta2) {
  const Eigen::Index n = s.w.size();
  if (u->size() != n) u->resize(n);
  (*u)[0] = s.w.squaredNorm();
  u->tail(n - 1) = (-2.0 * s.w[0]) * s.w.tail(n - 1);
  *inv_eta2 = 1.0 / (s.eta * s.eta);
}

void SocApplyWinvSquared(const Eigen::VectorXd& u, double inv_eta2,
                         const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index n = v.size();
  const double two_uv = 2.0 * u.dot(v);
  out[0] = (two_uv * u[0] - v[0]) * inv_eta2;
  for (Eigen::Index i = 1; i < n; ++i) out[i] = (two_uv * u[i] + v[i]) * inv_eta2;
}

void JordanProduct(const Eigen::Ref<const Eigen::VectorXd>& a,
                   const Eigen::Ref<const Eigen::VectorXd>& b, Eigen::Ref<Eigen::VectorXd> out) {
  const Eigen::Index n = a.size();
  const double ab = a.dot(b);
  out.tail(n - 1) = a[0] * b.tail(n - 1) + b[0] * a.tail(n - 1);
  out[0] = ab;
}

void ArrowSolve(const Eigen::Ref<const Eigen::VectorXd>& lambda,
                const Eigen::Ref<const Eigen::VectorXd>& v, Eigen::Ref<Eigen::VectorXd> u) {
  const Eigen::Index n = lambda.size();
  const double l0 = lambda[0];
  const double det = SocDet(lambda);
  const double u0 = (l0 * v[0] - lambda.tail(n - 1).dot(v.tail(n - 1))) / det;
  u.tail(n - 1) = (v.tail(n - 1) - u0 * lambda.tail(n - 1)) / l0;
  u[0] = u0;
}

void LowerSolveInPlace(const double* L, int n, double* Z) {
  for (int i = 0; i < n; ++i) {
    const double a = 1.0 / L[i + i * n];
    for (int j = 0; j < n; ++j) {
      double* z = Z + j * n;
      const double b = (z[i] *= a);
      for (int r = i + 1; r < n; ++r) z[r] -= b * L[r + i * n];
    }
  }
}

}  // namespace certigeo::sdp::internal
