// Certificates recomputed from the problem data and the returned (y, X): nothing from the
// iteration loop is reused, so a bug there cannot certify itself.
#include "sdp/certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "sdp/svec.h"

namespace certigeo::sdp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
// Multiple of n eps |X|_F accepted below zero for the smallest eigenvalue of a block of X.
constexpr double kEigRoundoffFactor = 16.0;

BlockMatrix ZFromY(const ConicProblem& p, const Eigen::VectorXd& y) {
  BlockMatrix Z = BlockMatrix::Zeros(p.cones);
  AddTo(p.cones, p.A0, -1.0, &Z);
  for (int i = 0; i < p.num_vars(); ++i) AddTo(p.cones, p.A[i], y[i], &Z);
  return Z;
}

Eigen::VectorXd Forward(const ConicProblem& p, const BlockMatrix& X) {
  Eigen::VectorXd out(p.num_vars());
  for (int i = 0; i < p.num_vars(); ++i) out[i] = Inner(p.cones, p.A[i], X);
  return out;
}

// Smallest "eigenvalue" of one block in its cone (negative = outside), and the Frobenius
// distance to the cone.  Zero blocks: for Z the cone is {0}, for X (free) they are ignored.
void BlockCone(const Cone& cone, const Eigen::MatrixXd& B, bool is_x, double* min_eig,
               double* dist) {
  switch (cone.kind) {
    case ConeKind::PSD: {
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(B, Eigen::EigenvaluesOnly);
      const Eigen::VectorXd ev = es.eigenvalues();
      *min_eig = ev.size() ? ev.minCoeff() : 0.0;
      *dist = ev.cwiseMin(0.0).norm();
      break;
    }
    case ConeKind::Nonnegative:
      *min_eig = B.col(0).minCoeff();
      *dist = B.col(0).cwiseMin(0.0).norm();
      break;
    case ConeKind::SecondOrder: {
      const double x0 = B(0, 0);
      const double nx = B.col(0).tail(cone.dim - 1).norm();
      *min_eig = x0 - nx;
      // Projection onto the second-order cone.
      if (nx <= x0) {
        *dist = 0.0;
      } else if (nx <= -x0) {
        *dist = B.col(0).norm();
      } else {
        const double a = 0.5 * (x0 + nx);
        *dist = std::sqrt((x0 - a) * (x0 - a) + (nx - a) * (nx - a));
      }
      break;
    }
    case ConeKind::Zero:
      *min_eig = is_x ? 0.0 : -B.col(0).cwiseAbs().maxCoeff();
      *dist = is_x ? 0.0 : B.col(0).norm();
      break;
  }
}

// Least-Frobenius-norm correction dX = sum_i w_i A_i with A(X + dX) = c; false if the Gram
// system is singular (dependent constraints) or the correction misses.
bool RepairEqualities(const ConicProblem& p, const BlockMatrix& X, const Eigen::VectorXd& r,
                      BlockMatrix* repaired) {
  const int m = p.num_vars();
  const Eigen::SparseMatrix<double> S = internal::SvecConstraintRows(p);
  Eigen::SparseMatrix<double> gram = S * S.transpose();
  Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(gram);
  if (ldlt.info() != Eigen::Success) return false;
  const Eigen::VectorXd w = ldlt.solve(-r);
  if (!w.allFinite()) return false;
  *repaired = X;
  for (int i = 0; i < m; ++i) AddTo(p.cones, p.A[i], w[i], repaired);
  return true;
}

bool InCone(const ConicProblem& p, const BlockMatrix& X) {
  for (size_t k = 0; k < p.cones.size(); ++k) {
    double me = 0.0, dist = 0.0;
    BlockCone(p.cones[k], X.blocks[k], /*is_x=*/true, &me, &dist);
    if (me < 0.0) return false;
  }
  return true;
}

}  // namespace

Certificate ComputeCertificate(const ConicProblem& p, const Eigen::VectorXd& y,
                               const BlockMatrix& X, double y_bound) {
  Certificate cert;
  const BlockMatrix Z = ZFromY(p, y);
  cert.primal_obj = p.c.dot(y);
  cert.dual_obj = Inner(p.cones, p.A0, X);
  cert.gap_abs = cert.primal_obj - cert.dual_obj;
  cert.gap_rel = std::abs(cert.gap_abs) / (1.0 + std::abs(cert.primal_obj) + std::abs(cert.dual_obj));
  double a0_sq = 0.0;
  for (const auto& part : p.A0.parts) {
    for (const auto& e : part.entries) {
      a0_sq += (p.cones[part.block].kind == ConeKind::PSD && e.row != e.col ? 2.0 : 1.0) * e.value *
               e.value;
    }
  }
  const double a0_norm = std::sqrt(a0_sq);
  const Eigen::VectorXd r = Forward(p, X) - p.c;
  cert.res_dual = r.norm() / (1.0 + p.c.norm());

  double dist_sq = 0.0;
  double zero_violation = 0.0;
  cert.min_eig_X = kInf;
  cert.min_eig_Z = kInf;
  for (size_t k = 0; k < p.cones.size(); ++k) {
    double ex = 0.0, ez = 0.0, dx = 0.0, dz = 0.0;
    BlockCone(p.cones[k], X.blocks[k], true, &ex, &dx);
    BlockCone(p.cones[k], Z.blocks[k], false, &ez, &dz);
    cert.block_min_eig_X.push_back(ex);
    cert.block_min_eig_Z.push_back(ez);
    dist_sq += dz * dz;
    if (p.cones[k].kind == ConeKind::Zero) {
      zero_violation = std::max(zero_violation, -ez);
      continue;  // equality blocks have no eigenvalues to report
    }
    cert.min_eig_X = std::min(cert.min_eig_X, ex);
    cert.min_eig_Z = std::min(cert.min_eig_Z, ez);
  }
  if (cert.min_eig_X == kInf) cert.min_eig_X = 0.0;
  if (cert.min_eig_Z == kInf) cert.min_eig_Z = 0.0;
  cert.res_primal = std::sqrt(dist_sq) / (1.0 + a0_norm);

  cert.safe_upper_bound =
      cert.min_eig_Z >= 0.0 && zero_violation <= 1e-12 * (1.0 + a0_norm) ? cert.primal_obj : kInf;

  cert.safe_lower_bound = -kInf;
  BlockMatrix repaired;
  if (RepairEqualities(p, X, r, &repaired) && InCone(p, repaired)) {
    const double miss = (Forward(p, repaired) - p.c).norm();
    if (miss <= 1e-11 * (1.0 + p.c.norm())) cert.safe_lower_bound = Inner(p.cones, p.A0, repaired);
  }
  if (cert.safe_lower_bound == -kInf && y_bound > 0.0 && InCone(p, X)) {
    cert.safe_lower_bound = cert.dual_obj - y_bound * r.lpNorm<1>();
  }
  return cert;
}

double RayResidual(const ConicProblem& p, const Solution& sol) {
  if (sol.status == Status::PrimalInfeasible) {
    if (!InCone(p, sol.X)) return kInf;
    const double obj = Inner(p.cones, p.A0, sol.X);
    if (!(obj > 0.0)) return kInf;
    return Forward(p, sol.X).norm() / obj;
  }
  if (sol.status == Status::DualInfeasible) {
    const double obj = p.c.dot(sol.y);
    if (!(obj < 0.0)) return kInf;
    BlockMatrix AY = BlockMatrix::Zeros(p.cones);
    for (int i = 0; i < p.num_vars(); ++i) AddTo(p.cones, p.A[i], sol.y[i], &AY);
    double sq = 0.0;
    for (size_t k = 0; k < p.cones.size(); ++k) {
      double me = 0.0, dist = 0.0;
      BlockCone(p.cones[k], AY.blocks[k], false, &me, &dist);
      sq += dist * dist;
    }
    return std::sqrt(sq) / (-obj);
  }
  return kInf;
}

bool VerifyCertificate(const ConicProblem& p, const Solution& sol, const Settings& settings,
                       std::string* why) {
  std::string local;
  if (!why) why = &local;
  const double slack = 1.01;  // round-off between the loop's measures and these
  if (sol.status == Status::PrimalInfeasible || sol.status == Status::DualInfeasible) {
    const double res = RayResidual(p, sol);
    if (!(res <= settings.tol_infeas * slack)) {
      *why = "infeasibility ray residual " + std::to_string(res) + " exceeds tolerance";
      return false;
    }
    return true;
  }
  if (!IsOptimal(sol.status)) {
    *why = std::string("status ") + ToString(sol.status) + " claims nothing to verify";
    return false;
  }
  const Certificate c = ComputeCertificate(p, sol.y, sol.X, settings.y_bound);
  const bool solved = sol.status == Status::Solved;
  const double tg = solved ? settings.tol_gap_rel : settings.reduced_tol_gap_rel;
  const double tf = solved ? settings.tol_feas : settings.reduced_tol_feas;
  if (!(c.gap_rel <= tg * slack)) {
    *why = "relative gap " + std::to_string(c.gap_rel) + " exceeds tolerance";
    return false;
  }
  if (!(c.res_primal <= tf * slack) || !(c.res_dual <= tf * slack)) {
    *why = "residuals (" + std::to_string(c.res_primal) + ", " + std::to_string(c.res_dual) +
           ") exceed tolerance";
    return false;
  }
  // A computed eigenvalue is exact for some X + E with |E| <= c n eps |X| (backward stability
  // of the symmetric eigensolver), so a smallest eigenvalue within that distance of zero is no
  // evidence that X left its cone; anything below is.  (At a rank-deficient optimum the
  // smallest eigenvalues of X are zero, and their computed values fall on either side.)
  // For a second-order cone x0 - |x1| has an error of a few eps |x|; Nonnegative entries are
  // exact.
  for (size_t k = 0; k < p.cones.size(); ++k) {
    const ConeKind kind = p.cones[k].kind;
    if (kind == ConeKind::Zero) continue;
    const double eps = std::numeric_limits<double>::epsilon();
    const double allowed =
        kind == ConeKind::PSD          ? kEigRoundoffFactor * p.cones[k].dim * eps * sol.X.blocks[k].norm()
        : kind == ConeKind::SecondOrder ? 4.0 * eps * sol.X.blocks[k].norm()
                                        : 0.0;
    if (!(c.block_min_eig_X[k] >= -allowed)) {
      *why = "X is outside its cone (block " + std::to_string(k) + " min eigenvalue " +
             std::to_string(c.block_min_eig_X[k]) + ")";
      return false;
    }
  }
  if (c.safe_lower_bound > c.primal_obj + tg * (1.0 + std::abs(c.primal_obj))) {
    *why = "safe lower bound exceeds the primal objective";
    return false;
  }
  return true;
}

}  // namespace certigeo::sdp
