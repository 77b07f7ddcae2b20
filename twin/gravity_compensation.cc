#include "twin/gravity_compensation.h"

#include <vector>

namespace twinpick::twin {

std::array<double, 7> ArmGravityTorques(const mjModel& m, mjData& d, const CellIndex& idx) {
  std::array<double, 7> tau{};
  std::vector<mjtNum> jacp(3 * static_cast<size_t>(m.nv));
  // Sum the gravity load of each robot body, mapped through its COM Jacobian.
  for (int b : idx.robot_bodies) {
    if (m.body_mass[b] <= 0) continue;
    mj_jacBodyCom(&m, &d, jacp.data(), nullptr, b);
    for (int j = 0; j < 7; ++j) {
      const int dof = idx.arm_dof[j];
      double f = 0.0;
      for (int k = 0; k < 3; ++k) f += jacp[k * m.nv + dof] * (-m.body_mass[b] * m.opt.gravity[k]);
      tau[j] += f;
    }
  }
  return tau;
}

void ApplyArmGravityCompensation(const mjModel& m, mjData& d, const CellIndex& idx) {
  const auto tau = ArmGravityTorques(m, d, idx);
  for (int j = 0; j < 7; ++j) d.qfrc_applied[idx.arm_dof[j]] = tau[j];
}

double ServoLagS(const mjModel& m, const CellIndex& idx, int j) {
  const int a = idx.arm_actuator[j];
  const double kp = m.actuator_gainprm[mjNGAIN * a];
  const double kv = -m.actuator_biasprm[mjNBIAS * a + 2];
  return kp > 0.0 ? kv / kp : 0.0;
}

void ApplyArmFeedForward(const mjModel& m, mjData& d, const CellIndex& idx, const ReferenceState& ref,
                         std::vector<mjtNum>* scratch) {
  scratch->assign(2 * static_cast<size_t>(m.nv), 0.0);
  mjtNum* qdd = scratch->data();
  mjtNum* M_qdd = scratch->data() + m.nv;
  // Mass-matrix term: the reference acceleration at the arm's dofs, nothing elsewhere.
  for (int j = 0; j < 7; ++j) qdd[idx.arm_dof[j]] = ref.qdd_rad_s2[j];
  mj_mulM(&m, &d, M_qdd, qdd);
  // Bias (gravity + Coriolis at the actual state) and the velocity the joint damping resists.
  for (int j = 0; j < 7; ++j) {
    const int dof = idx.arm_dof[j];
    d.qfrc_applied[dof] = M_qdd[dof] + d.qfrc_bias[dof] + m.dof_damping[dof] * ref.qd_rad_s[j];
  }
}

}  // namespace twinpick::twin
