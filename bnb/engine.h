// certigeo::bnb — the engine template behind Solve() (internal; see branch_and_bound.h for the
// algorithm and its guarantees).  Only evaluation and the incumbent's model live here; every
// search decision is made by the non-template SearchState.
#pragma once

#include <algorithm>
#include <chrono>
#include <cmath>
#include <exception>
#include <memory>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "bnb/evaluation.h"
#include "bnb/node.h"
#include "bnb/options.h"
#include "bnb/problem_concept.h"
#include "bnb/report.h"
#include "bnb/search_state.h"
#include "bnb/stats.h"
#include "bnb/thread_pool.h"

namespace certigeo::bnb {

namespace detail {

using Clock = std::chrono::steady_clock;

inline double SecondsSince(Clock::time_point t0) {
  return std::chrono::duration<double>(Clock::now() - t0).count();
}

template <Problem P>
class Engine {
 public:
  using Model = typename P::Model;

  Engine(const P& problem, const Options& options)
      : problem_(problem),
        options_(options),
        num_binaries_(static_cast<int>(problem.NumBinaries())),
        state_(num_binaries_, options, HasIntegralObjective<P>) {}

  Report<Model> Run(std::optional<Incumbent<Model>> initial) {
    start_ = last_progress_ = Clock::now();
    std::string why;
    if (!options_.Validate(&why)) return InvalidInput("invalid options: " + why);
    if (num_binaries_ < 0) return InvalidInput("NumBinaries() < 0");
    if (initial && !WellFormed(*initial)) return InvalidInput("malformed initial incumbent");
    if (options_.time_limit_s > 0) {
      deadline_ = start_ + std::chrono::duration_cast<Clock::duration>(
                               std::chrono::duration<double>(options_.time_limit_s));
    }
    if (initial) Keep(std::move(*initial));
    Preprocess();
    pool_ = std::make_unique<ThreadPool>(
        std::min(ThreadPool::ResolveThreadCount(options_.num_threads), options_.batch_size));
    return MakeReport(Search());
  }

 private:
  struct Slot {
    NodeResult result;
    std::optional<Incumbent<Model>> incumbent;
    std::exception_ptr error;
  };

  void Preprocess() {
    const auto t0 = Clock::now();
    std::vector<Fixing> fixings;
    if constexpr (HasPreprocess<P>) fixings = problem_.Preprocess(state_.Cutoff());
    state_.InitRoot(fixings);
    state_.RefreshLowerBound();
    state_.mutable_stats().time.preprocess_s = SecondsSince(t0);
  }

  Stop Search() {
    for (;;) {
      auto t0 = Clock::now();
      if (state_.FlushIfClosed()) return Stop::Exhausted;
      if (TimeUp()) return Stop::TimeLimit;
      const std::int64_t explored = state_.stats().nodes_explored;
      if (options_.max_nodes > 0 && explored >= options_.max_nodes) return Stop::NodeLimit;
      std::int64_t count = options_.batch_size;
      if (options_.max_nodes > 0) count = std::min(count, options_.max_nodes - explored);
      std::vector<Node> batch = state_.PopBatch(static_cast<int>(count));
      state_.mutable_stats().time.integrate_s += SecondsSince(t0);

      t0 = Clock::now();
      std::vector<Slot> slots(batch.size());
      pool_->ParallelFor(static_cast<int>(batch.size()),
                         [&](int i) { EvaluateGuarded(batch[i], slots[i]); });
      state_.mutable_stats().time.evaluate_s += SecondsSince(t0);

      t0 = Clock::now();
      IntegrateBatch(batch, slots);
      state_.RefreshLowerBound();
      state_.mutable_stats().time.integrate_s += SecondsSince(t0);
      if (!CallProgress()) return Stop::Aborted;
    }
  }

  void EvaluateGuarded(Node& node, Slot& slot) const {
    try {
      Evaluate(node, slot);
    } catch (...) {
      slot.error = std::current_exception();  // rethrown on the solving thread
    }
  }

  void Evaluate(Node& node, Slot& slot) const {
    NodeResult& r = slot.result;
    if (TimeUp()) {
      r.skipped = true;
      return;
    }
    const auto t0 = Clock::now();
    if constexpr (HasCombinatorialBound<P>) {
      const double c = static_cast<double>(problem_.CombinatorialBound(node));
      if (std::isnan(c)) {
        ++r.contract_violations;
      } else {
        r.combinatorial_bound = state_.RoundBound(c);
      }
      r.pruned_by_combinatorial = std::max(node.bound, r.combinatorial_bound) >= node.cutoff;
    }
    if (!r.pruned_by_combinatorial) EvaluateWithRetries(node, slot);
    r.seconds = SecondsSince(t0);
  }

  void EvaluateWithRetries(Node& node, Slot& slot) const {
    NodeResult& r = slot.result;
    for (int attempt = 0;; ++attempt) {
      node.retry_count = attempt;
      Evaluation<Model> e = problem_.Evaluate(node);
      ++r.evaluations;
      if (e.incumbent) Offer(std::move(*e.incumbent), slot);
      if (e.status == BoundStatus::Valid && std::isnan(e.lower_bound)) {
        e.status = BoundStatus::Failed;
        ++r.contract_violations;
      }
      if (e.status == BoundStatus::Failed) ++r.failures;
      if (e.status != BoundStatus::Failed || attempt >= options_.max_retries) {
        r.status = e.status;
        r.lower_bound = e.lower_bound;
        r.branch_var = e.branch_var;
        r.implied = std::move(e.implied);
        r.has_incumbent = slot.incumbent.has_value();
        return;
      }
    }
  }

  void Offer(Incumbent<Model>&& candidate, Slot& slot) const {
    if (!WellFormed(candidate)) {
      ++slot.result.contract_violations;
    } else if (!slot.incumbent || candidate.objective < slot.incumbent->objective) {
      slot.incumbent = std::move(candidate);
    }
  }

  void IntegrateBatch(std::vector<Node>& batch, std::vector<Slot>& slots) {
    for (std::size_t i = 0; i < batch.size(); ++i) {
      if (slots[i].error) std::rethrow_exception(slots[i].error);
      state_.mutable_stats().time.evaluate_cpu_s += slots[i].result.seconds;
      // Before integrating, so that the node's own incumbent can close it.
      if (slots[i].incumbent) Keep(std::move(*slots[i].incumbent));
      state_.Integrate(std::move(batch[i]), slots[i].result);
    }
  }

  void Keep(Incumbent<Model>&& candidate) {
    if (state_.OfferIncumbent(candidate.objective)) incumbent_ = std::move(candidate);
  }

  bool WellFormed(const Incumbent<Model>& c) const {
    if (!std::isfinite(c.objective)) return false;
    if (c.assignment.size() != static_cast<std::size_t>(num_binaries_)) return false;
    return std::all_of(c.assignment.begin(), c.assignment.end(),
                       [](std::uint8_t v) { return v <= 1; });
  }

  bool TimeUp() const { return deadline_ && Clock::now() >= *deadline_; }

  bool CallProgress() {
    if (!options_.progress) return true;
    const auto now = Clock::now();
    if (options_.progress_interval_s > 0 &&
        std::chrono::duration<double>(now - last_progress_).count() <
            options_.progress_interval_s) {
      return true;
    }
    last_progress_ = now;
    Progress p;
    p.lower_bound = state_.LowerBound();
    p.upper_bound = state_.UpperBound();
    p.gap = AbsoluteGap(p.lower_bound, p.upper_bound);
    p.open_nodes = state_.OpenNodes();
    p.elapsed_s = SecondsSince(start_);
    p.stats = state_.stats();
    return options_.progress(p);
  }

  Report<Model> MakeReport(Stop stop) {
    state_.RefreshLowerBound();
    Report<Model> report;
    report.status = state_.FinalStatus(stop);
    report.incumbent = std::move(incumbent_);
    report.lower_bound = state_.LowerBound();
    report.upper_bound = state_.UpperBound();
    report.gap = AbsoluteGap(report.lower_bound, report.upper_bound);
    report.rel_gap = RelativeGap(report.lower_bound, report.upper_bound);
    report.open_nodes = state_.OpenNodes();
    report.stats = state_.stats();
    report.stats.time.total_s = SecondsSince(start_);
    report.trace = state_.TakeTrace();
    return report;
  }

  Report<Model> InvalidInput(std::string message) const {
    Report<Model> report;
    report.status = Status::InvalidInput;
    report.message = std::move(message);
    return report;
  }

  const P& problem_;
  Options options_;
  int num_binaries_;
  SearchState state_;
  std::optional<Incumbent<Model>> incumbent_;
  std::unique_ptr<ThreadPool> pool_;
  Clock::time_point start_;
  Clock::time_point last_progress_;
  std::optional<Clock::time_point> deadline_;
};

}  // namespace detail

}  // namespace certigeo::bnb
