#pragma once
// The phases of a pick-and-place plan (approach, grasp, lift, transfer, place, retreat) from its
// gripper commands and the planned hand path, for video captions and the 3D replay's timeline.
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "common/trajectory.h"
#include "twin/cell_model.h"

namespace twinpick::twin {

struct PlanPhase {
  std::string name;  // "approach", "grasp", "lift", "transfer", "place", "retreat" (or "motion" without a grasp)
  double t0_s = 0.0;
  double t1_s = 0.0;
};

// Consecutive phases covering [plan.front().t_s, plan.back().t_s]:
//   approach  until the gripper is commanded closed;
//   grasp     until the hand has risen 5 mm above where it closed;
//   lift      until the hand is 3 cm (horizontally) from where it closed;
//   transfer  until the hand is within 3 cm (horizontally) of where it opens;
//   place     until the gripper is commanded open;
//   retreat   to the end.
// A phase that does not occur has t0_s == t1_s and is left out. A plan that never closes is one
// "motion" phase. Uses m's kinematics (scratch data inside); m is any model of the cell.
std::vector<PlanPhase> PlanPhases(const mjModel& m, const CellIndex& idx, const twinpick::JointTrajectory& plan);

// The phase at time t_s ("" outside the plan).
std::string PhaseAt(const std::vector<PlanPhase>& phases, double t_s);

}  // namespace twinpick::twin
