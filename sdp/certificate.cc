// Certificates recomputed from the problem data and the returned (y, X): nothing from the
// iteration loop is reused, so a bug there cannot certify itself.
#include "sdp/certificate.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SparseCholesky>
#include <Eigen/SparseCore>

#include "sdp/dense_la.h"
#include "sdp/svec.h"

namespace certigeo::sdp {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kEps = std::numeric_limits<double>::epsilon();
// Multiple of n eps |X|_F accepted below zero for the smallest eigenvalue of a block of X.
constexpr double kEigRoundoffFactor = 16.0;
// PSD blocks from this order take their eigenvalues from LAPACK's dsyev.
constexpr int kLapackCertificateDim = 100;
// PSD blocks from this order (below kLapackCertificateDim) find lambda_min by bisection first.
constexpr int kBisectionCertificateMinDim = 20;

// The eigensolver's error on a PSD block B: kEigRoundoffFactor n eps ||B||_F.
double PsdEigRoundoff(const Cone& cone, const Eigen::MatrixXd& B) {
  return kEigRoundoffFactor * cone.dim * kEps * B.norm();
}
// Without Settings::y_bound, the largest shift of a block of X into K, relative to
// 1 + ||X_k||_F, that the lower bound accepts.
constexpr double kShiftWithoutYBound = 1e-8;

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
      // Mid-sized blocks: lambda_min alone, by bisection; the other eigenvalues only matter
      // (for the distance to the cone) when it is negative.  At a rank-deficient optimum the
      // tridiagonal QR below spends most of its time resolving the cluster of eigenvalues near
      // zero (rand22: 13-15 us per 22 x 22 block, against ~7).
      if (B.rows() >= kBisectionCertificateMinDim && B.rows() < kLapackCertificateDim) {
        const double lmin = internal::SmallestSymmetricEigenvalue(B);
        if (lmin >= 0.0) {
          *min_eig = lmin;
          *dist = 0.0;
          break;
        }
      }
      // LAPACK for large blocks (on mcp500 Eigen's unblocked tridiagonalization was 12% of the
      // solve); Eigen below, and if LAPACK fails.  The same algorithm and backward error.
      Eigen::VectorXd ev;
      if (B.rows() < kLapackCertificateDim || !internal::SymmetricEigenvalues(B, &ev)) {
        ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(B, Eigen::EigenvaluesOnly)
                 .eigenvalues();
      }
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

// Rounding-error bounds.  A sum of t products computed in floating point is within
// gamma(t) = t eps / (1 - t eps) of the exact sum, relative to the sum of the absolute values of
// its terms (Higham, Accuracy and Stability of Numerical Algorithms, 3.1).
double Gamma(double t) {
  const double te = t * kEps;
  return te / (1.0 - te);
}

// Z(y) = sum y_i A_i - A0 as it is computed (LmiSlack), and what rounding can hide in it: per
// block the entrywise |A0| + sum |y_i| |A_i| and the number of terms an entry may sum.
struct ZWithError {
  BlockMatrix Z, abs;
  std::vector<double> terms;
};

ZWithError ZFromYWithError(const ConicProblem& p, const Eigen::VectorXd& y) {
  ZWithError out;
  out.Z = LmiSlack(p, y);
  out.abs = BlockMatrix::Zeros(p.cones);
  out.terms.assign(p.cones.size(), 1.0);  // the A0 term
  auto add_abs = [&](const SparseBlockMatrix& S, double w) {
    for (const auto& part : S.parts) {
      Eigen::MatrixXd& B = out.abs.blocks[part.block];
      out.terms[part.block] += 1.0;
      const bool psd = p.cones[part.block].kind == ConeKind::PSD;
      for (const auto& e : part.entries) {
        const double v = std::abs(w * e.value);
        if (psd) {
          B(e.row, e.col) += v;
          if (e.row != e.col) B(e.col, e.row) += v;
        } else {
          B(e.row, 0) += v;
        }
      }
    }
  };
  add_abs(p.A0, 1.0);
  for (int i = 0; i < p.num_vars(); ++i) add_abs(p.A[i], y[i]);
  return out;
}

// A lower bound, valid despite rounding, on the cone "eigenvalue" (PSD: lambda_min; SOC:
// x0 - |x1|; Nonnegative: min entry) of the exact matrix that `computed` approximates with
// entrywise error at most `err_abs` (nullptr: `computed` is the matrix itself).
// `computed_eig` is the value BlockCone returned for `computed`.
double CertifiedConeEig(const Cone& cone, const Eigen::MatrixXd& computed, double computed_eig,
                        const Eigen::MatrixXd* err_abs) {
  const double err = err_abs ? err_abs->norm() : 0.0;  // Frobenius >= spectral
  switch (cone.kind) {
    case ConeKind::PSD:
      // Backward error of the eigensolver (the margin VerifyCertificate allows) plus Weyl.
      return computed_eig - PsdEigRoundoff(cone, computed) - err;
    case ConeKind::SecondOrder:
      // x0 - |x1| moves by at most |err0| + |err1| <= sqrt(2) |err|; the norm is computed
      // with relative error (n + 2) eps.
      return computed_eig - std::sqrt(2.0) * err - (cone.dim + 2.0) * kEps * computed.norm();
    case ConeKind::Nonnegative: {
      if (!err_abs) return computed_eig;
      return (computed.col(0) - err_abs->col(0)).minCoeff();
    }
    case ConeKind::Zero: return 0.0;  // handled by the caller
  }
  return -kInf;
}

// Upper bound on the rounding error of Inner(cones, S, D): gamma(terms) sum |s| |d|.
double InnerErrorBound(const std::vector<Cone>& cones, const SparseBlockMatrix& S,
                       const BlockMatrix& D) {
  double abs_sum = 0.0, terms = 0.0;
  for (const auto& part : S.parts) {
    const bool psd = cones[part.block].kind == ConeKind::PSD;
    for (const auto& e : part.entries) {
      const double mult = psd && e.row != e.col ? 2.0 : 1.0;
      abs_sum += mult * std::abs(e.value * D.blocks[part.block](e.row, psd ? e.col : 0));
      terms += 1.0;
    }
  }
  return Gamma(terms + 1.0) * abs_sum;
}

// True when every cone block of the stored X is in its cone despite the eigensolver's
// round-off (Zero blocks of X are free).
bool CertifiedInCone(const ConicProblem& p, const BlockMatrix& X) {
  for (size_t k = 0; k < p.cones.size(); ++k) {
    if (p.cones[k].kind == ConeKind::Zero) continue;
    double me = 0.0, dist = 0.0;
    BlockCone(p.cones[k], X.blocks[k], /*is_x=*/true, &me, &dist);
    if (!(CertifiedConeEig(p.cones[k], X.blocks[k], me, nullptr) >= 0.0)) return false;
  }
  return true;
}

// Moves every cone block of X into its cone by enough to clear CertifiedInCone: PSD and SOC
// blocks along the cone's identity (I, or e0), Nonnegative entries to zero or above.  A block
// already certified is unchanged (one eigensolve); a shifted block is checked again.  A block
// that needs a shift above max_shift_rel (1 + |X_k|_F) fails.  Returns whether X is then
// proven in K.  The caller charges the equality miss the shift adds.
bool ShiftIntoCone(const ConicProblem& p, BlockMatrix* X, double max_shift_rel) {
  for (size_t k = 0; k < p.cones.size(); ++k) {
    const Cone& cone = p.cones[k];
    if (cone.kind == ConeKind::Zero) continue;
    Eigen::MatrixXd& B = X->blocks[k];
    double me = 0.0, dist = 0.0;
    BlockCone(cone, B, /*is_x=*/true, &me, &dist);
    const double cert = CertifiedConeEig(cone, B, me, nullptr);
    if (cert >= 0.0) continue;
    if (!std::isfinite(cert)) return false;
    const double noise = cone.kind == ConeKind::Nonnegative ? 4.0 * kEps * B.norm() : me - cert;
    // Twice the deficiency, plus the noise again and the round-off of the shift itself.
    const double t = -2.0 * cert + noise + 4.0 * kEps * (B.norm() + 1.0);
    if (!(t <= max_shift_rel * (1.0 + B.norm()))) return false;
    switch (cone.kind) {
      case ConeKind::PSD: B.diagonal().array() += t; break;
      case ConeKind::SecondOrder: B(0, 0) += t; break;
      case ConeKind::Nonnegative: B.col(0) = B.col(0).cwiseMax(0.0); break;
      case ConeKind::Zero: break;
    }
    BlockCone(cone, B, /*is_x=*/true, &me, &dist);
    if (!(CertifiedConeEig(cone, B, me, nullptr) >= 0.0)) return false;
  }
  return true;
}

// sum over the rows of the rounding bound of the computed (A(X) - c)_i: what rounding can hide
// in the computed ||A(X) - c||_1 (with_c = false: in ||A(X)||_1, for a ray).
double ForwardErrorBound(const ConicProblem& p, const BlockMatrix& X, bool with_c = true) {
  double worst = 0.0;
  for (int i = 0; i < p.num_vars(); ++i) {
    const double e = InnerErrorBound(p.cones, p.A[i], X) + (with_c ? kEps * std::abs(p.c[i]) : 0.0);
    worst += e;  // l1 norm of the per-row bounds
  }
  return worst;
}

// c'y plus its rounding into *bound when Z(y) is proven in K (see ComputeCertificate);
// `eigs` are BlockCone's values for the blocks of ze.Z.
bool CertifiedUpperBound(const ConicProblem& p, const Eigen::VectorXd& y, const ZWithError& ze,
                         const std::vector<double>& eigs, double a0_norm, double* bound) {
  if (!y.allFinite()) return false;
  for (size_t k = 0; k < p.cones.size(); ++k) {
    if (p.cones[k].kind == ConeKind::Zero) {
      if (!(-eigs[k] <= 1e-12 * (1.0 + a0_norm))) return false;
      continue;
    }
    const Eigen::MatrixXd err = Gamma(ze.terms[k]) * ze.abs.blocks[k];
    if (!(CertifiedConeEig(p.cones[k], ze.Z.blocks[k], eigs[k], &err) >= 0.0)) return false;
  }
  // One ulp up for the rounding of the sum itself.
  *bound = std::nextafter(
      p.c.dot(y) + Gamma(p.num_vars() + 2.0) * p.c.cwiseAbs().dot(y.cwiseAbs()), kInf);
  return true;
}

// The same for a point whose Z is not formed yet.
bool CertifiedUpperBound(const ConicProblem& p, const Eigen::VectorXd& y, double a0_norm,
                         double* bound) {
  if (!y.allFinite()) return false;
  const ZWithError ze = ZFromYWithError(p, y);
  std::vector<double> eigs(p.cones.size(), 0.0);
  for (size_t k = 0; k < p.cones.size(); ++k) {
    double dist = 0.0;
    BlockCone(p.cones[k], ze.Z.blocks[k], /*is_x=*/false, &eigs[k], &dist);
  }
  return CertifiedUpperBound(p, y, ze, eigs, a0_norm, bound);
}

// Least-Frobenius-norm correction dX = sum_i w_i A_i with A(X + dX) = c; false if the Gram
// system is singular (dependent constraints) or the correction misses.
bool RepairEqualities(const ConicProblem& p, const BlockMatrix& X, const Eigen::VectorXd& r,
                      BlockMatrix* repaired) {
  const int m = p.num_vars();
  Eigen::VectorXd w;
  // Few constraints: a dense LDL' of the Gram matrix, which costs less than the sparse
  // factorization's ordering alone (rand22, 43 constraints: ~3 of its ~30 us of certificate).
  constexpr int kDenseRepairMaxVars = 100;
  if (m <= kDenseRepairMaxVars || internal::GramIsDense(p)) {
    const Eigen::LDLT<Eigen::MatrixXd> ldlt(internal::GramMatrix(p));
    if (ldlt.info() != Eigen::Success || !ldlt.isPositive()) return false;
    w = ldlt.solve(-r);
  } else {
    const Eigen::SparseMatrix<double> S = internal::SvecConstraintRows(p);
    Eigen::SparseMatrix<double> gram = S * S.transpose();
    Eigen::SimplicialLDLT<Eigen::SparseMatrix<double>> ldlt(gram);
    if (ldlt.info() != Eigen::Success) return false;
    w = ldlt.solve(-r);
  }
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
                               const BlockMatrix& X, double y_bound,
                               const std::vector<Eigen::VectorXd>* upper_candidates,
                               const Eigen::VectorXd* lower_candidate) {
  Certificate cert;
  const ZWithError ze = ZFromYWithError(p, y);
  const BlockMatrix& Z = ze.Z;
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
      continue;  // equality blocks have no eigenvalues to report
    }
    cert.min_eig_X = std::min(cert.min_eig_X, ex);
    cert.min_eig_Z = std::min(cert.min_eig_Z, ez);
  }
  if (cert.min_eig_X == kInf) cert.min_eig_X = 0.0;
  if (cert.min_eig_Z == kInf) cert.min_eig_Z = 0.0;
  cert.res_primal = std::sqrt(dist_sq) / (1.0 + a0_norm);

  // Safe bounds hold for the exact data and the stored (y, X), whatever the rounding in
  // evaluating them: each test and objective carries its floating-point error bound.
  //
  // Upper bound: c'y is >= the optimum when Z(y) is in K.  Z(y) is known only as computed, so
  // every block must clear its eigensolver and formation error.  Zero blocks (Z = 0 exactly)
  // cannot be verified in floating point; they are accepted within 1e-12 (1 + |A0|).
  cert.safe_upper_bound = kInf;
  if (CertifiedUpperBound(p, y, ze, cert.block_min_eig_Z, a0_norm, &cert.safe_upper_bound)) {
    cert.upper_bound_y = y;
  } else if (upper_candidates) {
    for (const Eigen::VectorXd& yc : *upper_candidates) {
      if (yc.size() != y.size() || yc == y) continue;
      if (CertifiedUpperBound(p, yc, a0_norm, &cert.safe_upper_bound)) {
        cert.upper_bound_y = yc;
        break;
      }
    }
  }
  if (lower_candidate && lower_candidate->size() == y.size()) {
    // Z is affine in y: blending the candidate with a certified witness y_w moves Z towards
    // Z(y_w), which clears the test, at a cost in c'y linear in the weight.  The candidate of a
    // stalled solve often sits within rounding of the boundary (SDPLIB hinf15: smallest
    // eigenvalue 3.8e-9 against a formation error of 8.5e-9), where a small weight suffices.
    const bool has_witness = cert.upper_bound_y.size() == y.size();
    for (const double w : {0.0, 0.01, 0.03, 0.1, 0.3}) {
      if (w > 0.0 && !has_witness) break;
      const Eigen::VectorXd yc = w == 0.0 ? *lower_candidate
                                          : ((1.0 - w) * *lower_candidate +
                                             w * cert.upper_bound_y).eval();
      if (!(p.c.dot(yc) < cert.safe_upper_bound)) break;  // c'y rises with w
      double bound = kInf;
      if (CertifiedUpperBound(p, yc, a0_norm, &bound)) {
        if (bound < cert.safe_upper_bound) {
          cert.safe_upper_bound = bound;
          cert.upper_bound_y = yc;
          cert.upper_bound_blend = w;
        }
        break;
      }
    }
  }

  // Lower bound: for X in K and any optimal y*, c'y* = <A0, X> + <Z(y*), X> - y*'(A(X) - c)
  // >= <A0, X> - |y*|_inf |A(X) - c|_1.  |y*|_inf is Settings::y_bound when given; otherwise
  // 2 |y|_inf + 1 stands in for it (not a proof for problems whose dual optimum is far from
  // the returned y; pass y_bound for one).  X is first repaired so that A(X) = c to round-off.
  const double y_scale = y_bound > 0.0 ? y_bound : 2.0 * y.lpNorm<Eigen::Infinity>() + 1.0;
  auto miss_l1 = [&](const BlockMatrix& Xc) {
    return (Forward(p, Xc) - p.c).lpNorm<1>() + ForwardErrorBound(p, Xc);
  };
  // <A0, X> - y_scale |A(X) - c|_1 with every rounding charged: the inner product's by
  // InnerErrorBound, the product and the difference by a relative 8 eps and one ulp down.
  auto lower_bound = [&](const BlockMatrix& Xc) {
    const double obj = Inner(p.cones, p.A0, Xc) - InnerErrorBound(p.cones, p.A0, Xc);
    const double charge = y_scale * miss_l1(Xc) * (1.0 + 8.0 * kEps);
    return std::nextafter(obj - charge - 8.0 * kEps * std::abs(obj), -kInf);
  };
  cert.safe_lower_bound = -kInf;
  if (!std::isfinite(y_scale)) return cert;
  BlockMatrix repaired;
  if (RepairEqualities(p, X, r, &repaired) &&
      (Forward(p, repaired) - p.c).norm() <= 1e-11 * (1.0 + p.c.norm())) {
    // A repaired X at the boundary of K (rank-deficient optima, e.g. a tight relaxation) can
    // fail the certified cone test by round-off; a shift along the cone's identity fixes that
    // at the price of an equality miss of the same order (t |A(I)|), charged at y_scale like
    // the rest of the miss.  Without y_bound, y_scale is a stand-in, so only shifts within the
    // solver's own feasibility scale are taken, kShiftWithoutYBound (1 + |X_k|): an early
    // stop's X may be far outside K, and a large miss charged at a guess proves nothing.
    const double max_shift = y_bound > 0.0 ? kInf : kShiftWithoutYBound;
    if (ShiftIntoCone(p, &repaired, max_shift)) {
      cert.safe_lower_bound = lower_bound(repaired);
    }
  }
  if (cert.safe_lower_bound == -kInf && y_bound > 0.0 && CertifiedInCone(p, X)) {
    cert.safe_lower_bound = lower_bound(X);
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

bool ProvesPrimalInfeasibleInBox(const ConicProblem& p, const BlockMatrix& X_ray, double y_bound) {
  if (!(y_bound > 0.0) || !std::isfinite(y_bound)) return false;
  // A ray on the boundary of K (rank-deficient) may fail the certified cone test by round-off:
  // shift it along the cone's identity as the lower bound does; the miss the shift adds to
  // A(X) is charged below like the rest.
  BlockMatrix X = X_ray;
  if (!ShiftIntoCone(p, &X, kInf)) return false;
  // For Z(y) in K and X in K: 0 <= <Z(y), X> = y'A(X) - <A0, X> <= y_bound |A(X)|_1 - <A0, X>.
  // So <A0, X> > y_bound |A(X)|_1 leaves no such y.  Rounding: the inner products by
  // InnerErrorBound, the product and the difference by a relative 8 eps.
  const double obj = Inner(p.cones, p.A0, X) - InnerErrorBound(p.cones, p.A0, X);
  const double miss = Forward(p, X).lpNorm<1>() + ForwardErrorBound(p, X, /*with_c=*/false);
  const double margin = obj - y_bound * miss * (1.0 + 8.0 * kEps) - 8.0 * kEps * std::abs(obj);
  return std::isfinite(margin) && margin > 0.0;
}

bool MayDiscardAsInfeasible(const Solution& sol, const Settings& settings) {
  if (sol.status != Status::PrimalInfeasible) return false;
  if (settings.y_bound > 0.0) return sol.cert.infeasibility_proven;
  return std::isfinite(sol.cert.ray_residual);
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
    const double allowed =
        kind == ConeKind::PSD          ? PsdEigRoundoff(p.cones[k], sol.X.blocks[k])
        : kind == ConeKind::SecondOrder ? 4.0 * kEps * sol.X.blocks[k].norm()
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
