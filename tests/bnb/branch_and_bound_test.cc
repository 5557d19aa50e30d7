// End-to-end engine tests on toy modules, checked against brute-force enumeration.
#include "bnb/branch_and_bound.h"

#include <cmath>
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "tests/bnb/toy_problems.h"

namespace certigeo::bnb {
namespace {

using toy::Knapsack;
using toy::MaxFeasibleSubsystem;
using toy::MfsWithCombinatorial;
using toy::MfsWithPreprocess;

Options TestOptions(int threads = 1, int batch = 4) {
  Options o;
  o.num_threads = threads;
  o.batch_size = batch;
  o.record_trace = true;
  return o;
}

/// Everything a finished exact solve must satisfy, for any module with f = Objective().
template <class P>
void ExpectSolvedExactly(const P& problem, const Report<double>& r, double optimum) {
  ASSERT_EQ(r.status, Status::Optimal) << r.BriefReport();
  ASSERT_TRUE(r.incumbent.has_value());
  // Optimal means LB >= UB - optimality_tol (1e-9); pruning may leave exactly that gap.
  EXPECT_NEAR(r.upper_bound, optimum, 1e-12);
  EXPECT_NEAR(r.lower_bound, optimum, 2e-9);
  EXPECT_LE(r.lower_bound, optimum + 1e-12);
  EXPECT_LE(r.gap, 2e-9);
  // The incumbent is what it claims to be.
  EXPECT_NEAR(problem.Objective(r.incumbent->assignment), r.incumbent->objective, 1e-9);
  EXPECT_EQ(r.open_nodes, 0);
  EXPECT_EQ(r.stats.nodes_unresolved, 0);
  toy::ExpectCounterIdentities(r);
}

TEST(BranchAndBound, MaxFeasibleSubsystemMatchesBruteForce) {
  std::mt19937_64 rng(toy::TestSeed());
  std::int64_t branched = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 4 + trial % 11;  // 4..14
    const auto problem = MaxFeasibleSubsystem::Random(n, rng);
    const double optimum = problem.BruteForce();
    const auto r = Solve(problem, TestOptions());
    SCOPED_TRACE("trial " + std::to_string(trial) + ", n " + std::to_string(n));
    ExpectSolvedExactly(problem, r, optimum);
    EXPECT_EQ(r.lower_bound, std::floor(r.lower_bound));  // integral objective
    branched += r.stats.nodes_branched;
  }
  EXPECT_GT(branched, 200);  // the instances really need a search tree
}

TEST(BranchAndBound, PropagationAndPreprocessingKeepTheOptimum) {
  std::mt19937_64 rng(toy::TestSeed());
  std::int64_t propagated = 0, preprocessed = 0, comb_pruned = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 6 + trial % 9;
    const auto plain = MaxFeasibleSubsystem::Random(n, rng, /*propagate=*/true);
    const double optimum = plain.BruteForce();
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto r1 = Solve(plain, TestOptions());
    ExpectSolvedExactly(plain, r1, optimum);
    propagated += r1.stats.fixings_propagation;

    // Preprocessing needs a cutoff to bite: start from a poor incumbent (remove everything).
    const MfsWithPreprocess pre(plain);
    Incumbent<double> all_out{static_cast<double>(n), 0.0, std::vector<std::uint8_t>(n, 1)};
    const auto r2 = Solve(pre, TestOptions(), all_out);
    ExpectSolvedExactly(pre, r2, optimum);
    preprocessed += r2.stats.fixings_preprocess;

    const MfsWithCombinatorial comb(plain);
    const auto r3 = Solve(comb, TestOptions());
    ExpectSolvedExactly(comb, r3, optimum);
    comb_pruned += r3.stats.nodes_pruned_by_combinatorial;
  }
  EXPECT_GT(propagated, 0);
  EXPECT_GT(preprocessed, 0);
  EXPECT_GT(comb_pruned, 0);
}

TEST(BranchAndBound, KnapsackMatchesBruteForce) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 4 + trial % 11;
    const auto problem = Knapsack::Random(n, rng);
    const double optimum = problem.BruteForce();
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto r = Solve(problem, TestOptions(1, 1 + trial % 5));
    ExpectSolvedExactly(problem, r, optimum);
  }
}

TEST(BranchAndBound, BestFirstOrderAndMonotoneBounds) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 20; ++trial) {
    const auto problem = Knapsack::Random(12, rng);
    const double optimum = problem.BruteForce();
    for (int batch : {1, 3}) {
      Options o = TestOptions(1, batch);
      o.progress_interval_s = 0.0;
      std::vector<double> lbs, ubs;
      o.progress = [&](const Progress& p) {
        lbs.push_back(p.lower_bound);
        ubs.push_back(p.upper_bound);
        return true;
      };
      const auto r = Solve(problem, o);
      ASSERT_EQ(r.status, Status::Optimal);
      // Popped bounds never decrease (batch 1), or at least the first of each batch (batch 3).
      double last = -toy::kInfinity;
      std::int64_t last_batch = -1;
      for (const TraceEntry& t : r.trace) {
        EXPECT_GE(t.bound, t.inherited_bound);  // a node is never weaker than its parent
        if (batch == 1 || t.batch != last_batch) {
          EXPECT_GE(t.inherited_bound, last);
          last = t.inherited_bound;
        }
        last_batch = t.batch;
      }
      ASSERT_FALSE(lbs.empty());
      for (std::size_t i = 0; i < lbs.size(); ++i) {
        EXPECT_LE(lbs[i], optimum + 1e-9);
        EXPECT_GE(ubs[i], optimum - 1e-9);  // the incumbent never beats the true optimum
        if (i > 0) {
          EXPECT_GE(lbs[i], lbs[i - 1]);
          EXPECT_LE(ubs[i], ubs[i - 1]);
        }
      }
    }
  }
}

TEST(BranchAndBound, PruningAccountsForEveryNode) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 10; ++trial) {
    const auto problem = MaxFeasibleSubsystem::Random(13, rng);
    for (int batch : {1, 2}) {
      const auto r = Solve(problem, TestOptions(1, batch));
      ASSERT_EQ(r.status, Status::Optimal);
      toy::ExpectCounterIdentities(r);
      // Each branched node created 2 children (no propagation here); plus the root.
      EXPECT_EQ(r.stats.nodes_created, 1 + 2 * r.stats.nodes_branched);
      EXPECT_EQ(r.stats.numerical_failures, 0);
      EXPECT_EQ(r.stats.contract_violations, 0);
      EXPECT_GT(r.stats.nodes_pruned_by_bound + r.stats.nodes_pruned_in_queue, 0);
      for (const TraceEntry& t : r.trace) {
        if (t.outcome == Outcome::Pruned) {
          EXPECT_GE(t.bound, r.upper_bound - 1e-9);
        }
        // Strict best first never pops a node whose bound exceeds the optimum: the optimum's
        // subtree would come first.
        if (batch == 1) {
          EXPECT_LE(t.inherited_bound, r.upper_bound);
        }
      }
    }
  }
}

/// f(z) = #ones, feasible iff z0 = 1 and z3 = 0 (n = 4): optimum 1 at z = 1000.  It proves
/// "z0 = One" where z0 is already Zero (a contradiction closing the node) and "z3 = Zero" on the
/// very variable it asks to branch on (the engine then re-evaluates a single child).
class PropagatingToy {
 public:
  using Model = int;
  static constexpr bool kIntegralObjective = true;
  int NumBinaries() const { return 4; }
  Evaluation<int> Evaluate(const Node& node) const {
    Evaluation<int> e;
    e.status = BoundStatus::Valid;
    e.lower_bound = CountState(node, Fix::One);
    if (node.state[3] == Fix::One) {
      e.status = BoundStatus::Infeasible;
    } else if (node.state[0] == Fix::Zero) {
      e.implied = {{0, Fix::One}};
    } else if (node.state[0] == Fix::Free) {
      e.branch_var = 0;
    } else if (node.state[3] == Fix::Free) {
      e.branch_var = 3;
      e.implied = {{3, Fix::Zero}};
    } else if (FirstFree(node) >= 0) {
      e.branch_var = FirstFree(node);
    } else {
      Incumbent<int> inc;
      for (Fix f : node.state) inc.assignment.push_back(f == Fix::One ? 1 : 0);
      inc.objective = e.lower_bound;
      e.incumbent = inc;
    }
    return e;
  }
};

TEST(BranchAndBound, ImpliedFixingsCloseOrNarrowNodes) {
  const auto r = Solve(PropagatingToy{}, TestOptions(1, 1));
  ASSERT_EQ(r.status, Status::Optimal) << r.BriefReport();
  EXPECT_EQ(r.upper_bound, 1.0);
  EXPECT_EQ(r.incumbent->assignment, (std::vector<std::uint8_t>{1, 0, 0, 0}));
  EXPECT_EQ(r.stats.propagation_conflicts, 1);
  EXPECT_EQ(r.stats.fixings_propagation, 1);
  ASSERT_GE(r.trace.size(), 3u);
  EXPECT_EQ(r.trace[1].outcome, Outcome::Infeasible);  // z0 = 0 contradicts "z0 = 1"
  EXPECT_EQ(r.trace[2].outcome, Outcome::Branched);    // z0 = 1: single child with z3 = 0
  EXPECT_EQ(r.trace[2].branch_var, -1);
  std::int64_t two_children = 0, one_child = 0;
  for (const TraceEntry& t : r.trace) {
    if (t.outcome == Outcome::Branched) ++(t.branch_var >= 0 ? two_children : one_child);
  }
  EXPECT_EQ(one_child, 1);
  EXPECT_EQ(r.stats.nodes_created, 1 + 2 * two_children + one_child);
  toy::ExpectCounterIdentities(r);
}

TEST(BranchAndBound, InitialIncumbentIsKeptWhenOptimal) {
  // Two constraints x <= -0.5 and x >= 0.5: exactly one must go.
  const MaxFeasibleSubsystem problem({1.0, -1.0}, {-0.5, -0.5}, false);
  Incumbent<double> given{1.0, 42.0, {0, 1}};
  const auto r = Solve(problem, TestOptions(), given);
  ASSERT_EQ(r.status, Status::Optimal);
  EXPECT_EQ(r.upper_bound, 1.0);
  EXPECT_EQ(r.incumbent->model, 42.0);  // only strictly better incumbents replace it
}

TEST(BranchAndBound, ZeroBinaries) {
  const MaxFeasibleSubsystem problem({}, {}, false);
  const auto r = Solve(problem, TestOptions());
  EXPECT_EQ(r.status, Status::Optimal);
  EXPECT_EQ(r.upper_bound, 0.0);
  EXPECT_EQ(r.stats.nodes_explored, 1);
}

}  // namespace
}  // namespace certigeo::bnb
