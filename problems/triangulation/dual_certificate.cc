#include "problems/triangulation/dual_certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Dense>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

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

// The multipliers are not unique: the solutions of Z_0(y) w = 0 form an affine set y_p + ker G.
// Alternating projections between that set (as matrices Z_0(y), Frobenius metric) and the PSD
// matrices with w in their kernel look for a PSD slack, i.e. a bound equal to the candidate's
// cost.  The Frobenius projection onto the affine set only needs the Gram matrix
// Q_ij = <A_i, A_j> of the constraint matrices, which is sparse (the relaxations' constraints
// touch few common entries), and the d x d system G Q^-1 G'; both are factored once, so an
// iteration costs one d x d eigendecomposition plus sparse solves.
MultiplierBound ProjectToPsdMultipliers(const sdp::ConicProblem& p, const Eigen::VectorXd& w,
                                        const std::vector<int>& cols, const Eigen::MatrixXd& G,
                                        const Eigen::MatrixXd& C, const Eigen::VectorXd& y_start,
                                        double trace_bound, int max_iters, double target_bound) {
  const int d = p.cones[0].dim;
  const int used = static_cast<int>(cols.size());
  MultiplierBound none;
  if (used == 0) return none;
  // Constraint matrices as columns of a (d*d) x used sparse matrix over the upper triangle,
  // off-diagonal entries scaled by sqrt(2) so that column dot products are <A_i, A_j>.
  std::vector<Eigen::Triplet<double>> trip;
  for (int k = 0; k < used; ++k) {
    for (const auto& part : p.A[cols[k]].parts) {
      if (part.block != 0) continue;
      for (const auto& e : part.entries) {
        const int r = std::min(e.row, e.col), c = std::max(e.row, e.col);
        trip.emplace_back(r + c * d, k, (r == c ? 1.0 : std::sqrt(2.0)) * e.value);
      }
    }
  }
  Eigen::SparseMatrix<double> A(static_cast<Eigen::Index>(d) * d, used);
  A.setFromTriplets(trip.begin(), trip.end());
  Eigen::SparseMatrix<double> Q = (A.transpose() * A).pruned();
  double qmax = 0.0;
  for (int k = 0; k < used; ++k) qmax = std::max(qmax, Q.coeff(k, k));
  if (!(qmax > 0.0)) return none;
  for (int k = 0; k < used; ++k) Q.coeffRef(k, k) += 1e-12 * qmax;  // dependent constraints
  const Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> qfac(Q);
  if (qfac.info() != Eigen::Success) return none;
  const Eigen::MatrixXd QiGt = qfac.solve(Eigen::MatrixXd(G.transpose()));
  const Eigen::MatrixXd K = G * QiGt;
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> kfac(K);
  const Eigen::VectorXd g = -(C * w);  // G y = g  <=>  Z_0(y) w = 0
  auto to_svec = [&](const Eigen::MatrixXd& S) {
    Eigen::VectorXd v(static_cast<Eigen::Index>(d) * d);
    v.setZero();
    for (int c = 0; c < d; ++c) {
      for (int r = 0; r <= c; ++r) v(r + c * d) = (r == c ? 1.0 : std::sqrt(2.0)) * S(r, c);
    }
    return v;
  };
  // Basis of the orthogonal complement of w: the PSD face is {V S V' : S >= 0}.
  const Eigen::VectorXd wn = w.normalized();
  Eigen::HouseholderQR<Eigen::MatrixXd> hqr(wn);
  const Eigen::MatrixXd V = (hqr.householderQ() * Eigen::MatrixXd::Identity(d, d)).rightCols(d - 1);
  // Onto the affine set: min |C + A(y) - P|_F^2 subject to G y = g, for b = A'(P - C).
  auto project_affine = [&](const Eigen::VectorXd& b) -> Eigen::VectorXd {
    const Eigen::VectorXd Qib = qfac.solve(b);
    const Eigen::VectorXd mult = kfac.solve(G * Qib - g);
    return Qib - QiGt * mult;
  };
  // Start: the solution closest to the given multipliers in the matrix metric.
  Eigen::VectorXd ysub = project_affine(A.transpose() * (A * y_start));
  Eigen::MatrixXd Z(d, d);
  MultiplierBound best;
  for (int it = 0; it < max_iters; ++it) {
    Z = C;
    for (int k = 0; k < used; ++k) {
      if (ysub(k) != 0.0) AddBlock0(p.A[cols[k]], ysub(k), &Z);
    }
    const Eigen::MatrixXd S = V.transpose() * Z * V;
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(S);
    if (eig.info() != Eigen::Success) break;
    Eigen::VectorXd lam = eig.eigenvalues();
    if (it == 0 || it % 5 == 4 || lam(0) >= 0.0) {
      Eigen::VectorXd y = Eigen::VectorXd::Zero(p.num_vars());
      for (int k = 0; k < used; ++k) y(cols[k]) = ysub(k);
      const MultiplierBound mb = BoundFromMultipliers(p, y, trace_bound, &w);
      if (mb.valid && (!best.valid || mb.bound > best.bound)) best = mb;
      if (best.valid && (best.min_eig >= 0.0 || best.bound >= target_bound)) break;
    }
    // Onto the face, a little inside the cone so that the iterates can end strictly feasible.
    // (0.05 of the spectral radius: 0.01 needs ~3x the iterations, 0.2 overshoots and stalls.)
    const double push = 0.05 * std::max(lam.cwiseAbs().maxCoeff(), 1e-12);
    for (int i = 0; i < lam.size(); ++i) lam(i) = std::max(lam(i), push);
    const Eigen::MatrixXd U = V * eig.eigenvectors();
    const Eigen::MatrixXd P = U * lam.asDiagonal() * U.transpose();
    ysub = project_affine(A.transpose() * to_svec(P - C));
    if (!ysub.allFinite()) break;
  }
  return best;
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
                                 int max_projection_iters, double target_bound) {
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
  if (max_projection_iters > 0) {
    return ProjectToPsdMultipliers(p, w, cols, G, C, ysub, trace_bound, max_projection_iters,
                                   target_bound);
  }
  // Z_0(y) w = C w + G y = 0: least-norm correction of y0.
  const Eigen::VectorXd rhs = -(C * w) - G * ysub;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(G);
  cod.setThreshold(1e-12);
  ysub += cod.solve(rhs);
  for (int k = 0; k < used; ++k) y(cols[k]) = ysub(k);
  return BoundFromMultipliers(p, y, trace_bound, &w);
}

}  // namespace certigeo::triangulation::internal
