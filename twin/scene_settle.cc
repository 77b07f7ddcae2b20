#include "twin/scene_settle.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "twin/cell_names.h"
#include "twin/mujoco_handles.h"

namespace twinpick::twin {
namespace {

constexpr double kRestSpeed_m_s = 0.002;
constexpr double kRestAngularSpeed_rad_s = 0.05;
constexpr double kRestHold_s = 0.1;
constexpr double kMinSettle_s = 0.2;

struct ObjectJoint {
  int body = -1;
  int qpos = -1;  // 7 entries: position, quaternion wxyz
  int dof = -1;   // 6 entries: linear, angular velocity
};

std::vector<ObjectJoint> FindObjectJoints(const mjModel& m) {
  std::vector<ObjectJoint> out;
  for (int i = 0;; ++i) {
    const int b = mj_name2id(&m, mjOBJ_BODY, (names::kObjectBodyPrefix + std::to_string(i)).c_str());
    if (b < 0) break;
    const int j = m.body_jntadr[b];
    out.push_back({b, m.jnt_qposadr[j], m.jnt_dofadr[j]});
  }
  return out;
}

}  // namespace

SettleResult SettleObjects(const mjModel& m, double max_time_s) {
  DataPtr data = MakeData(m);
  mjData& d = *data;
  const std::vector<ObjectJoint> objects = FindObjectJoints(m);
  // Which qpos / qvel entries belong to the objects (everything else is pinned).
  std::vector<bool> object_qpos(m.nq, false), object_dof(m.nv, false);
  for (const auto& o : objects) {
    for (int k = 0; k < 7; ++k) object_qpos[o.qpos + k] = true;
    for (int k = 0; k < 6; ++k) object_dof[o.dof + k] = true;
  }
  // Position actuators aim at the pinned configuration.
  for (int a = 0; a < m.nu; ++a) d.ctrl[a] = 0.0;
  for (int a = 0; a < m.nu; ++a) {
    if (m.actuator_trntype[a] == mjTRN_JOINT && m.actuator_biastype[a] == mjBIAS_AFFINE)
      d.ctrl[a] = m.qpos0[m.jnt_qposadr[m.actuator_trnid[2 * a]]];
  }
  SettleResult r;
  const int max_steps = static_cast<int>(std::ceil(max_time_s / m.opt.timestep));
  const int hold_steps = static_cast<int>(std::ceil(kRestHold_s / m.opt.timestep));
  int quiet = 0;
  for (int s = 0; s < max_steps; ++s) {
    mj_step(&m, &d);
    ++r.steps;
    // Pin the robot and anything else that is not an object.
    for (int k = 0; k < m.nq; ++k)
      if (!object_qpos[k]) d.qpos[k] = m.qpos0[k];
    for (int k = 0; k < m.nv; ++k)
      if (!object_dof[k]) d.qvel[k] = 0.0;
    // Rest test over every object.
    r.max_linear_speed_m_s = r.max_angular_speed_rad_s = 0.0;
    for (const auto& o : objects) {
      const Eigen::Map<const Eigen::Vector3d> v(d.qvel + o.dof), w(d.qvel + o.dof + 3);
      r.max_linear_speed_m_s = std::max(r.max_linear_speed_m_s, v.norm());
      r.max_angular_speed_rad_s = std::max(r.max_angular_speed_rad_s, w.norm());
    }
    const bool still = r.max_linear_speed_m_s < kRestSpeed_m_s &&
                       r.max_angular_speed_rad_s < kRestAngularSpeed_rad_s;
    quiet = still ? quiet + 1 : 0;
    if (quiet >= hold_steps && r.steps * m.opt.timestep >= kMinSettle_s) break;
  }
  r.at_rest = quiet >= hold_steps ||
              (r.max_linear_speed_m_s < kRestSpeed_m_s && r.max_angular_speed_rad_s < kRestAngularSpeed_rad_s);
  r.buffer_overflow = d.warning[mjWARN_CONTACTFULL].number > 0 || d.warning[mjWARN_CNSTRFULL].number > 0;
  // Final poses and centres of mass at a consistent state.
  mj_forward(&m, &d);
  for (const auto& o : objects) {
    const double* q = d.qpos + o.qpos;
    r.p_WO_m.emplace_back(q[0], q[1], q[2]);
    r.R_WO.emplace_back(q[3], q[4], q[5], q[6]);
    r.p_WCom_m.emplace_back(d.xipos[3 * o.body], d.xipos[3 * o.body + 1], d.xipos[3 * o.body + 2]);
  }
  return r;
}

}  // namespace twinpick::twin
