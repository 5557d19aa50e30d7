// The solver's helper threads (sdp/thread_team.h): every part of a task runs exactly once per
// Run, on as many threads as the team has, and Run returns only when all parts are done.
#include <atomic>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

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

}  // namespace
}  // namespace certigeo::sdp::internal
