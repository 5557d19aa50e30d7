#include "sdp/settings.h"

#include <cmath>

namespace certigeo::sdp {

bool Settings::Validate(std::string* why) const {
  std::string local;
  if (!why) why = &local;
  auto positive = [&](double v, const char* name) {
    if (!(v > 0.0) || !std::isfinite(v)) {
      *why = std::string(name) + " must be positive and finite";
      return false;
    }
    return true;
  };
  if (max_iter < 1) {
    *why = "max_iter must be at least 1";
    return false;
  }
  if (!(time_limit_s >= 0.0)) {
    *why = "time_limit_s must be >= 0";
    return false;
  }
  if (!positive(tol_gap_rel, "tol_gap_rel") || !positive(tol_feas, "tol_feas") ||
      !positive(reduced_tol_gap_rel, "reduced_tol_gap_rel") ||
      !positive(reduced_tol_feas, "reduced_tol_feas") || !positive(tol_infeas, "tol_infeas") ||
      !positive(divergence, "divergence")) {
    return false;
  }
  if (reduced_tol_gap_rel < tol_gap_rel || reduced_tol_feas < tol_feas) {
    *why = "reduced tolerances must not be tighter than the Solved tier";
    return false;
  }
  if (!(step_fraction > 0.0 && step_fraction < 1.0)) {
    *why = "step_fraction must be in (0, 1)";
    return false;
  }
  if (stall_iters < 1) {
    *why = "stall_iters must be at least 1";
    return false;
  }
  if (threads < 0) {
    *why = "threads must be >= 0";
    return false;
  }
  if (!(y_bound >= 0.0) || !std::isfinite(y_bound)) {
    *why = "y_bound must be finite and >= 0";
    return false;
  }
  return true;
}

}  // namespace certigeo::sdp
