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
  if (n <= 0) return;
  const int team = std::min(std::max(1, threads), n);
  if (team == 1) {
    for (int i = 0; i < n; ++i) task(i);
    return;
  }
  // Every thread takes the next index until none is left; the first failure (by index) is kept.
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  int error_index = n;
  std::exception_ptr error;
  const auto work = [&] {
    for (int i = next++; i < n && !failed.load(std::memory_order_relaxed); i = next++) {
      try {
        task(i);
      } catch (...) {
        const std::lock_guard<std::mutex> lock(error_mutex);
        if (i < error_index) {
          error_index = i;
          error = std::current_exception();
        }
        failed = true;
      }
    }
  };
  std::vector<std::thread> workers;
  workers.reserve(static_cast<size_t>(team - 1));
  for (int t = 1; t < team; ++t) workers.emplace_back(work);
  work();
  for (std::thread& w : workers) w.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace twinpick::planner::parallel
