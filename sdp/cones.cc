#include "sdp/cones.h"

#include <algorithm>
#include <cmath>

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

void SocWinvSquared(const SocScaling& s, Eigen::MatrixXd* out) {
  const Eigen::Index n = s.w.size();
  // W^-1 = (1/eta)(2 u u' - J) with u = J w; its square is (1/eta^2)(4 u u' (u'u) - 2 (u u'J +
  // J u u') + I).  Formed directly; n is small for the cones this solver sees.
  Eigen::VectorXd u = -s.w;
  u[0] = s.w[0];
  Eigen::MatrixXd& W = *out;
  W.resize(n, n);
  const double uu = u.squaredNorm();
  Eigen::VectorXd ju = u;  // J u
  ju.tail(n - 1) *= -1.0;
  W.noalias() = (4.0 * uu) * (u * u.transpose());
  W.noalias() -= 2.0 * (u * ju.transpose() + ju * u.transpose());
  W.diagonal().array() += 1.0;
  W /= s.eta * s.eta;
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

}  // namespace certigeo::sdp::internal
