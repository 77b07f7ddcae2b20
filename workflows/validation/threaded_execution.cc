#include "workflows/validation/threaded_execution.h"

#include <condition_variable>
#include <deque>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace twinpick::workflows {
namespace {

// What a frame needs of the state: enough for mj_forward to rebuild everything else.
struct FrameState {
  double time = 0.0;
  std::vector<mjtNum> qpos, qvel, act, ctrl, qfrc_applied, xfrc_applied, mocap_pos, mocap_quat;
};

FrameState Capture(const mjModel& m, const mjData& d) {
  FrameState s;
  s.time = d.time;
  s.qpos.assign(d.qpos, d.qpos + m.nq);
  s.qvel.assign(d.qvel, d.qvel + m.nv);
  s.act.assign(d.act, d.act + m.na);
  s.ctrl.assign(d.ctrl, d.ctrl + m.nu);
  s.qfrc_applied.assign(d.qfrc_applied, d.qfrc_applied + m.nv);
  s.xfrc_applied.assign(d.xfrc_applied, d.xfrc_applied + 6 * m.nbody);
  s.mocap_pos.assign(d.mocap_pos, d.mocap_pos + 3 * m.nmocap);
  s.mocap_quat.assign(d.mocap_quat, d.mocap_quat + 4 * m.nmocap);
  return s;
}

void Restore(const mjModel& m, const FrameState& s, mjData& d) {
  d.time = s.time;
  std::copy(s.qpos.begin(), s.qpos.end(), d.qpos);
  std::copy(s.qvel.begin(), s.qvel.end(), d.qvel);
  std::copy(s.act.begin(), s.act.end(), d.act);
  std::copy(s.ctrl.begin(), s.ctrl.end(), d.ctrl);
  std::copy(s.qfrc_applied.begin(), s.qfrc_applied.end(), d.qfrc_applied);
  std::copy(s.xfrc_applied.begin(), s.xfrc_applied.end(), d.xfrc_applied);
  std::copy(s.mocap_pos.begin(), s.mocap_pos.end(), d.mocap_pos);
  std::copy(s.mocap_quat.begin(), s.mocap_quat.end(), d.mocap_quat);
  mj_forward(&m, &d);
}

// Thrown inside the worker's frame callback when the consumer has stopped.
struct ConsumerStopped {};

}  // namespace

twin::ExecutionResult ExecuteWithFramesOnThisThread(const mjModel& m, mjData& d, const twin::CellIndex& idx,
                                                     const JointTrajectory& plan, const twin::ExecutorOptions& options,
                                                     const twin::FrameCallback& on_frame, double frame_period_s,
                                                     int max_waiting_frames) {
  if (!on_frame || frame_period_s <= 0.0) return twin::ExecuteTrajectory(m, d, idx, plan, options);

  // The queue between the physics (producer) and this thread (consumer).
  std::mutex mutex;
  std::condition_variable changed;
  std::deque<FrameState> waiting;
  bool producer_done = false, consumer_stopped = false;
  std::exception_ptr producer_error;
  twin::ExecutionResult result;

  // Physics on the worker: each frame's state is queued (the worker waits while the queue is full).
  std::thread worker([&] {
    try {
      result = twin::ExecuteTrajectory(
          m, d, idx, plan, options,
          [&](const mjData& state) {
            FrameState frame = Capture(m, state);
            std::unique_lock<std::mutex> lock(mutex);
            changed.wait(lock, [&] { return consumer_stopped || static_cast<int>(waiting.size()) < max_waiting_frames; });
            if (consumer_stopped) throw ConsumerStopped{};
            waiting.push_back(std::move(frame));
            changed.notify_all();
          },
          frame_period_s);
    } catch (const ConsumerStopped&) {
      // The consumer's own error is the one reported.
    } catch (...) {
      producer_error = std::current_exception();
    }
    std::lock_guard<std::mutex> lock(mutex);
    producer_done = true;
    changed.notify_all();
  });

  // Frames on this thread, in order, from a snapshot of each state.
  twin::DataPtr snapshot = twin::MakeData(m);
  try {
    for (;;) {
      FrameState frame;
      {
        std::unique_lock<std::mutex> lock(mutex);
        changed.wait(lock, [&] { return producer_done || !waiting.empty(); });
        if (waiting.empty()) break;
        frame = std::move(waiting.front());
        waiting.pop_front();
        changed.notify_all();
      }
      Restore(m, frame, *snapshot);
      on_frame(*snapshot);
    }
  } catch (...) {
    {
      std::lock_guard<std::mutex> lock(mutex);
      consumer_stopped = true;
      changed.notify_all();
    }
    worker.join();
    throw;
  }
  worker.join();
  if (producer_error) std::rethrow_exception(producer_error);
  return result;
}

}  // namespace twinpick::workflows
