// A per-call thread team over an atomic task counter (see parallel_for.h).
#include "planner/parallel/parallel_for.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace twinpick::planner::parallel {

int ResolveThreads(int requested) {
  if (requested >= 1) return requested;
  return std::max(1u, std::thread::hardware_concurrency());
}

void ParallelFor(int n, int threads, const std::function<void(int i)>& task) {
  ParallelForBeside(nullptr, n, threads, task);
}

void ParallelForBeside(const std::function<void()>& caller_task, int n, int threads,
                       const std::function<void(int i)>& task) {
  n = std::max(0, n);
  // Threads: one per task, and the caller's job counts as one more.
  const int team = std::min(std::max(1, threads), n + (caller_task ? 1 : 0));
  if (team <= 1) {
    if (caller_task) caller_task();
    for (int i = 0; i < n; ++i) task(i);
    return;
  }
  // Every thread takes the next index until none is left; the first failure (by index, the
  // caller's job as -1) is kept.
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  int error_index = n;
  std::exception_ptr error;
  const auto fail = [&](int i) {
    const std::lock_guard<std::mutex> lock(error_mutex);
    if (i < error_index) {
      error_index = i;
      error = std::current_exception();
    }
    failed = true;
  };
  const auto work = [&] {
    for (int i = next++; i < n && !failed.load(std::memory_order_relaxed); i = next++) {
      try {
        task(i);
      } catch (...) {
        fail(i);
      }
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(team - 1));
  for (int t = 1; t < team; ++t) workers.emplace_back(work);
  if (caller_task) {
    try {
      caller_task();
    } catch (...) {
      fail(-1);
    }
  }
  work();
  for (std::thread& w : workers) w.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace twinpick::planner::parallel
