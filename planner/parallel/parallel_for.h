#pragma once
// Run n independent tasks task(i), i = 0..n-1, on a small fixed set of threads (the calling thread
// plus threads - 1 workers started for the call). Each task writes only its own outputs, so the
// results are the same whatever the thread count; tasks are taken in index order. An exception
// thrown by a task stops the remaining ones and is rethrown in the caller (the lowest index
// wins, so the error does not depend on the thread count either).
#include <functional>

namespace twinpick::planner::parallel {

// Threads to use for `requested`: requested >= 1 as given, 0 = the machine's cores (at least 1).
int ResolveThreads(int requested);

// threads <= 1 (or n <= 1) runs everything on the calling thread.
void ParallelFor(int n, int threads, const std::function<void(int i)>& task);

// As ParallelFor, with one more job for the calling thread: it runs caller_task first while the
// workers start on the tasks, then takes tasks too (one thread: caller_task, then the tasks in
// order). For work that wants the caller's warm thread state (LibTorch's). An exception from
// caller_task wins over the tasks'.
void ParallelForBeside(const std::function<void()>& caller_task, int n, int threads,
                       const std::function<void(int i)>& task);

}  // namespace twinpick::planner::parallel
