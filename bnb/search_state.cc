#include "bnb/search_state.h"

#include <algorithm>
#include <cmath>
#include <utility>

namespace certigeo::bnb::detail {

double AbsoluteGap(double lower_bound, double upper_bound) {
  return lower_bound >= upper_bound ? 0.0 : upper_bound - lower_bound;
}

double RelativeGap(double lower_bound, double upper_bound) {
  const double gap = AbsoluteGap(lower_bound, upper_bound);
  if (gap == 0.0) return 0.0;
  if (!std::isfinite(upper_bound)) return kInf;
  return gap / std::max(1.0, std::abs(upper_bound));
}

SearchState::SearchState(int num_binaries, const Options& options, bool integral_objective)
    : num_binaries_(num_binaries), options_(options), integral_(integral_objective) {
  options_.progress = nullptr;  // not needed here; keeps the copy cheap
}

double SearchState::RoundBound(double bound) const {
  // The 1e-9 absorbs round-off in bounds that are integers in exact arithmetic.
  if (!integral_ || !std::isfinite(bound)) return bound;
  return std::ceil(bound - 1e-9);
}

double SearchState::PruneTolerance() const {
  const double rel = options_.rel_gap * std::max(1.0, std::abs(incumbent_));
  return std::max({options_.optimality_tol, options_.abs_gap, rel});
}

double SearchState::Cutoff() const {
  return has_incumbent_ ? incumbent_ - PruneTolerance() : kInf;
}

bool SearchState::OfferIncumbent(double objective) {
  if (has_incumbent_ && !(objective < incumbent_)) return false;
  has_incumbent_ = true;
  incumbent_ = objective;
  ++stats_.incumbent_updates;
  return true;
}

void SearchState::InitRoot(const std::vector<Fixing>& fixings) {
  Node root;
  root.id = next_id_++;
  root.state.assign(num_binaries_, Fix::Free);
  root.cutoff = Cutoff();
  int newly = 0;
  if (!ApplyFixings(fixings, &root.state, &newly)) {
    // Contradicting proofs: nothing below the cutoff exists at all.
    AddClosed(kInf, root.cutoff);
    return;
  }
  stats_.fixings_preprocess = newly;
  if (newly > 0) AddClosed(kInf, root.cutoff);
  stats_.nodes_created = 1;
  queue_.Push(std::move(root));
  stats_.max_queue_size = 1;
}

bool SearchState::FlushIfClosed() {
  if (queue_.Empty() || queue_.Top().bound < Cutoff()) return queue_.Empty();
  // Best first: the best open node reaching the cutoff means every open node does.
  queue_.ForEach([this](const Node& node) { AddClosed(node.bound, node.cutoff); });
  stats_.nodes_pruned_in_queue += static_cast<std::int64_t>(queue_.Size());
  queue_.Clear();
  return true;
}

std::vector<Node> SearchState::PopBatch(int max_count) {
  std::vector<Node> batch;
  const double cutoff = Cutoff();
  while (static_cast<int>(batch.size()) < max_count && !queue_.Empty() &&
         queue_.Top().bound < cutoff) {
    batch.push_back(queue_.Pop());
    batch.back().cutoff = cutoff;
    batch.back().retry_count = 0;
  }
  if (!batch.empty()) ++stats_.batches;
  return batch;
}

void SearchState::Integrate(Node node, const NodeResult& r) {
  if (r.skipped) {
    queue_.Push(std::move(node));
    return;
  }
  TraceEntry entry;
  entry.id = node.id;
  entry.parent_id = node.parent_id;
  entry.batch = stats_.batches;
  entry.depth = node.depth;
  entry.inherited_bound = node.bound;
  entry.evaluations = r.evaluations;
  entry.failed = r.evaluations > 0 && r.status == BoundStatus::Failed;

  // Monotone: the node keeps everything its ancestors proved.
  double bound = std::max(node.bound, r.combinatorial_bound);
  if (!r.pruned_by_combinatorial && r.status == BoundStatus::Valid) {
    bound = std::max(bound, r.lower_bound);
  }
  if (!r.pruned_by_combinatorial && r.status == BoundStatus::Infeasible) bound = kInf;
  bound = RoundBound(bound);
  entry.bound = bound;

  if (bound == kInf) {
    entry.outcome = Close(node, kInf, Outcome::Infeasible);
  } else if (bound >= Cutoff()) {
    const bool resolved = r.status == BoundStatus::Valid && !r.pruned_by_combinatorial &&
                          r.branch_var == -1 && r.has_incumbent;
    entry.outcome = Close(node, bound, resolved ? Outcome::Resolved : Outcome::Pruned);
  } else {
    std::vector<Fix> state = std::move(node.state);
    entry.outcome = Expand(node, std::move(state), r, bound, &entry.branch_var);
  }
  CountOutcome(entry.outcome, r);
  if (options_.record_trace) trace_.push_back(entry);
}

void SearchState::AddClosed(double bound, double cutoff) {
  // A closed subtree may hide solutions at or above the cutoff it was closed against.
  closed_floor_ = std::min(closed_floor_, RoundBound(std::min(bound, cutoff)));
}

Outcome SearchState::Close(const Node& node, double bound, Outcome outcome) {
  AddClosed(bound, node.cutoff);
  return outcome;
}

Outcome SearchState::Expand(const Node& node, std::vector<Fix> state, const NodeResult& r,
                            double bound, int* branch_var) {
  if (r.branch_var != -1 && !IsFreeVar(state, r.branch_var)) ++stats_.contract_violations;
  int newly = 0;
  if (r.status == BoundStatus::Valid && !r.implied.empty()) {
    if (!ApplyFixings(r.implied, &state, &newly)) {
      ++stats_.propagation_conflicts;
      return Close(node, kInf, Outcome::Infeasible);
    }
    stats_.fixings_propagation += newly;
    if (newly > 0) AddClosed(kInf, node.cutoff);
  }
  if (IsFreeVar(state, r.branch_var)) {
    *branch_var = r.branch_var;
    Split(node, std::move(state), r.branch_var, bound);
  } else if (newly > 0) {
    // Propagation fixed the module's variable or left nothing to branch on: re-evaluate.
    PushChild(node, std::move(state), bound);
  } else {
    const int var = FirstFree(state);
    if (var < 0) {
      unresolved_.push_back(bound);
      return Outcome::Unresolved;
    }
    ++stats_.engine_branch_choices;
    *branch_var = var;
    Split(node, std::move(state), var, bound);
  }
  return Outcome::Branched;
}

bool SearchState::ApplyFixings(const std::vector<Fixing>& fixings, std::vector<Fix>* state,
                               int* newly) {
  for (const Fixing& f : fixings) {
    if (f.var < 0 || f.var >= num_binaries_ || f.value == Fix::Free) {
      ++stats_.contract_violations;  // ignoring a fixing is always safe
      continue;
    }
    Fix& s = (*state)[f.var];
    if (s == Fix::Free) {
      s = f.value;
      ++*newly;
    } else if (s != f.value) {
      return false;
    }
  }
  return true;
}

void SearchState::Split(const Node& parent, std::vector<Fix> state, int var, double bound) {
  std::vector<Fix> one = state;
  state[var] = Fix::Zero;
  one[var] = Fix::One;
  PushChild(parent, std::move(state), bound);
  PushChild(parent, std::move(one), bound);
}

void SearchState::PushChild(const Node& parent, std::vector<Fix> state, double bound) {
  Node child;
  child.id = next_id_++;
  child.parent_id = parent.id;
  child.depth = parent.depth + 1;
  child.state = std::move(state);
  child.bound = bound;
  child.cutoff = parent.cutoff;  // the cutoff `bound` was proven against
  queue_.Push(std::move(child));
  ++stats_.nodes_created;
  stats_.max_queue_size =
      std::max(stats_.max_queue_size, static_cast<std::int64_t>(queue_.Size()));
}

void SearchState::CountOutcome(Outcome outcome, const NodeResult& r) {
  ++stats_.nodes_explored;
  stats_.evaluations += r.evaluations;
  stats_.retries += std::max(0, r.evaluations - 1);
  stats_.numerical_failures += r.failures;
  stats_.contract_violations += r.contract_violations;
  const bool failed = r.evaluations > 0 && r.status == BoundStatus::Failed;
  if (failed) ++stats_.failed_nodes;
  if (r.pruned_by_combinatorial) ++stats_.nodes_pruned_by_combinatorial;
  switch (outcome) {
    case Outcome::Pruned: ++stats_.nodes_pruned_by_bound; break;
    case Outcome::Infeasible: ++stats_.nodes_infeasible; break;
    case Outcome::Resolved: ++stats_.nodes_resolved; break;
    case Outcome::Branched:
      ++stats_.nodes_branched;
      if (failed) ++stats_.failed_nodes_branched;
      break;
    case Outcome::Unresolved:
      ++stats_.nodes_unresolved;
      if (failed) ++stats_.failed_nodes_unresolved;
      break;
  }
}

double SearchState::ComputeLowerBound() const {
  double lb = std::min(UpperBound(), closed_floor_);
  // Open bounds are proven below cutoffs >= Cutoff(): min(bound, Cutoff()) is safe for each.
  if (!queue_.Empty()) lb = std::min(lb, std::min(queue_.Top().bound, Cutoff()));
  for (double b : unresolved_) lb = std::min(lb, b);
  return RoundBound(lb);
}

void SearchState::RefreshLowerBound() {
  lower_bound_ = std::max(lower_bound_, ComputeLowerBound());
}

bool SearchState::HasUnresolvedBelowCutoff() const {
  const double cutoff = Cutoff();
  return std::any_of(unresolved_.begin(), unresolved_.end(),
                     [cutoff](double b) { return b < cutoff; });
}

Status SearchState::FinalStatus(Stop stop) const {
  switch (stop) {
    case Stop::Aborted: return Status::Aborted;
    case Stop::TimeLimit: return Status::TimeLimit;
    case Stop::NodeLimit: return Status::NodeLimit;
    case Stop::Exhausted: break;
  }
  if (HasUnresolvedBelowCutoff()) return Status::NumericalTrouble;
  if (!has_incumbent_) return Status::Infeasible;
  // Same expression as Cutoff() with zero gap options, so a closed gap compares exactly.
  if (lower_bound_ >= incumbent_ - options_.optimality_tol) return Status::Optimal;
  return Status::GapReached;
}

}  // namespace certigeo::bnb::detail
