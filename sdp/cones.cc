#include "sdp/cones.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <utility>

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

double SmallestEigenvalueFormed(Eigen::MatrixXd* S, SmallEigWorkspace* ws) {
  // Eigen's tridiagonal QR deflates when |e_i| <= eps sqrt(|d_i| + |d_i+1|), which is not scale
  // invariant: for ||S|| >> 1 it keeps iterating far below round-off (most of the solve time on
  // small problems), for ||S|| << 1 it stops early.  Scaling S by a power of two (exact) to
  // norm ~1 makes the test the usual eps ||S||; the eigenvalue is scaled back exactly.
  int expo = 0;
  double amax = 0.0;
  const Eigen::Index n = S->rows();
  for (Eigen::Index j = 0; j < n; ++j) {
    for (Eigen::Index i = j; i < n; ++i) amax = std::max(amax, std::abs((*S)(i, j)));
  }
  if (amax > 0.0 && std::isfinite(amax)) {
    expo = std::ilogb(amax);
    if (expo != 0) *S *= std::ldexp(1.0, -expo);
  }
  if (ws->use_tri) {
    ws->tri.compute(*S);
    ws->d = ws->tri.diagonal();
    ws->e.head(n - 1) = ws->tri.subDiagonal();
    const double lmin =
        SmallestEigenvalueTridiagonal(static_cast<int>(n), ws->d.data(), ws->e.data());
    return std::ldexp(lmin, expo);
  }
  ws->eig.compute(*S, Eigen::EigenvaluesOnly);
  if (ws->eig.info() != Eigen::Success) return std::numeric_limits<double>::quiet_NaN();
  return std::ldexp(ws->eig.eigenvalues()[0], expo);
}

void SmallEigWorkspace::Allocate(int order) {
  use_tri = order >= kTridiagLaguerreMinDim;
  if (use_tri) {
    tri = Eigen::Tridiagonalization<Eigen::MatrixXd>(order);
    d = Eigen::VectorXd::Zero(order);
    e = Eigen::VectorXd::Zero(std::max(1, order));
  } else if (order > 0) {
    // Sizes the solver's workspace by one (cheap) solve.  Not `eig = SelfAdjointEigenSolver(
    // order)`: that constructor leaves the status member uninitialized and the assignment
    // reads it (undefined behaviour, reported by UBSan).
    eig.compute(Eigen::MatrixXd::Zero(order, order), Eigen::EigenvaluesOnly);
  }
}

double SmallestEigenvalueTridiagonal(int n, const double* d, double* e) {
  if (n == 0) return kInfStep;
  SturmBracket bracket;
  if (!SturmBracketSquaring(n, d, e, &bracket)) return std::numeric_limits<double>::quiet_NaN();
  constexpr double kEps = std::numeric_limits<double>::epsilon();
  const double pivmin = bracket.pivmin, abstol = bracket.abstol;
  double lo = bracket.lo, hi = bracket.hi;
  // Safeguarded Laguerre iteration on p(x) = det(T - x I) from below the spectrum: for a
  // polynomial with only real roots, Laguerre started left of the smallest root increases
  // monotonically to it, cubically near it (Newton, used before, converges only linearly,
  // rate 1 - 1/n, while x is far from the spectrum: ~2x the work at n = 20-40).  The signs of
  // the LDL' pivots (Sturm count, guarded as in LAPACK's dstebz) keep a bracket [lo, hi]; a
  // step leaving it is replaced by bisection.  The pivot recurrence q_i = d_i - x - e_i^2 /
  // q_{i-1} also gives q_i' and q_i'', hence g = (log|p|)' and h = (log|p|)''.
  double x = lo;
  bool probed = false;
  const double nd = static_cast<double>(n);
  for (int iter = 0; iter < 200; ++iter) {
    const double tol = 4.0 * kEps * std::max(std::abs(lo), std::abs(hi)) + abstol;
    if (hi - lo <= tol) return 0.5 * (lo + hi);
    int count = 0;
    double q = d[0] - x, dq = -1.0, ddq = 0.0;
    if (std::abs(q) < pivmin) q = -pivmin;
    if (q <= 0.0) ++count;
    double inv = 1.0 / q;
    double g = dq * inv;
    double h = -g * g;
    for (int i = 1; i < n; ++i) {
      const double r = e[i - 1] * inv;        // e^2 / q
      const double r2 = r * inv;              // e^2 / q^2
      ddq = r2 * (ddq - 2.0 * dq * dq * inv);
      dq = -1.0 + r2 * dq;
      q = d[i] - r - x;
      if (std::abs(q) < pivmin) q = -pivmin;
      if (q <= 0.0) ++count;
      inv = 1.0 / q;
      const double t = dq * inv;
      g += t;
      h += ddq * inv - t * t;
    }
    if (count >= 1) {
      hi = std::min(hi, x);
    } else {
      lo = std::max(lo, x);
    }
    double next = 0.5 * (lo + hi);
    if (count == 0 && g < 0.0) {
      // Laguerre: x += n / (|g| + sqrt((n-1)(n H - g^2))) with H = g^2 - p''/p = -h.
      const double disc = std::max(0.0, (nd - 1.0) * (-nd * h - g * g));
      const double step = nd / (std::sqrt(disc) - g);
      if (step <= tol) return x + step;
      if (x + step < hi) {
        next = x + step;
      } else if (!probed) {
        // Laguerre from below never passes the smallest root, yet this step reaches hi (an
        // upper bound on it): the root sits at hi within rounding.  Bisection would crawl to it
        // from lo, one halving per sweep (up to 30 sweeps on rand22); a probe just below hi
        // closes the bracket in one.  Once: if the root is lower after all, bisect as before.
        next = hi - 0.5 * tol;
        probed = true;
      }
    }
    if (next <= lo || next >= hi) return 0.5 * (lo + hi);
    x = next;
  }
  return 0.5 * (lo + hi);
}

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
