#pragma once
// Gravity and inverse-dynamics feed-forward for the arm (MuJoCo 2.2.2 has no gravcomp attribute).
#include <array>
#include <vector>

#include <mujoco/mujoco.h>

#include "twin/cell_model.h"
#include "twin/trajectory_reference.h"

namespace twinpick::twin {

// Joint torques [N m] that hold the arm and gripper bodies against gravity at the current
// configuration: tau = -sum_b J_com,b^T m_b g over the robot bodies. Needs mj_kinematics and
// mj_comPos to be current (they are after mj_forward / mj_step).
std::array<double, 7> ArmGravityTorques(const mjModel& m, mjData& d, const CellIndex& idx);

// Write ArmGravityTorques into d.qfrc_applied at the arm's dofs (other dofs untouched).
void ApplyArmGravityCompensation(const mjModel& m, mjData& d, const CellIndex& idx);

// The arm servo j's lag kv / kp [s]: a position target shifted by lag * qd_ref turns the servo's
// kp (ctrl - q) - kv qd into kp (q_ref - q) + kv (qd_ref - qd) (velocity feed-forward inside the
// actuator, so its torque limit still holds).
double ServoLagS(const mjModel& m, const CellIndex& idx, int j);

// Inverse dynamics along a reference, written to d.qfrc_applied at the arm's dofs:
// tau_ff = (M(q) qdd_ref)_arm + qfrc_bias_arm (gravity, Coriolis) + joint damping * qd_ref, so
// the PD servo only corrects what the model does not predict (the payload, contacts). Needs
// mj_step1's position and velocity stages (qM, qfrc_bias) current. scratch: reused buffer (2 nv).
void ApplyArmFeedForward(const mjModel& m, mjData& d, const CellIndex& idx, const ReferenceState& ref,
                         std::vector<mjtNum>* scratch);

}  // namespace twinpick::twin
