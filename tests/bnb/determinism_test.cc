// The search must not depend on the thread count, and must repeat exactly.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "bnb/branch_and_bound.h"
#include "tests/bnb/toy_problems.h"

namespace certigeo::bnb {
namespace {

/// Every counter of Stats except the times.
void ExpectSameCounters(const Stats& a, const Stats& b) {
  EXPECT_EQ(a.nodes_created, b.nodes_created);
  EXPECT_EQ(a.nodes_explored, b.nodes_explored);
  EXPECT_EQ(a.nodes_pruned_by_bound, b.nodes_pruned_by_bound);
  EXPECT_EQ(a.nodes_pruned_by_combinatorial, b.nodes_pruned_by_combinatorial);
  EXPECT_EQ(a.nodes_infeasible, b.nodes_infeasible);
  EXPECT_EQ(a.nodes_resolved, b.nodes_resolved);
  EXPECT_EQ(a.nodes_branched, b.nodes_branched);
  EXPECT_EQ(a.nodes_unresolved, b.nodes_unresolved);
  EXPECT_EQ(a.nodes_pruned_in_queue, b.nodes_pruned_in_queue);
  EXPECT_EQ(a.evaluations, b.evaluations);
  EXPECT_EQ(a.numerical_failures, b.numerical_failures);
  EXPECT_EQ(a.retries, b.retries);
  EXPECT_EQ(a.failed_nodes, b.failed_nodes);
  EXPECT_EQ(a.failed_nodes_branched, b.failed_nodes_branched);
  EXPECT_EQ(a.failed_nodes_unresolved, b.failed_nodes_unresolved);
  EXPECT_EQ(a.engine_branch_choices, b.engine_branch_choices);
  EXPECT_EQ(a.fixings_preprocess, b.fixings_preprocess);
  EXPECT_EQ(a.fixings_propagation, b.fixings_propagation);
  EXPECT_EQ(a.propagation_conflicts, b.propagation_conflicts);
  EXPECT_EQ(a.incumbent_updates, b.incumbent_updates);
  EXPECT_EQ(a.contract_violations, b.contract_violations);
  EXPECT_EQ(a.batches, b.batches);
  EXPECT_EQ(a.max_queue_size, b.max_queue_size);
}

void ExpectSameReport(const Report<double>& a, const Report<double>& b) {
  EXPECT_EQ(a.status, b.status);
  EXPECT_EQ(a.lower_bound, b.lower_bound);  // bit-identical, not just close
  EXPECT_EQ(a.upper_bound, b.upper_bound);
  EXPECT_EQ(a.open_nodes, b.open_nodes);
  ASSERT_EQ(a.incumbent.has_value(), b.incumbent.has_value());
  if (a.incumbent) {
    EXPECT_EQ(a.incumbent->objective, b.incumbent->objective);
    EXPECT_EQ(a.incumbent->model, b.incumbent->model);
    EXPECT_EQ(a.incumbent->assignment, b.incumbent->assignment);
  }
  ExpectSameCounters(a.stats, b.stats);
  EXPECT_TRUE(a.trace == b.trace);  // same nodes, same order, same bounds and outcomes
}

/// Fails on a hash-selected quarter of the nodes (first attempt only for half of those), so
/// that retries, engine branching and incumbents from several nodes of a batch all occur.
class FlakyMfs : public toy::MaxFeasibleSubsystem {
 public:
  explicit FlakyMfs(MaxFeasibleSubsystem base) : MaxFeasibleSubsystem(std::move(base)) {}
  Evaluation<double> Evaluate(const Node& node) const {
    const std::uint64_t h = toy::StateHash(node);
    if (h % 4 == 0 && (node.retry_count == 0 || h % 8 == 0)) return {};
    return MaxFeasibleSubsystem::Evaluate(node);
  }
};

template <class P>
void ExpectThreadIndependent(const P& problem, Options options) {
  options.record_trace = true;
  options.num_threads = 1;
  const auto one = Solve(problem, options);
  ASSERT_GT(one.stats.nodes_explored, 1);
  for (int threads : {2, 4}) {
    SCOPED_TRACE("threads " + std::to_string(threads));
    options.num_threads = threads;
    ExpectSameReport(one, Solve(problem, options));
  }
  options.num_threads = 4;
  ExpectSameReport(Solve(problem, options), Solve(problem, options));  // repeatable
}

TEST(Determinism, SameReportForOneTwoAndFourThreads) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 6; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    Options o;
    o.batch_size = 1 + 3 * trial;  // 1 .. 16
    ExpectThreadIndependent(toy::MaxFeasibleSubsystem::Random(14, rng, trial % 2 == 1), o);
    ExpectThreadIndependent(toy::Knapsack::Random(14, rng), o);
  }
}

TEST(Determinism, SameReportWithFailuresAndLimits) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 4; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const FlakyMfs flaky(toy::MaxFeasibleSubsystem::Random(13, rng, true));
    Options o;
    o.batch_size = 5;
    ExpectThreadIndependent(flaky, o);
    o.max_nodes = 17;  // stops mid-batch: the last batch is cut to the limit
    ExpectThreadIndependent(flaky, o);
  }
}

}  // namespace
}  // namespace certigeo::bnb
