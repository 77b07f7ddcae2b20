#pragma once
// Gravity feed-forward for the arm (MuJoCo 2.2.2 has no gravcomp attribute).
#include <array>

#include <mujoco/mujoco.h>

#include "twin/cell_model.h"

namespace twinpick::twin {

// Joint torques [N m] that hold the arm and gripper bodies against gravity at the current
// configuration: tau = -sum_b J_com,b^T m_b g over the robot bodies. Needs mj_kinematics and
// mj_comPos to be current (they are after mj_forward / mj_step).
std::array<double, 7> ArmGravityTorques(const mjModel& m, mjData& d, const CellIndex& idx);

// Write ArmGravityTorques into d.qfrc_applied at the arm's dofs (other dofs untouched).
void ApplyArmGravityCompensation(const mjModel& m, mjData& d, const CellIndex& idx);

}  // namespace twinpick::twin
