// certigeo::bnb — engine settings.  Every field has a documented default.
#pragma once

#include <cstdint>
#include <functional>
#include <string>

#include "bnb/stats.h"

namespace certigeo::bnb {

struct Options {
  /// Stop (Status::GapReached) once UB - LB <= abs_gap.  Nodes with bound >= UB - tol are
  /// pruned, tol = max(optimality_tol, abs_gap, rel_gap * max(1, |UB|)).
  double abs_gap = 0.0;
  /// Stop once (UB - LB) <= rel_gap * max(1, |UB|).
  double rel_gap = 0.0;
  /// Absolute gap that counts as closed: Status::Optimal needs LB >= UB - optimality_tol.  Also
  /// the smallest pruning tolerance, so that round-off in bounds cannot keep nodes open.
  double optimality_tol = 1e-9;
  /// Explored-node limit (Status::NodeLimit); 0 = none.
  std::int64_t max_nodes = 0;
  /// Wall-clock limit in seconds (Status::TimeLimit); 0 = none.  Checked before every node
  /// evaluation, so it is overrun by at most one Evaluate call.
  double time_limit_s = 0.0;
  /// Worker threads including the caller; 0 = std::thread::hardware_concurrency().  At most
  /// batch_size threads are used.
  int num_threads = 0;
  /// Nodes popped and evaluated together.  The search depends on batch_size but not on
  /// num_threads: batches are integrated in pop order.
  int batch_size = 8;
  /// Re-evaluations of a node whose evaluation failed (retry_count 1..max_retries).
  int max_retries = 1;
  /// Minimum wall time between progress calls; 0 = after every batch.
  double progress_interval_s = 1.0;
  /// Optional; return false to stop the search (Status::Aborted).  Called on the solving thread.
  std::function<bool(const Progress&)> progress;
  /// Keep one TraceEntry per explored node in the report (for audits and tests).
  bool record_trace = false;

  /// False (and the reason in *why, if given) when a field is out of range.
  bool Validate(std::string* why) const;
};

}  // namespace certigeo::bnb
