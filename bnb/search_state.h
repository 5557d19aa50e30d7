// certigeo::bnb — the non-template core of the engine: open nodes, incumbent value, global bounds,
// pruning, branching and statistics.  The template in branch_and_bound.h only evaluates nodes
// and keeps the incumbent's model.  Internal: problem modules never see this header.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "bnb/evaluation.h"
#include "bnb/node.h"
#include "bnb/node_queue.h"
#include "bnb/options.h"
#include "bnb/report.h"
#include "bnb/stats.h"

namespace certigeo::bnb::detail {

inline constexpr double kInf = std::numeric_limits<double>::infinity();

/// What a worker learned about one popped node: the model-free part of its evaluation.
struct NodeResult {
  bool skipped = false;                  ///< not evaluated (time limit): back to the queue
  bool pruned_by_combinatorial = false;  ///< the combinatorial bound reached node.cutoff
  double combinatorial_bound = -kInf;    ///< already rounded
  BoundStatus status = BoundStatus::Failed;  ///< of the last attempt
  double lower_bound = -kInf;
  int branch_var = -1;
  std::vector<Fixing> implied;
  bool has_incumbent = false;            ///< a well-formed incumbent came with the evaluation
  int evaluations = 0;
  int failures = 0;
  int contract_violations = 0;
  double seconds = 0.0;
};

enum class Stop : std::uint8_t { Exhausted, NodeLimit, TimeLimit, Aborted };

/// UB - LB, 0 when LB >= UB (both +inf: proven infeasible).
double AbsoluteGap(double lower_bound, double upper_bound);
/// AbsoluteGap / max(1, |UB|); +inf while UB is +inf and LB is not.
double RelativeGap(double lower_bound, double upper_bound);

class SearchState {
 public:
  SearchState(int num_binaries, const Options& options, bool integral_objective);

  /// ceil(bound - 1e-9) for integral objectives, `bound` otherwise.  Thread-safe.
  double RoundBound(double bound) const;
  /// Incumbent value minus the pruning tolerance; +inf without incumbent.
  double Cutoff() const;
  /// True when `objective` strictly improves the incumbent value (the caller keeps the model).
  bool OfferIncumbent(double objective);
  /// Creates the root with the preprocessing fixings, proven against the current Cutoff().
  void InitRoot(const std::vector<Fixing>& fixings);
  /// Closes every open node once the best one reaches Cutoff().  True when none is left.
  bool FlushIfClosed();
  /// Pops up to max_count nodes in queue order and stamps them with the current cutoff.
  std::vector<Node> PopBatch(int max_count);
  /// Applies one evaluated node: prune, close, branch or keep unresolved.
  void Integrate(Node node, const NodeResult& result);
  /// Raises the global lower bound to what the current open and closed nodes prove.
  void RefreshLowerBound();

  double LowerBound() const { return lower_bound_; }
  double UpperBound() const { return has_incumbent_ ? incumbent_ : kInf; }
  Status FinalStatus(Stop stop) const;
  std::int64_t OpenNodes() const { return static_cast<std::int64_t>(queue_.Size()); }
  const Stats& stats() const { return stats_; }
  Stats& mutable_stats() { return stats_; }
  std::vector<TraceEntry> TakeTrace() { return std::move(trace_); }

 private:
  double PruneTolerance() const;
  double ComputeLowerBound() const;
  /// Records that a subtree proven only below `cutoff` was closed with `bound`.
  void AddClosed(double bound, double cutoff);
  Outcome Close(const Node& node, double bound, Outcome outcome);
  Outcome Expand(const Node& node, std::vector<Fix> state, const NodeResult& r, double bound,
                 int* branch_var);
  /// Applies fixings to `state`; false on a contradiction.  Counts new fixings in *newly.
  bool ApplyFixings(const std::vector<Fixing>& fixings, std::vector<Fix>* state, int* newly);
  void Split(const Node& parent, std::vector<Fix> state, int var, double bound);
  void PushChild(const Node& parent, std::vector<Fix> state, double bound);
  void CountOutcome(Outcome outcome, const NodeResult& r);
  bool HasUnresolvedBelowCutoff() const;

  int num_binaries_;
  Options options_;
  bool integral_;
  NodeQueue queue_;
  bool has_incumbent_ = false;
  double incumbent_ = kInf;
  double closed_floor_ = kInf;       // min bound proven for closed subtrees
  std::vector<double> unresolved_;   // bounds of unresolved nodes
  double lower_bound_ = -kInf;       // running max of ComputeLowerBound()
  std::int64_t next_id_ = 0;
  Stats stats_;
  std::vector<TraceEntry> trace_;
};

}  // namespace certigeo::bnb::detail
