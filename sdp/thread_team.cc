#include "sdp/thread_team.h"

#include <algorithm>
#include <system_error>

namespace certigeo::sdp::internal {

ThreadTeam::ThreadTeam(int threads) {
  const int helpers = std::max(0, threads - 1);
  helpers_.reserve(static_cast<size_t>(helpers));
  for (int t = 1; t <= helpers; ++t) {
    try {
      helpers_.emplace_back([this, t] { HelperLoop(t); });
    } catch (const std::system_error&) {
      break;  // a smaller team still works
    }
  }
}

ThreadTeam::~ThreadTeam() {
  {
    std::lock_guard<std::mutex> lock(mu_);
    stop_ = true;
  }
  start_cv_.notify_all();
  for (auto& h : helpers_) h.join();
}

void ThreadTeam::Run(Task task, void* context) {
  ++runs_;
  busy_.store(true, std::memory_order_relaxed);
  if (helpers_.empty()) {
    task(context, 0, 1);
    busy_.store(false, std::memory_order_relaxed);
    return;
  }
  {
    std::lock_guard<std::mutex> lock(mu_);
    task_ = task;
    context_ = context;
    pending_ = static_cast<int>(helpers_.size());
    parts_ = size();
    ++generation_;
  }
  start_cv_.notify_all();
  task(context, 0, size());
  std::unique_lock<std::mutex> lock(mu_);
  done_cv_.wait(lock, [this] { return pending_ == 0; });
  busy_.store(false, std::memory_order_relaxed);
}

void ThreadTeam::HelperLoop(int t) {
  long seen = 0;
  for (;;) {
    Task task = nullptr;
    void* context = nullptr;
    int parts = 1;
    {
      std::unique_lock<std::mutex> lock(mu_);
      start_cv_.wait(lock, [&] { return stop_ || generation_ != seen; });
      if (stop_) return;
      seen = generation_;
      task = task_;
      context = context_;
      parts = parts_;
    }
    task(context, t, parts);
    std::lock_guard<std::mutex> lock(mu_);
    if (--pending_ == 0) done_cv_.notify_one();
  }
}

int ResolveThreads(int requested) {
  if (requested > 0) return std::min(requested, 16);
  const unsigned hw = std::thread::hardware_concurrency();
  return std::clamp(static_cast<int>(hw), 1, 16);
}

}  // namespace certigeo::sdp::internal
