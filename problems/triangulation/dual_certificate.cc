#include "problems/triangulation/dual_certificate.h"

#include <cmath>
#include <limits>

#include <Eigen/Dense>

namespace certigeo::triangulation::internal {

namespace {

// Constraint i's block-0 matrix applied to w, and its block-1 (inequality) index or -1.
void ApplyBlock0(const sdp::SparseBlockMatrix& A, const Eigen::VectorXd& w, Eigen::VectorXd* out,
                 int* ineq) {
  out->setZero(w.size());
  *ineq = -1;
  for (const auto& part : A.parts) {
    if (part.block == 1) {
      if (!part.entries.empty()) *ineq = part.entries.front().row;
      continue;
    }
    for (const auto& e : part.entries) {
      (*out)(e.row) += e.value * w(e.col);
      if (e.row != e.col) (*out)(e.col) += e.value * w(e.row);
    }
  }
}

void AddBlock0(const sdp::SparseBlockMatrix& A, double alpha, Eigen::MatrixXd* S) {
  for (const auto& part : A.parts) {
    if (part.block != 0) continue;
    for (const auto& e : part.entries) {
      (*S)(e.row, e.col) += alpha * e.value;
      if (e.row != e.col) (*S)(e.col, e.row) += alpha * e.value;
    }
  }
}

int IneqIndex(const sdp::SparseBlockMatrix& A) {
  for (const auto& part : A.parts) {
    if (part.block == 1 && !part.entries.empty()) return part.entries.front().row;
  }
  return -1;
}

}  // namespace

MultiplierBound BoundFromMultipliers(const sdp::ConicProblem& p, const Eigen::VectorXd& y_in,
                                     double trace_bound, const Eigen::VectorXd* w) {
  MultiplierBound r;
  const int d = p.cones[0].dim;
  Eigen::VectorXd y = y_in;
  Eigen::MatrixXd S = Eigen::MatrixXd::Zero(d, d);
  AddBlock0(p.A0, -1.0, &S);  // Z(y) = sum y_i A_i - A0, A0 = -C
  for (int i = 0; i < p.num_vars(); ++i) {
    if (IneqIndex(p.A[i]) >= 0 && y(i) > 0.0) y(i) = 0.0;  // slack multiplier -y_i must be >= 0
    if (y(i) != 0.0) AddBlock0(p.A[i], y(i), &S);
  }
  if (!S.allFinite() || !y.allFinite()) return r;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S, Eigen::EigenvaluesOnly);
  if (eig.info() != Eigen::Success) return r;
  r.min_eig = eig.eigenvalues()(0);
  // Round-off of the eigenvalues (and of forming S): a few ulps of |S| per dimension.
  const double margin = 32.0 * d * std::numeric_limits<double>::epsilon() * S.norm();
  r.bound = -p.c.dot(y) + std::min(0.0, r.min_eig - margin) * trace_bound;
  if (w != nullptr) {
    Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
    AddBlock0(p.A0, -1.0, &C);
    r.kkt_residual = (S * (*w)).norm() / (1.0 + (C * (*w)).norm());
  }
  r.y = y;
  r.valid = std::isfinite(r.bound);
  return r;
}

MultiplierBound CertifyCandidate(const sdp::ConicProblem& p, const Eigen::VectorXd& w,
                                 const Eigen::VectorXd* y0, double trace_bound,
                                 int max_projection_iters) {
  const int d = p.cones[0].dim;
  const int m = p.num_vars();
  // Inequality slacks at w: <B_j, ww'> - r_j, computed as w'A_i w restricted to block 0.
  std::vector<int> cols;
  Eigen::MatrixXd G(d, m);
  Eigen::VectorXd col;
  int used = 0;
  for (int i = 0; i < m; ++i) {
    int ineq = -1;
    ApplyBlock0(p.A[i], w, &col, &ineq);
    if (ineq >= 0) {
      const double slack = w.dot(col) - p.c(i);
      if (slack > 1e-9 * (1.0 + w.squaredNorm())) continue;  // inactive: multiplier 0
    }
    G.col(used++) = col;
    cols.push_back(i);
  }
  G.conservativeResize(d, used);
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(d, d);
  AddBlock0(p.A0, -1.0, &C);
  Eigen::VectorXd y = Eigen::VectorXd::Zero(m);
  Eigen::VectorXd ysub = Eigen::VectorXd::Zero(used);
  if (y0 != nullptr) {
    for (int k = 0; k < used; ++k) ysub(k) = (*y0)(cols[k]);
  }
  // Z_0(y) w = C w + G y = 0: least-norm correction of y0.
  const Eigen::VectorXd rhs = -(C * w) - G * ysub;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(G);
  cod.setThreshold(1e-12);
  ysub += cod.solve(rhs);
  for (int k = 0; k < used; ++k) y(cols[k]) = ysub(k);
  MultiplierBound best = BoundFromMultipliers(p, y, trace_bound, &w);
  if (best.min_eig >= 0.0 || max_projection_iters <= 0) return best;

  // The multipliers are not unique: search the affine set {y : Z_0(y) w = 0} for a PSD slack
  // by alternating projections (PSD cone <-> affine set), y = y_p + N t.
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(G, Eigen::ComputeFullV);
  const int rank = static_cast<int>(svd.rank());
  const int nfree = used - rank;
  const long svec = static_cast<long>(d) * (d + 1) / 2;
  if (nfree <= 0 || svec * nfree > 1000000L) return best;
  const Eigen::MatrixXd N = svd.matrixV().rightCols(nfree);
  auto to_svec = [d](const Eigen::MatrixXd& S, Eigen::Ref<Eigen::VectorXd> v) {
    long k = 0;
    for (int c = 0; c < d; ++c) {
      for (int r = 0; r <= c; ++r) v(k++) = (r == c ? 1.0 : std::sqrt(2.0)) * S(r, c);
    }
  };
  Eigen::MatrixXd Amat(svec, used);
  Eigen::MatrixXd tmp(d, d);
  for (int k = 0; k < used; ++k) {
    tmp.setZero();
    AddBlock0(p.A[cols[k]], 1.0, &tmp);
    to_svec(tmp, Amat.col(k));
  }
  Eigen::VectorXd c0(svec);
  to_svec(C, c0);
  const Eigen::MatrixXd B = Amat * N;
  const Eigen::HouseholderQR<Eigen::MatrixXd> qr(B);
  const Eigen::VectorXd base = c0 + Amat * ysub;
  Eigen::VectorXd t = Eigen::VectorXd::Zero(nfree);
  Eigen::VectorXd target(svec);
  const Eigen::VectorXd wn = w.normalized();
  Eigen::MatrixXd S(d, d);
  for (int it = 0; it < max_projection_iters; ++it) {
    const Eigen::VectorXd zv = base + B * t;
    long k = 0;
    for (int c = 0; c < d; ++c) {
      for (int r = 0; r <= c; ++r, ++k) {
        const double v = r == c ? zv(k) : zv(k) / std::sqrt(2.0);
        S(r, c) = S(c, r) = v;
      }
    }
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
    Eigen::VectorXd lam = eig.eigenvalues();
    if (lam(0) >= 0.0 || (lam.size() > 1 && lam(1) > 0.0 && std::abs(lam(0)) < 1e-13 * lam(lam.size() - 1))) {
      break;
    }
    // Project onto the PSD matrices with w in the kernel, a little inside the cone.
    const double push = 0.05 * std::max(lam.cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < lam.size(); ++i) lam(i) = std::max(lam(i), push);
    Eigen::MatrixXd P = eig.eigenvectors() * lam.asDiagonal() * eig.eigenvectors().transpose();
    const Eigen::VectorXd Pw = P * wn;
    P -= Pw * wn.transpose() + wn * Pw.transpose() - (wn.dot(Pw)) * wn * wn.transpose();
    to_svec(P, target);
    t = qr.solve(target - base);
  }
  Eigen::VectorXd y2 = Eigen::VectorXd::Zero(m);
  const Eigen::VectorXd ysub2 = ysub + N * t;
  for (int k = 0; k < used; ++k) y2(cols[k]) = ysub2(k);
  const MultiplierBound alt = BoundFromMultipliers(p, y2, trace_bound, &w);
  return alt.valid && alt.bound > best.bound ? alt : best;
}

}  // namespace certigeo::triangulation::internal
