#pragma once
// Checks a plan must pass before the twin executes it (docs/log_schema.md, "Plan validation").
#include <array>
#include <string>

#include <mujoco/mujoco.h>

#include "twin/cell_model.h"
#include "common/trajectory.h"

namespace twinpick::twin {

// Longest plan accepted [s]: a sanity bound far above any pick-and-place (~10-30 s).
inline constexpr double kMaxPlanDuration_s = 600.0;

// Position limits of the 7 arm joints [rad], joint i at index i-1.
struct JointLimits {
  std::array<double, 7> q_min_rad{};
  std::array<double, 7> q_max_rad{};
};

// The arm's limits from the model's jnt_range. Throws InputError("<model>", "panda_joint<i>", ...)
// when an arm joint is not limited or its range is empty (lower >= upper).
JointLimits ArmJointLimits(const mjModel& m, const CellIndex& index);

// Throws InputError(source, field, message) at the first violated rule, in this order:
//  1. the plan has at least 2 points                                  (field "planned")
//  2. per point i, in index order:
//     a. t_s, q_rad[0..6] and gripper are finite                      ("planned[i].t_s", "planned[i].q_rad[j]", "planned[i].gripper")
//     b. planned[0].t_s >= 0                                          ("planned[0].t_s")
//     c. t_s > planned[i-1].t_s (strictly increasing)                 ("planned[i].t_s")
//     d. t_s <= kMaxPlanDuration_s (600 s; execution starts at t = 0) ("planned[i].t_s")
//     e. q_min_rad[j] <= q_rad[j] <= q_max_rad[j], bounds inclusive   ("planned[i].q_rad[j]")
//     f. 0 <= gripper <= 1                                            ("planned[i].gripper")
// Messages give the offending value and the allowed range with units. Limits with
// q_min_rad[j] > q_max_rad[j] or NaN are a programming error: std::invalid_argument.
void ValidatePlan(const JointTrajectory& plan, const std::array<double, 7>& q_min_rad,
                  const std::array<double, 7>& q_max_rad, const std::string& source);
void ValidatePlan(const JointTrajectory& plan, const JointLimits& limits, const std::string& source);

}  // namespace twinpick::twin
