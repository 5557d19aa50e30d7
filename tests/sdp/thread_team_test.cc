// The solver's helper threads (sdp/thread_team.h): every part of a task runs exactly once per
// Run, on as many threads as the team has, and Run returns only when all parts are done.
#include <atomic>
#include <thread>
#include <vector>

#include <random>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "sdp/dense_la.h"
#include "sdp/thread_team.h"

namespace certigeo::sdp::internal {
namespace {

struct TeamTally {
  std::vector<std::atomic<int>> runs;
  std::atomic<int> bad_parts{0};
  std::atomic<int> on_caller{0};
  std::thread::id caller;
  explicit TeamTally(int n) : runs(static_cast<size_t>(n)) {}
};

void CountTeamPart(void* context, int t, int parts) {
  auto& tally = *static_cast<TeamTally*>(context);
  if (parts != static_cast<int>(tally.runs.size()) || t < 0 || t >= parts) {
    tally.bad_parts.fetch_add(1);
    return;
  }
  if (std::this_thread::get_id() == tally.caller) tally.on_caller.fetch_add(1);
  // Some work, so that a Run returning before its helpers finish would show as a short count.
  volatile double sink = 0.0;
  for (int i = 0; i < 2000 * (t + 1); ++i) sink = sink + 1.0;
  tally.runs[static_cast<size_t>(t)].fetch_add(1);
}

TEST(ThreadTeam, RunsEveryPartOncePerRunAndWaitsForAll) {
  ThreadTeam team(3);
  ASSERT_GE(team.size(), 1);
  ASSERT_LE(team.size(), 3);
  TeamTally tally(team.size());
  tally.caller = std::this_thread::get_id();
  for (int r = 1; r <= 200; ++r) {
    team.Run(CountTeamPart, &tally);
    // Every part of this run has finished when Run returns.
    for (int t = 0; t < team.size(); ++t) ASSERT_EQ(tally.runs[static_cast<size_t>(t)].load(), r);
  }
  EXPECT_EQ(tally.bad_parts.load(), 0);
  // Part 0 runs on the caller, the others on the helpers.
  EXPECT_EQ(tally.on_caller.load(), 200);
}

TEST(ThreadTeam, OneThreadRunsOnTheCaller) {
  ThreadTeam team(1);
  EXPECT_EQ(team.size(), 1);
  TeamTally tally(1);
  tally.caller = std::this_thread::get_id();
  team.Run(CountTeamPart, &tally);
  EXPECT_EQ(tally.runs[0].load(), 1);
  EXPECT_EQ(tally.on_caller.load(), 1);
  EXPECT_EQ(tally.bad_parts.load(), 0);
}

TEST(ThreadTeam, ResolvesTheRequestedCount) {
  EXPECT_EQ(ResolveThreads(1), 1);
  EXPECT_EQ(ResolveThreads(3), 3);
  EXPECT_EQ(ResolveThreads(1000), 16);
  EXPECT_GE(ResolveThreads(0), 1);
  EXPECT_LE(ResolveThreads(0), 16);
}

// Gemm under a ScopedGemmTeam splits large products by columns of C (each part one dgemm):
// every transpose combination, a C with a leading dimension larger than its rows and beta != 0
// must give the unsplit product to round-off, and the scope must end the splitting.
TEST(ThreadTeam, SplitGemmMatchesTheWholeProduct) {
  std::mt19937_64 rng(7);
  std::normal_distribution<double> g;
  auto random = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int j = 0; j < c; ++j) {
      for (int i = 0; i < r; ++i) M(i, j) = g(rng);
    }
    return M;
  };
  ThreadTeam team(2);
  ASSERT_EQ(team.size(), 2) << "the test needs one helper thread";
  const int m = 310, n = 305, k = 300;  // m n k above kTeamGemmMinFlops
  ASSERT_GE(static_cast<double>(m) * n * k, kTeamGemmMinFlops);
  for (const bool ta : {false, true}) {
    for (const bool tb : {false, true}) {
      const Eigen::MatrixXd A = ta ? random(k, m) : random(m, k);
      const Eigen::MatrixXd B = tb ? random(n, k) : random(k, n);
      const int ldc = m + 3;
      const Eigen::MatrixXd C0 = random(ldc, n);
      Eigen::MatrixXd whole = C0, split = C0;
      const long runs_before = team.runs();
      Gemm(ta, tb, m, n, k, 0.5, A.data(), static_cast<int>(A.rows()), B.data(),
           static_cast<int>(B.rows()), -1.5, whole.data(), ldc);
      EXPECT_EQ(team.runs(), runs_before);  // no scope: not split
      {
        const ScopedGemmTeam scope(&team);
        Gemm(ta, tb, m, n, k, 0.5, A.data(), static_cast<int>(A.rows()), B.data(),
             static_cast<int>(B.rows()), -1.5, split.data(), ldc);
      }
      EXPECT_EQ(team.runs(), runs_before + 1);  // split over the team
      const Eigen::MatrixXd expected =
          0.5 * (ta ? Eigen::MatrixXd(A.transpose()) : A) * (tb ? Eigen::MatrixXd(B.transpose()) : B) -
          1.5 * C0.topRows(m);
      const std::string label = std::string(ta ? "T" : "N") + (tb ? "T" : "N");
      EXPECT_LE((split.topRows(m) - whole.topRows(m)).norm(), 1e-13 * whole.norm()) << label;
      EXPECT_LE((split.topRows(m) - expected).norm(), 1e-12 * expected.norm()) << label;
      // Rows m.. of C are outside the product and must be left as they were.
      EXPECT_EQ((split.bottomRows(3) - C0.bottomRows(3)).cwiseAbs().maxCoeff(), 0.0) << label;
    }
  }
  // Outside the scope, and inside a running task, Gemm does not use the team (a nested Run
  // would deadlock): both complete.
  struct Ctx {
    Eigen::MatrixXd A, C;
  } ctx{random(m, m), Eigen::MatrixXd::Zero(m, m)};
  const ScopedGemmTeam scope(&team);
  const long runs_before = team.runs();
  team.Run(
      [](void* c, int t, int) {
        auto& x = *static_cast<Ctx*>(c);
        if (t == 0) Gemm(false, false, 1.0, x.A, x.A, 0.0, &x.C);
      },
      &ctx);
  EXPECT_LE((ctx.C - ctx.A * ctx.A).norm(), 1e-12 * ctx.C.norm());
  EXPECT_EQ(team.runs(), runs_before + 1);  // only the task itself
}

}  // namespace
}  // namespace certigeo::sdp::internal
