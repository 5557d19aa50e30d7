// Numerical failures and malformed module output: never pruned by an unproven bound, counted,
// retried, branched; unresolvable failures end in NumericalTrouble, never Optimal.
#include <random>
#include <vector>

#include <gtest/gtest.h>

#include "bnb/branch_and_bound.h"
#include "tests/bnb/toy_problems.h"

namespace certigeo::bnb {
namespace {

/// Fails when StateHash % modulus == 0 and retry_count < attempts_to_fail (on leaves only when
/// fail_leaves).  A failed evaluation carries a bogus bound and no incumbent or branching variable.
class FailingMfs : public toy::MaxFeasibleSubsystem {
 public:
  FailingMfs(MaxFeasibleSubsystem base, std::uint64_t modulus, int attempts_to_fail,
             bool fail_leaves)
      : MaxFeasibleSubsystem(std::move(base)),
        modulus_(modulus),
        attempts_(attempts_to_fail),
        fail_leaves_(fail_leaves) {}
  Evaluation<double> Evaluate(const Node& node) const {
    const bool leaf = FirstFree(node) < 0;
    if (toy::StateHash(node) % modulus_ == 0 && node.retry_count < attempts_ &&
        (fail_leaves_ || !leaf)) {
      Evaluation<double> failed;  // status Failed: the bound below must be ignored
      failed.lower_bound = 1e9;
      return failed;
    }
    return MaxFeasibleSubsystem::Evaluate(node);
  }

 private:
  std::uint64_t modulus_;
  int attempts_;
  bool fail_leaves_;
};

/// Every evaluation fails: nothing is ever proven.
class AlwaysFails {
 public:
  using Model = int;
  explicit AlwaysFails(int n) : n_(n) {}
  int NumBinaries() const { return n_; }
  Evaluation<int> Evaluate(const Node&) const { return {}; }

 private:
  int n_;
};

/// Garbage on some nodes: NaN bounds, out-of-range branching variables and fixings, malformed
/// incumbents, "resolved" claims without incumbent.  The engine must shrug all of it off.
class MisbehavingMfs : public toy::MaxFeasibleSubsystem {
 public:
  explicit MisbehavingMfs(MaxFeasibleSubsystem base) : MaxFeasibleSubsystem(std::move(base)) {}
  Evaluation<double> Evaluate(const Node& node) const {
    Evaluation<double> e = MaxFeasibleSubsystem::Evaluate(node);
    const std::uint64_t h = toy::StateHash(node);
    if (h % 5 == 0) e.lower_bound = std::numeric_limits<double>::quiet_NaN();
    if (h % 7 == 1) e.branch_var = NumBinaries() + 3;
    if (h % 7 == 2) e.implied.push_back({-1, Fix::One});
    if (h % 7 == 3 && e.incumbent) e.incumbent->assignment.pop_back();
    if (h % 7 == 4) e.incumbent.reset(), e.branch_var = -1;  // unverifiable "resolved"
    return e;
  }
};

Options TraceOptions(int batch = 3) {
  Options o;
  o.num_threads = 2;
  o.batch_size = batch;
  o.record_trace = true;
  return o;
}

TEST(Failures, RetriedFailuresAreCountedAndRecovered) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto base = toy::MaxFeasibleSubsystem::Random(6 + trial % 8, rng);
    // The retry succeeds.
    const FailingMfs problem(base, 3, /*attempts_to_fail=*/1, /*fail_leaves=*/true);
    const auto r = Solve(problem, TraceOptions());
    ASSERT_EQ(r.status, Status::Optimal) << r.BriefReport();
    EXPECT_EQ(r.upper_bound, base.BruteForce());
    EXPECT_EQ(r.stats.failed_nodes, 0);
    EXPECT_EQ(r.stats.retries, r.stats.numerical_failures);
    toy::ExpectCounterIdentities(r);
  }
}

TEST(Failures, FailedNodesKeepTheParentBoundAndAreBranched) {
  std::mt19937_64 rng(toy::TestSeed());
  std::int64_t failed = 0;
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto base = toy::MaxFeasibleSubsystem::Random(6 + trial % 9, rng);
    const FailingMfs problem(base, 3, /*attempts_to_fail=*/1000, /*fail_leaves=*/false);
    for (int max_retries : {0, 1, 2}) {
      Options o = TraceOptions();
      o.max_retries = max_retries;
      const auto r = Solve(problem, o);
      ASSERT_EQ(r.status, Status::Optimal) << r.BriefReport();
      EXPECT_EQ(r.upper_bound, base.BruteForce());
      toy::ExpectCounterIdentities(r);
      EXPECT_EQ(r.stats.numerical_failures, (max_retries + 1) * r.stats.failed_nodes);
      EXPECT_EQ(r.stats.retries, max_retries * r.stats.failed_nodes);
      EXPECT_EQ(r.stats.failed_nodes_unresolved, 0);  // leaves never fail here
      std::int64_t seen = 0;
      for (const TraceEntry& t : r.trace) {
        if (!t.failed) continue;
        ++seen;
        EXPECT_EQ(t.evaluations, max_retries + 1);
        EXPECT_EQ(t.bound, t.inherited_bound);  // no bound it did not have
        // Pruned only if its inherited bound already reached the (final) incumbent.
        if (t.outcome != Outcome::Branched) {
          EXPECT_GE(t.bound, r.upper_bound - 1e-9);
        }
      }
      EXPECT_EQ(seen, r.stats.failed_nodes);
      EXPECT_LE(r.stats.failed_nodes_branched, r.stats.engine_branch_choices);
      failed += r.stats.failed_nodes_branched;
    }
  }
  EXPECT_GT(failed, 50);
}

TEST(Failures, FailingLeavesMakeNumericalTrouble) {
  std::mt19937_64 rng(toy::TestSeed());
  int trouble = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const auto base = toy::MaxFeasibleSubsystem::Random(8, rng);
    const FailingMfs problem(base, 2, 1000, /*fail_leaves=*/true);
    const auto r = Solve(problem, TraceOptions());
    SCOPED_TRACE(r.BriefReport());
    toy::ExpectCounterIdentities(r);
    const double optimum = base.BruteForce();
    EXPECT_LE(r.lower_bound, optimum);
    if (r.incumbent) {
      EXPECT_GE(r.upper_bound, optimum);
    }
    if (r.stats.failed_nodes_unresolved > 0 && r.lower_bound < r.upper_bound - 1e-9) {
      EXPECT_EQ(r.status, Status::NumericalTrouble);
      ++trouble;
    } else {
      EXPECT_EQ(r.status, Status::Optimal);
      EXPECT_EQ(r.upper_bound, optimum);
    }
  }
  EXPECT_GT(trouble, 0);
}

TEST(Failures, ModuleThatAlwaysFailsIsNeverOptimal) {
  for (int n : {0, 1, 3}) {
    SCOPED_TRACE("n " + std::to_string(n));
    const AlwaysFails problem(n);
    const auto r = Solve(problem, TraceOptions());
    EXPECT_EQ(r.status, Status::NumericalTrouble);
    EXPECT_EQ(r.lower_bound, -toy::kInfinity);
    EXPECT_FALSE(r.incumbent.has_value());
    EXPECT_EQ(r.stats.nodes_unresolved, 1 << n);  // every leaf
    EXPECT_EQ(r.stats.failed_nodes, (2 << n) - 1);
    EXPECT_EQ(r.stats.numerical_failures, 2 * r.stats.failed_nodes);  // one retry each
    toy::ExpectCounterIdentities(r);

    // With an incumbent the unresolved leaves still block any optimality claim.
    Incumbent<int> given{1.0, 0, std::vector<std::uint8_t>(n, 0)};
    const auto g = Solve(problem, TraceOptions(), given);
    EXPECT_EQ(g.status, Status::NumericalTrouble);
    EXPECT_EQ(g.upper_bound, 1.0);
    EXPECT_EQ(g.lower_bound, -toy::kInfinity);
  }
}

TEST(Failures, MalformedModuleOutputIsIgnoredSafely) {
  std::mt19937_64 rng(toy::TestSeed());
  std::int64_t violations = 0, engine_choices = 0;
  for (int trial = 0; trial < 30; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto base = toy::MaxFeasibleSubsystem::Random(6 + trial % 9, rng);
    const auto r = Solve(MisbehavingMfs(base), TraceOptions());
    ASSERT_EQ(r.status, Status::Optimal) << r.BriefReport();
    EXPECT_EQ(r.upper_bound, base.BruteForce());
    toy::ExpectCounterIdentities(r);
    violations += r.stats.contract_violations;
    engine_choices += r.stats.engine_branch_choices;
  }
  EXPECT_GT(violations, 0);
  EXPECT_GT(engine_choices, 0);
}

}  // namespace
}  // namespace certigeo::bnb
