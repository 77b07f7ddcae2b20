// The planner's small thread team (planner/parallel/parallel_for.h): every task once, errors by
// index, and the caller's own job in ParallelForBeside.
#include <gtest/gtest.h>

#include <atomic>
#include <mutex>
#include <stdexcept>
#include <thread>
#include <vector>

#include "planner/parallel/parallel_for.h"

namespace twinpick::planner::parallel {
namespace {

TEST(ParallelFor, RunsEveryTaskOnceWhateverTheThreadCount) {
  for (const int threads : {1, 2, 3, 8}) {
    std::vector<std::atomic<int>> runs(50);
    ParallelFor(50, threads, [&](int i) { ++runs[i]; });
    for (int i = 0; i < 50; ++i) EXPECT_EQ(runs[i].load(), 1) << "task " << i << ", " << threads << " threads";
  }
  ParallelFor(0, 2, [](int) { FAIL() << "no task to run"; });
}

TEST(ParallelFor, RethrowsTheLowestFailingIndex) {
  for (const int threads : {1, 2}) {
    try {
      ParallelFor(20, threads, [](int i) {
        if (i == 3 || i == 4) throw std::runtime_error("task " + std::to_string(i));
      });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "task 3");
    }
  }
}

TEST(ParallelForBeside, CallerJobRunsOnTheCallingThreadBesideTheTasks) {
  const std::thread::id caller = std::this_thread::get_id();
  for (const int threads : {1, 2, 3}) {
    std::thread::id job_thread;
    std::vector<std::atomic<int>> runs(12);
    std::atomic<bool> job_done{false};
    ParallelForBeside([&] {
      job_thread = std::this_thread::get_id();
      job_done = true;
    }, 12, threads, [&](int i) { ++runs[i]; });
    EXPECT_TRUE(job_done);
    EXPECT_EQ(job_thread, caller) << threads << " threads";
    for (int i = 0; i < 12; ++i) EXPECT_EQ(runs[i].load(), 1) << "task " << i << ", " << threads << " threads";
  }
}

TEST(ParallelForBeside, OneThreadRunsTheJobFirstThenTheTasksInOrder) {
  std::vector<int> order;
  ParallelForBeside([&] { order.push_back(-1); }, 4, 1, [&](int i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<int>{-1, 0, 1, 2, 3}));
  order.clear();
  ParallelForBeside([&] { order.push_back(-1); }, 0, 2, [&](int i) { order.push_back(i); });
  EXPECT_EQ(order, (std::vector<int>{-1}));
  order.clear();
  ParallelForBeside(nullptr, 2, 2, [&](int i) {
    static std::mutex m;
    const std::lock_guard<std::mutex> lock(m);
    order.push_back(i);
  });
  EXPECT_EQ(order.size(), 2u);
}

TEST(ParallelForBeside, TheCallersErrorWins) {
  for (const int threads : {1, 2}) {
    try {
      ParallelForBeside([] { throw std::runtime_error("caller"); }, 5, threads,
                        [](int i) { if (i == 0) throw std::runtime_error("task 0"); });
      FAIL() << "no exception";
    } catch (const std::runtime_error& e) {
      EXPECT_STREQ(e.what(), "caller") << threads << " threads";
    }
  }
}

}  // namespace
}  // namespace twinpick::planner::parallel
