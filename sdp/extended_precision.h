// certigeo::sdp (internal) — a second interior-point solve in 113-bit floating point, for
// small problems whose double-precision solve ended in numerical_error.
//
// Why it exists: some SDPs have no interior near their optimum (SDPLIB hinf13 and hinf15).
// There the Schur complement's condition number grows like 1/mu^2 and double precision runs
// out of digits at a relative gap of about 1e-2, in CSDP as in our solver.  SDPA-QD and
// SDPA-GMP answer this with more digits; this is the same idea kept small: a dense HKM
// Mehrotra method in __float128 (software arithmetic, ~50x slower than double), without the
// main solver's BLAS, workspace reuse or Schur paths.  It is run only after a numerical_error
// and only when one iteration costs little (ExtendedPrecisionApplies).
//
// Nothing computed in extended precision is trusted: the point is rounded to double and the
// caller certifies it with ComputeCertificate and VerifyCertificate like any other point.
#pragma once

#include <string>
#include <vector>

#include <Eigen/Core>

#include "sdp/problem.h"
#include "sdp/settings.h"

namespace certigeo::sdp::internal {

/// Whether this build has a floating-point type of at least 113 significant bits.
bool HaveExtendedPrecision();

/// Whether SolveExtendedPrecision supports `problem`: Nonnegative and PSD cones only, and an
/// estimated iteration cost below about 4e7 multiplications (a second or so).  A normalized
/// problem is expected.  Explains in *why_not otherwise.
bool ExtendedPrecisionApplies(const ConicProblem& problem, std::string* why_not);

/// One iterate of the extended-precision method, rounded to double.
struct ExtendedPrecisionPoint {
  Eigen::VectorXd y;
  BlockMatrix X;
  int iteration = 0;
  /// Measures as computed in extended precision (not a certificate).
  double gap_rel = 0.0, res_primal = 0.0, res_dual = 0.0;
};

struct ExtendedPrecisionResult {
  /// Points worth certifying: the iterate with the smallest max(gap_rel, res_primal, res_dual)
  /// first, then the iterates 1, 2, 4, 8 and 16 before it.  An earlier iterate sits further
  /// inside the cone, which can give a tighter certified interval at a larger gap.
  std::vector<ExtendedPrecisionPoint> points;
  /// y of every iterate, oldest first (upper-bound candidates for the certificate).
  std::vector<Eigen::VectorXd> history_y;
  int iterations = 0;
  std::string stop_reason;
};

/// Runs the extended-precision method on `problem` (which ExtendedPrecisionApplies accepts)
/// with settings.max_iter, settings.step_fraction and settings.tol_* (measured in extended
/// precision), within time_limit_s (0 = none).  `points` is empty only when no iterate was finite.
ExtendedPrecisionResult SolveExtendedPrecision(const ConicProblem& problem,
                                               const Settings& settings, double time_limit_s);

}  // namespace certigeo::sdp::internal
