#include "bnb/options.h"

#include <cmath>

namespace certigeo::bnb {

namespace {

bool Fail(std::string* why, const char* message) {
  if (why) *why = message;
  return false;
}

bool NonNegativeFinite(double v) { return std::isfinite(v) && v >= 0.0; }

}  // namespace

bool Options::Validate(std::string* why) const {
  if (!NonNegativeFinite(abs_gap)) return Fail(why, "abs_gap must be finite and >= 0");
  if (!NonNegativeFinite(rel_gap)) return Fail(why, "rel_gap must be finite and >= 0");
  if (!NonNegativeFinite(optimality_tol)) {
    return Fail(why, "optimality_tol must be finite and >= 0");
  }
  if (max_nodes < 0) return Fail(why, "max_nodes must be >= 0 (0 = no limit)");
  if (!NonNegativeFinite(time_limit_s)) {
    return Fail(why, "time_limit_s must be finite and >= 0 (0 = no limit)");
  }
  if (num_threads < 0) return Fail(why, "num_threads must be >= 0 (0 = all cores)");
  if (batch_size < 1) return Fail(why, "batch_size must be >= 1");
  if (max_retries < 0) return Fail(why, "max_retries must be >= 0");
  if (!NonNegativeFinite(progress_interval_s)) {
    return Fail(why, "progress_interval_s must be finite and >= 0");
  }
  return true;
}

}  // namespace certigeo::bnb
