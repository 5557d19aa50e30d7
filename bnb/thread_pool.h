// certigeo::bnb — a minimal fork-join thread pool for evaluating one batch of nodes.
//
// ParallelFor(n, fn) runs fn(0..n-1), each index exactly once, on the pool's workers and the
// calling thread, and returns when all have finished.  Which thread runs which index is
// unspecified, so fn must make the result independent of it (the engine writes result i into
// slot i).  fn must not throw: wrap the body and store the exception instead.
#pragma once

#include <condition_variable>
#include <cstdint>
#include <functional>
#include <mutex>
#include <thread>
#include <vector>

namespace certigeo::bnb {

class ThreadPool {
 public:
  /// `num_threads` counts the caller: 1 = no worker thread; 0 = hardware concurrency.
  explicit ThreadPool(int num_threads);
  ~ThreadPool();
  ThreadPool(const ThreadPool&) = delete;
  ThreadPool& operator=(const ThreadPool&) = delete;

  int NumThreads() const { return static_cast<int>(workers_.size()) + 1; }
  /// Not reentrant: call from one thread at a time.
  void ParallelFor(int n, const std::function<void(int)>& fn);

  /// Resolves 0 to std::thread::hardware_concurrency() (at least 1).
  static int ResolveThreadCount(int num_threads);

 private:
  void WorkerLoop();
  /// Runs indices from the shared counter until none is left.
  void RunTasks(const std::function<void(int)>& fn, int n);

  std::vector<std::thread> workers_;
  std::mutex mutex_;
  std::condition_variable work_cv_;
  std::condition_variable done_cv_;
  const std::function<void(int)>* fn_ = nullptr;  // guarded by mutex_
  int n_ = 0;                                     // guarded by mutex_
  int next_index_ = 0;                            // guarded by mutex_
  int busy_workers_ = 0;                          // guarded by mutex_
  std::uint64_t generation_ = 0;                  // guarded by mutex_
  bool stop_ = false;                             // guarded by mutex_
};

}  // namespace certigeo::bnb
