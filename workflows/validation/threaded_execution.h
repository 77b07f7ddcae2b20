#pragma once
// The executor on a worker thread while the calling thread consumes its frames: a recorded run
// renders (on the thread that holds the GL context) while the physics of the next frames runs on
// the other core. The physics and its result are the same as ExecuteTrajectory's, bit for bit.
#include "common/trajectory.h"
#include "twin/cell_model.h"
#include "twin/executor.h"

namespace twinpick::workflows {

// ExecuteTrajectory(m, d, idx, plan, options, on_frame, frame_period_s), with on_frame called on
// the calling thread, in order, for every frame the executor emits, at most `max_waiting_frames`
// behind the physics. The mjData on_frame sees is a snapshot after mj_forward of the frame's state
// (qpos, qvel, act, ctrl, applied forces, time), not d itself. An exception from either side stops
// both and is rethrown here; d is then in an unspecified state.
twin::ExecutionResult ExecuteWithFramesOnThisThread(const mjModel& m, mjData& d, const twin::CellIndex& idx,
                                                     const JointTrajectory& plan, const twin::ExecutorOptions& options,
                                                     const twin::FrameCallback& on_frame, double frame_period_s,
                                                     int max_waiting_frames = 8);

}  // namespace twinpick::workflows
