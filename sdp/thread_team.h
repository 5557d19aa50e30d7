// certigeo::sdp (internal) — a fixed team of helper threads for the few large dense kernels
// of one solve that split into independent parts (the Cholesky factorization of a large Schur
// complement, the columns of its assembly).
//
// Why not OpenBLAS's own threads: they are process-wide (openblas_set_num_threads), spin for
// ~0.1 s of a core after every threaded call, and the branch and bound runs several solves at
// once from its workers.  So certigeo keeps OpenBLAS single-threaded (ConfigureBlasThreads) and
// splits the work itself, each part a single-threaded BLAS call, on threads that belong to one
// Solver and exist only for problems large enough to gain from them.
#pragma once

#include <atomic>
#include <cmath>
#include <condition_variable>
#include <mutex>
#include <thread>
#include <vector>

namespace certigeo::sdp::internal {

class ThreadTeam {
 public:
  /// A part of the work: called with the part's index t in [0, parts) and the number of parts.
  using Task = void (*)(void* context, int t, int parts);

  /// `threads` >= 1 in all, the caller included (so threads - 1 helpers are started).  If the
  /// system refuses a thread, the team is smaller; size() says how large it is.
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return static_cast<int>(helpers_.size()) + 1; }
  /// True while a Run is in progress (a kernel called from inside a part must not Run again).
  bool Busy() const { return busy_.load(std::memory_order_relaxed); }
  /// Number of Run calls so far (for tests and diagnostics).
  long runs() const { return runs_; }

  /// Runs task(context, t, size()) for every t, t = 0 on the calling thread, and returns when
  /// all parts are done.  No heap allocation.  Not reentrant: one Run at a time per team.
  void Run(Task task, void* context);

 private:
  void HelperLoop(int t);

  std::vector<std::thread> helpers_;
  std::mutex mu_;
  std::condition_variable start_cv_, done_cv_;
  Task task_ = nullptr;
  void* context_ = nullptr;
  long generation_ = 0;
  int pending_ = 0;
  int parts_ = 1;
  bool stop_ = false;
  std::atomic<bool> busy_{false};
  long runs_ = 0;
};

/// Threads a solve may use for its large kernels: `requested` when positive, else the
/// hardware's concurrency (at least 1, at most 16).
int ResolveThreads(int requested);

/// Where part t of `parts` starts when [0, total) is split into equal ranges (part t covers
/// [EvenPartBegin(t), EvenPartBegin(t + 1))).
inline long EvenPartBegin(long total, int t, int parts) { return total * t / parts; }

/// The same for work that grows linearly along the range (item i costs ~i, as the pairs of a
/// triangle): part t starts at total sqrt(t / parts), so the parts cost about the same.
inline long TriangularPartBegin(long total, int t, int parts) {
  if (t <= 0) return 0;
  if (t >= parts) return total;
  return std::lround(static_cast<double>(total) * std::sqrt(static_cast<double>(t) / parts));
}

}  // namespace certigeo::sdp::internal
