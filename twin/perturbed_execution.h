#pragma once
// One execution of a plan in a perturbed copy of a scene's model (issue 14): the target object
// shifted, turned and tilted, its mass and friction changed, every object shifted by the
// camera's calibration error, the pads' friction and the servo gains scaled, the joints offset
// and the gripper late (twin/uncertainty_model.h). The nominal model is never changed.
#include "common/trajectory.h"
#include "twin/cell_model.h"
#include "twin/executor.h"
#include "twin/judge.h"
#include "twin/trajectory_log.h"
#include "twin/uncertainty_model.h"

namespace twinpick::twin {

// The plan as the perturbed robot follows it: every knot's joints + the joint offsets (the
// robot's true joints differ from what its encoders say), the gripper command of each knot
// taken from p.gripper_delay_s earlier (the gripper acts late).
JointTrajectory PerturbPlan(const JointTrajectory& plan, const Perturbation& p);

// Copies `nominal` (a scene model: twin::LoadSceneModel), applies p (target = task.target_object),
// executes the perturbed plan from the scene's rest state and judges it. on_frame (every
// frame_period_s of simulated time) sees the perturbed state, e.g. to record a video.
Verdict ExecutePerturbed(const mjModel& nominal, const CellIndex& idx, const JointTrajectory& plan,
                         const JudgeTask& task, const Perturbation& p, const FrameCallback& on_frame = nullptr,
                         double frame_period_s = 0.0);

}  // namespace twinpick::twin
