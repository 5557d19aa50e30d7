// certigeo::bnb — search statistics, trace and progress snapshot.
#pragma once

#include <cstdint>
#include <limits>

namespace certigeo::bnb {

/// What happened to one explored node.  Every explored node gets exactly one outcome.
enum class Outcome : std::uint8_t {
  Pruned,      ///< bound reached the cutoff (module or combinatorial bound)
  Infeasible,  ///< nothing feasible below the cutoff (module said so, or fixings contradict)
  Resolved,    ///< the module's own incumbent attains the node's bound
  Branched,    ///< replaced by its children (two, or one when propagation fixed new binaries)
  Unresolved,  ///< cannot be closed nor branched (failed or unclosable leaf): stays open forever
};

const char* ToString(Outcome outcome);

struct PhaseTimes {
  double preprocess_s = 0.0;  ///< Problem::Preprocess
  double evaluate_s = 0.0;    ///< wall time spent evaluating batches
  double evaluate_cpu_s = 0.0;  ///< sum over nodes of their evaluation time (all threads)
  double integrate_s = 0.0;   ///< queue, pruning and bookkeeping
  double total_s = 0.0;
};

/// Counters.  Identities guaranteed at the end of every solve (tests check them):
///   nodes_explored = nodes_pruned_by_bound + nodes_infeasible + nodes_resolved
///                    + nodes_branched + nodes_unresolved
///   nodes_created  = nodes_explored + nodes_pruned_in_queue + Report::open_nodes
/// Everything but `time` is identical for every thread count (unless the time limit stops the
/// search: where it stops depends on the clock).
struct Stats {
  std::int64_t nodes_created = 0;       ///< root + children pushed
  std::int64_t nodes_explored = 0;      ///< popped and processed (limited by max_nodes)
  std::int64_t nodes_pruned_by_bound = 0;
  std::int64_t nodes_pruned_by_combinatorial = 0;  ///< closed by it alone: no Evaluate call
  std::int64_t nodes_infeasible = 0;
  std::int64_t nodes_resolved = 0;
  std::int64_t nodes_branched = 0;
  std::int64_t nodes_unresolved = 0;
  std::int64_t nodes_pruned_in_queue = 0;  ///< open nodes dropped unexplored at the end
  std::int64_t evaluations = 0;         ///< Evaluate calls, retries included
  std::int64_t numerical_failures = 0;  ///< Evaluate calls that returned Failed
  std::int64_t retries = 0;             ///< Evaluate calls with retry_count > 0
  std::int64_t failed_nodes = 0;        ///< nodes whose last attempt failed too
  std::int64_t failed_nodes_branched = 0;
  std::int64_t failed_nodes_unresolved = 0;
  std::int64_t engine_branch_choices = 0;  ///< branching variable picked by the engine
  std::int64_t fixings_preprocess = 0;
  std::int64_t fixings_propagation = 0;  ///< new fixings applied from Evaluation::implied
  std::int64_t propagation_conflicts = 0;  ///< subset of infeasible: contradicting fixings
  std::int64_t incumbent_updates = 0;
  std::int64_t contract_violations = 0;  ///< malformed module output (ignored safely)
  std::int64_t batches = 0;
  std::int64_t max_queue_size = 0;
  PhaseTimes time;
};

/// One explored node, in processing order (Options::record_trace).
struct TraceEntry {
  std::int64_t id = 0;
  std::int64_t parent_id = -1;
  std::int64_t batch = 0;
  int depth = 0;
  double inherited_bound = 0.0;  ///< bound when popped (the parent's final bound)
  double bound = 0.0;            ///< final bound: max of inherited and the node's own bounds
  Outcome outcome = Outcome::Pruned;
  int branch_var = -1;           ///< binary branched on (-1 unless Branched with two children)
  int evaluations = 0;
  bool failed = false;           ///< the last evaluation attempt failed
  bool operator==(const TraceEntry&) const = default;
};

/// Snapshot handed to Options::progress after a batch.
struct Progress {
  double lower_bound = -std::numeric_limits<double>::infinity();
  double upper_bound = std::numeric_limits<double>::infinity();
  double gap = std::numeric_limits<double>::infinity();
  std::int64_t open_nodes = 0;
  double elapsed_s = 0.0;
  Stats stats;
};

}  // namespace certigeo::bnb
