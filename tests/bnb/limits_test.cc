// Anytime behaviour: node and time limits, abort, gap tolerances, infeasibility.
#include <chrono>
#include <random>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include "bnb/branch_and_bound.h"
#include "tests/bnb/toy_problems.h"

namespace certigeo::bnb {
namespace {

/// MFS with a nearly useless bound (#One) and a first-free branching rule: a big tree.
/// Optionally sleeps in every Evaluate, to test the time limit.
class WeakMfs : public toy::MaxFeasibleSubsystem {
 public:
  WeakMfs(MaxFeasibleSubsystem base, int sleep_ms)
      : MaxFeasibleSubsystem(std::move(base)), sleep_ms_(sleep_ms) {}
  Evaluation<double> Evaluate(const Node& node) const {
    if (sleep_ms_ > 0) std::this_thread::sleep_for(std::chrono::milliseconds(sleep_ms_));
    Evaluation<double> e = MaxFeasibleSubsystem::Evaluate(node);
    if (e.status == BoundStatus::Valid) {
      e.lower_bound = CountState(node, Fix::One);
      e.branch_var = FirstFree(node);
    }
    return e;
  }

 private:
  int sleep_ms_;
};

/// Valid bound 0 everywhere except at leaves, which are all infeasible.
class InfeasibleLeaves {
 public:
  using Model = int;
  explicit InfeasibleLeaves(int n) : n_(n) {}
  int NumBinaries() const { return n_; }
  Evaluation<int> Evaluate(const Node& node) const {
    Evaluation<int> e;
    e.status = FirstFree(node) < 0 ? BoundStatus::Infeasible : BoundStatus::Valid;
    e.lower_bound = 0.0;
    e.branch_var = FirstFree(node);
    return e;
  }

 private:
  int n_;
};

/// Preprocessing that proves z_0 = 0 and z_0 = 1 at once.
class ContradictoryPreprocess : public InfeasibleLeaves {
 public:
  using InfeasibleLeaves::InfeasibleLeaves;
  std::vector<Fixing> Preprocess(double) const { return {{0, Fix::One}, {0, Fix::Zero}}; }
};

template <class Model>
void ExpectValidAnytimeResult(const Report<Model>& r, double optimum) {
  EXPECT_LE(r.lower_bound, optimum);
  ASSERT_TRUE(r.incumbent.has_value());
  EXPECT_GE(r.upper_bound, optimum);
  EXPECT_EQ(r.upper_bound, r.incumbent->objective);
  EXPECT_GT(r.open_nodes, 0);
  toy::ExpectCounterIdentities(r);
}

TEST(Limits, NodeLimitReturnsIncumbentAndValidBound) {
  std::mt19937_64 rng(toy::TestSeed());
  for (int trial = 0; trial < 10; ++trial) {
    const auto base = toy::MaxFeasibleSubsystem::Random(14, rng);
    const WeakMfs problem(base, 0);
    Options o;
    o.num_threads = 2;
    o.batch_size = 4;
    o.max_nodes = 10 + trial;
    const auto r = Solve(problem, o);
    ASSERT_EQ(r.status, Status::NodeLimit) << r.BriefReport();
    EXPECT_EQ(r.stats.nodes_explored, o.max_nodes);
    ExpectValidAnytimeResult(r, base.BruteForce());
  }
}

TEST(Limits, TimeLimitIsRespected) {
  std::mt19937_64 rng(toy::TestSeed());
  const auto base = toy::MaxFeasibleSubsystem::Random(14, rng);
  const WeakMfs problem(base, /*sleep_ms=*/3);
  Options o;
  o.num_threads = 2;
  o.batch_size = 8;
  o.time_limit_s = 0.15;
  const auto t0 = std::chrono::steady_clock::now();
  const auto r = Solve(problem, o);
  const double wall = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  ASSERT_EQ(r.status, Status::TimeLimit) << r.BriefReport();
  // Overrun: at most one Evaluate per thread plus bookkeeping.
  EXPECT_LT(wall, o.time_limit_s + 0.05);
  EXPECT_GE(wall, o.time_limit_s);
  EXPECT_GT(r.stats.nodes_explored, 5);
  ExpectValidAnytimeResult(r, base.BruteForce());
}

TEST(Limits, ProgressCallbackCanAbort) {
  std::mt19937_64 rng(toy::TestSeed());
  const auto base = toy::MaxFeasibleSubsystem::Random(14, rng);
  Options o;
  o.num_threads = 1;
  o.batch_size = 2;
  o.progress_interval_s = 0.0;
  int calls = 0;
  o.progress = [&](const Progress& p) {
    EXPECT_EQ(p.stats.batches, calls + 1);
    EXPECT_LE(p.lower_bound, p.upper_bound);
    return ++calls < 3;
  };
  const auto r = Solve(WeakMfs(base, 0), o);
  EXPECT_EQ(r.status, Status::Aborted);
  EXPECT_EQ(calls, 3);
  EXPECT_EQ(r.stats.nodes_explored, 5);  // batches of 1 (the root), 2 and 2
  ExpectValidAnytimeResult(r, base.BruteForce());
}

TEST(Limits, GapTolerancesStopEarlyWithValidBounds) {
  std::mt19937_64 rng(toy::TestSeed());
  int early = 0;
  for (int trial = 0; trial < 20; ++trial) {
    SCOPED_TRACE("trial " + std::to_string(trial));
    const auto knapsack = toy::Knapsack::Random(14, rng);
    const double optimum = knapsack.BruteForce();
    Options o;
    o.num_threads = 1;
    const auto exact = Solve(knapsack, o);
    o.rel_gap = 0.05;
    const auto r = Solve(knapsack, o);
    ASSERT_TRUE(r.status == Status::GapReached || r.status == Status::Optimal) << r.BriefReport();
    EXPECT_LE(r.lower_bound, optimum + 1e-9);  // sums in another order: round-off
    EXPECT_GE(r.upper_bound, optimum - 1e-9);
    EXPECT_LE(r.rel_gap, o.rel_gap + 1e-12);
    EXPECT_LE(r.stats.nodes_explored, exact.stats.nodes_explored);
    early += r.status == Status::GapReached;
    toy::ExpectCounterIdentities(r);

    const WeakMfs mfs(toy::MaxFeasibleSubsystem::Random(12, rng), 0);
    Options a;
    a.abs_gap = 2.0;
    const auto m = Solve(mfs, a);
    ASSERT_TRUE(m.status == Status::GapReached || m.status == Status::Optimal);
    EXPECT_LE(m.gap, 2.0);
    EXPECT_LE(m.lower_bound, mfs.BruteForce());
    EXPECT_GE(m.upper_bound, mfs.BruteForce());
    early += m.status == Status::GapReached;
  }
  EXPECT_GT(early, 0);
}

TEST(Limits, InfeasibleProblems) {
  const auto r = Solve(InfeasibleLeaves(4), Options{});
  EXPECT_EQ(r.status, Status::Infeasible);
  EXPECT_EQ(r.stats.nodes_explored, 31);
  EXPECT_EQ(r.stats.nodes_infeasible, 16);
  EXPECT_EQ(r.lower_bound, toy::kInfinity);
  EXPECT_EQ(r.upper_bound, toy::kInfinity);
  EXPECT_EQ(r.gap, 0.0);
  toy::ExpectCounterIdentities(r);

  const auto p = Solve(ContradictoryPreprocess(3), Options{});
  EXPECT_EQ(p.status, Status::Infeasible);
  EXPECT_EQ(p.stats.nodes_explored, 0);

  // A caller's incumbent turns "nothing better exists" into optimality of that incumbent.
  Incumbent<int> given{5.0, 7, std::vector<std::uint8_t>(3, 0)};
  const auto g = Solve(ContradictoryPreprocess(3), Options{}, given);
  EXPECT_EQ(g.status, Status::Optimal);
  EXPECT_EQ(g.incumbent->model, 7);
}

}  // namespace
}  // namespace certigeo::bnb
