// certigeo::sdp — solver settings.  Every field has a documented default.
#pragma once

#include <string>

namespace certigeo::sdp {

struct Settings {
  int max_iter = 100;                 ///< interior-point iterations
  double time_limit_s = 0.0;          ///< wall-clock limit; 0 = none
  // "Solved" tier: all three relative measures below these.
  double tol_gap_rel = 1e-8;          ///< |c'y - <A0,X>| / (1 + |c'y| + |<A0,X>|)
  double tol_feas = 1e-8;             ///< relative primal and dual residuals
  // "AlmostSolved" tier: accepted when the solve stalls or hits a limit.
  double reduced_tol_gap_rel = 5e-5;
  double reduced_tol_feas = 1e-5;
  double tol_infeas = 1e-8;           ///< ray residual for an infeasibility certificate
  double step_fraction = 0.95;        ///< fraction of the distance to the boundary taken per step
  int stall_iters = 8;                ///< stop after this many iterations without progress
  double divergence = 1e12;           ///< iterate norm treated as divergence (infeasibility test)
  bool verbose = false;               ///< print one line per iteration to stderr
  /// After a numerical_error, re-solve small problems in 113-bit floating point and keep that
  /// point when its (double-precision) certificate meets a tier (extended_precision.h).
  bool extended_precision = true;
  /// Box on |y_i| known to the caller (0 = unknown).  Used to make the safe bound valid even when
  /// the standard-form residual cannot be repaired exactly.
  double y_bound = 0.0;
  /// Threads for the large dense kernels of one solve (a Schur complement of order >= 1000, a
  /// PSD block of order >= 300; docs/sdp.md, Threads): 0 = the hardware's concurrency, 1 = the
  /// calling thread only; at most 16.  Smaller problems always run on the calling thread, so a
  /// branch and bound that solves several relaxations at once from its own workers is not
  /// affected.
  int threads = 0;

  /// Returns false and explains in *why when a field is out of range.
  bool Validate(std::string* why) const;
};

}  // namespace certigeo::sdp
