#include "bnb/thread_pool.h"

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

namespace certigeo::bnb {
namespace {

TEST(ThreadPool, RunsEveryIndexExactlyOnce) {
  for (int threads : {1, 2, 4}) {
    ThreadPool pool(threads);
    EXPECT_EQ(pool.NumThreads(), threads);
    for (int round = 0; round < 50; ++round) {
      for (int n : {0, 1, 3, 37}) {
        std::vector<std::atomic<int>> hits(n);
        pool.ParallelFor(n, [&](int i) { hits[i].fetch_add(1); });
        for (int i = 0; i < n; ++i) ASSERT_EQ(hits[i].load(), 1) << threads << " " << n;
      }
    }
  }
}

TEST(ThreadPool, UsesSeveralThreads) {
  ThreadPool pool(3);
  std::atomic<int> arrived{0};
  std::atomic<bool> all_met{true};
  pool.ParallelFor(3, [&](int) {
    ++arrived;
    // Wait (bounded, so a serial pool fails instead of hanging) until all three run at once.
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(5);
    while (arrived.load() < 3) {
      if (std::chrono::steady_clock::now() > give_up) {
        all_met = false;
        return;
      }
      std::this_thread::yield();
    }
  });
  EXPECT_TRUE(all_met.load());
}

TEST(ThreadPool, ZeroMeansHardwareConcurrency) {
  EXPECT_GE(ThreadPool::ResolveThreadCount(0), 1);
  EXPECT_EQ(ThreadPool::ResolveThreadCount(5), 5);
}

}  // namespace
}  // namespace certigeo::bnb
