#include "twin/gripper_state.h"

namespace twinpick::twin {

double GripperOpeningM(const mjModel& m, const mjData& d, const CellIndex& idx) {
  // Closing axis = the tcp site's y axis in world (column 1 of its rotation matrix).
  const mjtNum* R_WT = d.site_xmat + 9 * idx.tcp_site;
  const mjtNum y_W[3] = {R_WT[1], R_WT[4], R_WT[7]};
  // Pad centres in world; each pad's inner face lies one radius inside its centre line.
  const mjtNum* p_WL = d.geom_xpos + 3 * idx.left_pad_geom;
  const mjtNum* p_WR = d.geom_xpos + 3 * idx.right_pad_geom;
  const double centre_gap_m = (p_WL[0] - p_WR[0]) * y_W[0] + (p_WL[1] - p_WR[1]) * y_W[1] +
                              (p_WL[2] - p_WR[2]) * y_W[2];
  return centre_gap_m - m.geom_size[3 * idx.left_pad_geom] - m.geom_size[3 * idx.right_pad_geom];
}

void SetReadyPose(const mjModel& m, mjData& d, const CellIndex& idx) {
  // Arm configuration, servo targets and velocities; gripper commanded open.
  for (int j = 0; j < 7; ++j) {
    d.qpos[idx.arm_qpos[j]] = kReadyPoseRad[j];
    d.qvel[idx.arm_dof[j]] = 0.0;
    d.ctrl[idx.arm_actuator[j]] = kReadyPoseRad[j];
  }
  d.ctrl[idx.gripper_actuator] = 0.0;
  mj_forward(&m, &d);
}

}  // namespace twinpick::twin
