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

}  // namespace twinpick::twin
