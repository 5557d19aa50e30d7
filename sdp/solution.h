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
  /// A lower bound on the optimal value of (P) (SDPA primal: min c'y) derived from X, valid
  /// despite rounding: X is repaired to satisfy A(X) = c to round-off (least-norm
  /// correction), shifted along the cone's identity where the eigensolver cannot prove it in K,
  /// and the bound is <A0, X'> - Y |A(X') - c|_1 less the rounding of both terms, with
  /// Y = Settings::y_bound, or 2 |y|_inf + 1 when no y_bound is given (then it is a proof only
  /// if the optimal y* is within that bound, and shifts stay below 1e-8 (1 + |X_k|_F)).
  /// Without a repair and without y_bound: -infinity.  -infinity as well after a dual ray.
  double safe_lower_bound = 0.0;
  /// An upper bound on (P): c'y' + rounding for a y' whose Z(y') is proven in K against the
  /// eigensolver's and the formation's rounding error (Zero blocks: to 1e-12 relative, which
  /// floating point cannot prove); y' is the returned y, or one of the solver's last iterates
  /// when that sits on the boundary within rounding, or after a stall the lowest-objective
  /// iterate near K of any run (possibly blended with one of the former, see
  /// upper_bound_blend) when that certifies a lower value.  Else +infinity.
  double safe_upper_bound = 0.0;
  /// The y' that proves safe_upper_bound (empty when the bound is +infinity).
  Eigen::VectorXd upper_bound_y;
  /// 0 when upper_bound_y is a point the solver visited; w in (0, 1) when it is the blend
  /// (1 - w) y_low + w y_w of the lowest-objective iterate y_low, which sits within rounding of
  /// the boundary, with another witness y_w (ComputeCertificate's lower_candidate).
  double upper_bound_blend = 0.0;
  /// For infeasibility statuses: the residual of the normalized ray (0 otherwise).
  double ray_residual = 0.0;
  /// PrimalInfeasible with Settings::y_bound = Y > 0: true when the ray X proves, despite
  /// rounding, that no y with |y|_inf <= Y has Z(y) in K (X, shifted into K along the cone's
  /// identity where the eigensolver cannot prove it inside, is certified in K and
  /// <A0, X> > Y |A(X)|_1 with every rounding charged; then 0 <= <Z(y), X> = y'A(X) - <A0, X> < 0
  /// for any such y).  A caller whose feasible set lies in that box (the problem modules) may
  /// then discard the problem as infeasible; the ray residual alone is a tolerance, not a proof.
  bool infeasibility_proven = false;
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
  int iterations = 0;           ///< interior-point iterations, over all runs
  int restarts = 0;             ///< runs restarted with a more conservative strategy (docs/sdp.md)
  /// The point comes from the 113-bit re-solve run after a numerical_error (its certificate is
  /// still computed and checked in double, like every other).
  bool extended_precision = false;
  Timings time;
  std::string message;          ///< human-readable reason for the status
};

}  // namespace certigeo::sdp
