// The executor on a worker thread with the frames on the calling thread: the same physics bit for
// bit, every frame in order on the caller's thread with the state of its time, and errors from the
// frame consumer stop the physics and reach the caller.
#include <stdexcept>
#include <thread>

#include <gtest/gtest.h>

#include "tests/validate/crafted_plans.h"
#include "tests/validate/validate_fixture.h"
#include "twin/executor.h"
#include "workflows/validation/threaded_execution.h"

namespace twinpick::testing {
namespace {

twinpick::JointTrajectory OneSecondMove() {
  std::array<double, 7> q1 = Ready();
  q1[0] += 0.4;
  q1[3] += 0.2;
  return QuinticMove(Ready(), q1, 1.0, 0.01);
}

TEST(ThreadedExecution, SamePhysicsAndEveryFrameInOrderOnTheCallingThread) {
  ValidateWorld& w = ValidateWorld::Get();
  const auto plan = OneSecondMove();
  // Direct: the frames' times and the arm's first joint at each.
  std::vector<std::pair<double, double>> direct_frames;
  twin::DataPtr d_direct = twin::MakeData(*w.model);
  mj_forward(w.model.get(), d_direct.get());
  const twin::ExecutionResult direct = twin::ExecuteTrajectory(
      *w.model, *d_direct, w.idx, plan, twin::ExecutorOptions{},
      [&](const mjData& d) { direct_frames.emplace_back(d.time, d.qpos[w.idx.arm_qpos[0]]); }, 1.0 / 30);

  // Threaded, with a slow consumer so that the physics runs ahead and waits.
  std::vector<std::pair<double, double>> threaded_frames;
  const auto caller = std::this_thread::get_id();
  bool all_on_caller = true;
  twin::DataPtr d_threaded = twin::MakeData(*w.model);
  mj_forward(w.model.get(), d_threaded.get());
  const twin::ExecutionResult threaded = workflows::ExecuteWithFramesOnThisThread(
      *w.model, *d_threaded, w.idx, plan, twin::ExecutorOptions{},
      [&](const mjData& d) {
        all_on_caller = all_on_caller && std::this_thread::get_id() == caller;
        threaded_frames.emplace_back(d.time, d.qpos[w.idx.arm_qpos[0]]);
        // The snapshot is after mj_forward: the TCP site is where the joints put it.
        EXPECT_GT(d.site_xpos[3 * w.idx.tcp_site + 2], 0.0);
        std::this_thread::sleep_for(std::chrono::milliseconds(2));
      },
      1.0 / 30, 3);

  EXPECT_TRUE(all_on_caller);
  ASSERT_EQ(threaded_frames.size(), direct_frames.size());
  ASSERT_GT(direct_frames.size(), 25u);
  for (size_t i = 0; i < direct_frames.size(); ++i) {
    EXPECT_EQ(threaded_frames[i].first, direct_frames[i].first) << "frame " << i;
    EXPECT_EQ(threaded_frames[i].second, direct_frames[i].second) << "frame " << i;
  }
  EXPECT_EQ(threaded.steps, direct.steps);
  ASSERT_EQ(threaded.samples.size(), direct.samples.size());
  EXPECT_EQ(threaded.samples.back().q_rad, direct.samples.back().q_rad);
  for (int i = 0; i < w.model->nq; ++i) EXPECT_EQ(d_threaded->qpos[i], d_direct->qpos[i]) << "qpos " << i;
}

TEST(ThreadedExecution, AnErrorInTheFrameConsumerStopsThePhysicsAndIsRethrown) {
  ValidateWorld& w = ValidateWorld::Get();
  twin::DataPtr d = twin::MakeData(*w.model);
  mj_forward(w.model.get(), d.get());
  int frames = 0;
  EXPECT_THROW(workflows::ExecuteWithFramesOnThisThread(
                   *w.model, *d, w.idx, OneSecondMove(), twin::ExecutorOptions{},
                   [&](const mjData&) {
                     if (++frames == 5) throw std::runtime_error("video writer failed");
                   },
                   1.0 / 30, 2),
               std::runtime_error);
  EXPECT_EQ(frames, 5);
  // The physics stopped early: far from the 2.5 s the whole run simulates.
  EXPECT_LT(d->time, 1.0);
}

}  // namespace
}  // namespace twinpick::testing
