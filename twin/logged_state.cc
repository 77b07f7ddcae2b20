#include "twin/logged_state.h"

#include <algorithm>

#include "common/input_error.h"
#include "twin/gripper_state.h"
#include "twin/mujoco_handles.h"

namespace twinpick::twin {

LoggedStatePoser::LoggedStatePoser(const mjModel& m, const CellIndex& idx) : m_(m), idx_(idx) {
  // The finger joints (CellIndex order: left driver, coupler, spring link, follower, then right).
  for (int k = 0; k < 8; ++k)
    if (idx.finger_qpos[k] < 0) throw twinpick::InputError("<model>", "finger joints", "the 2F-85's joints are not in the cell model");
  // Each object's free joint.
  for (int body : idx.object_bodies)
    object_qpos_.push_back(m.body_jntnum[body] > 0 ? m.jnt_qposadr[m.body_jntadr[body]] : -1);
  // Opening against theta over the driver's range, in the ready pose.
  DataPtr d = MakeData(m);
  const int driver = mj_name2id(&m, mjOBJ_JOINT, "gripper_left_driver");
  const double theta_max = m.jnt_range[2 * driver + 1];
  for (int k = 0; k <= 80; ++k) {
    const double theta = theta_max * k / 80.0;
    SetFingers(theta, *d);
    mj_kinematics(&m, d.get());
    table_theta_rad_.push_back(theta);
    table_opening_m_.push_back(GripperOpeningM(m, *d, idx));
  }
}

void LoggedStatePoser::SetFingers(double theta_rad, mjData& d) const {
  for (int side = 0; side < 2; ++side) {
    const int* q = idx_.finger_qpos.data() + 4 * side;  // driver, coupler, spring link, follower
    d.qpos[q[0]] = theta_rad;
    d.qpos[q[1]] = 0.0;
    d.qpos[q[2]] = theta_rad;
    d.qpos[q[3]] = -theta_rad;
  }
}

double LoggedStatePoser::DriverAngleForOpening(double opening_m) const {
  // The table is decreasing in opening: find the bracket and interpolate.
  const auto& o = table_opening_m_;
  if (opening_m >= o.front()) return table_theta_rad_.front();
  if (opening_m <= o.back()) return table_theta_rad_.back();
  for (size_t k = 1; k < o.size(); ++k) {
    if (opening_m >= o[k]) {
      const double u = (o[k - 1] - opening_m) / std::max(1e-12, o[k - 1] - o[k]);
      return table_theta_rad_[k - 1] + u * (table_theta_rad_[k] - table_theta_rad_[k - 1]);
    }
  }
  return table_theta_rad_.back();
}

void LoggedStatePoser::Apply(const ExecutedSample& sample, mjData& d) const {
  // Arm, fingers, then every object's free joint (position, quaternion w x y z).
  for (int j = 0; j < 7; ++j) d.qpos[idx_.arm_qpos[j]] = sample.q_rad[j];
  if (sample.has_finger_q) {
    for (int k = 0; k < 8; ++k) d.qpos[idx_.finger_qpos[k]] = sample.finger_q_rad[k];  // logged since issue 16
  } else {
    SetFingers(DriverAngleForOpening(sample.gripper_opening_m), d);  // older logs: the pinch with that opening
  }
  for (size_t i = 0; i < object_qpos_.size() && i < sample.X_WO.size(); ++i) {
    if (object_qpos_[i] < 0) continue;
    mjtNum* q = d.qpos + object_qpos_[i];
    for (int k = 0; k < 3; ++k) q[k] = sample.X_WO[i].p_m[k];
    for (int k = 0; k < 4; ++k) q[3 + k] = sample.X_WO[i].quat_wxyz[k];
  }
  mj_kinematics(&m_, &d);
}

}  // namespace twinpick::twin
