// certigeo::sdp — solver result: status, iterate and an independently computed certificate.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sdp/problem.h"

namespace certigeo::sdp {

enum class Status {
  Solved,             ///< gap and residuals within Settings::tol_*
  AlmostSolved,       ///< within the reduced tolerances
  PrimalInfeasible,   ///< (P) infeasible (SDPA sense): a ray X with <A_i,X> = 0, <A0,X> > 0 certifies it
  DualInfeasible,     ///< (D) infeasible (SDPA sense): a ray y with sum y_i A_i in K, c'y < 0
  MaxIterations,
  MaxTime,
  NumericalError,     ///< factorization failure or no progress without meeting a tolerance tier
  InvalidInput,       ///< the problem or settings failed validation
};

const char* ToString(Status s);
/// Solved or AlmostSolved.
inline bool IsOptimal(Status s) { return s == Status::Solved || s == Status::AlmostSolved; }

/// Everything needed to trust a result, recomputed from (problem, y, X) alone: see
/// certificate.h.  Residuals are relative, as in SDPT3/CSDP:
///   res_primal = dist(Z(y), K) / (1 + ||A0||_F), Z(y) = sum y_i A_i - A0   (feasibility of (P))
///   res_dual   = ||A(X) - c||_2 / (1 + ||c||_2)                          (equalities of (D))
struct Certificate {
  double primal_obj = 0.0;      ///< c'y
  double dual_obj = 0.0;        ///< <A0, X>
  double gap_abs = 0.0;         ///< c'y - <A0, X>
  double gap_rel = 0.0;         ///< |gap_abs| / (1 + |c'y| + |<A0,X>|)
  double res_primal = 0.0;
  double res_dual = 0.0;
  double min_eig_X = 0.0;       ///< min over cone blocks of the smallest eigenvalue of X (SOC: x0 - |x1|)
  double min_eig_Z = 0.0;       ///< same for Z(y) = sum y_i A_i - A0 recomputed from y
  std::vector<double> block_min_eig_X;   ///< per block (Zero blocks: 0)
  std::vector<double> block_min_eig_Z;
  /// A valid lower bound on the optimal value of (P) (SDPA primal: min c'y) derived from X:
  /// X is repaired to satisfy A(X) = c exactly (least-norm correction) and, if it stays in K,
  /// the bound is <A0, X_repaired>; otherwise, with Settings::y_bound > 0, it is
  /// <A0, X> - y_bound * ||A(X) - c||_1; otherwise -infinity.
  double safe_lower_bound = 0.0;
  /// A valid upper bound on (P): c'y when Z(y) is in K (min_eig_Z >= 0; Zero blocks to
  /// round-off, 1e-12 relative), else +infinity.
  double safe_upper_bound = 0.0;
  /// For infeasibility statuses: the residual of the normalized ray (0 otherwise).
  double ray_residual = 0.0;
};

struct Timings {
  double setup_s = 0.0;
  double solve_s = 0.0;
  double schur_s = 0.0;         ///< forming the Schur complement
  double factor_s = 0.0;        ///< factorizing it
};

struct Solution {
  Status status = Status::NumericalError;
  Eigen::VectorXd y;            ///< (P) variable, or the ray for DualInfeasible
  BlockMatrix X;                ///< (D) variable, or the ray for PrimalInfeasible
  BlockMatrix Z;                ///< LMI slack
  Certificate cert;
  int iterations = 0;
  Timings time;
  std::string message;          ///< human-readable reason for the status
};

}  // namespace certigeo::sdp
