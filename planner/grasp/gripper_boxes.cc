#include "planner/grasp/gripper_boxes.h"

#include <algorithm>

namespace twinpick::planner::grasp {

std::array<HandBox, 3> GripperBoxes(const GripperGeometry& g, double width_m,
                                    double inner_offset_m) {
  std::array<HandBox, 3> boxes;
  // Fingers: pad plane (plus offset) out to the finger's outer face, tip back to the palm.
  const double y_in = 0.5 * width_m + inner_offset_m;
  const double y_out = 0.5 * width_m + g.finger_thickness_m;
  const double z_lo = -g.finger_depth_m, z_hi = 0.5 * g.pad_length_m;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    boxes[side].centre_H = Eigen::Vector3d(0.0, sign * 0.5 * (y_in + y_out), 0.5 * (z_lo + z_hi));
    boxes[side].half_H = Eigen::Vector3d(0.5 * g.pad_width_m, 0.5 * std::max(0.0, y_out - y_in),
                                         0.5 * (z_hi - z_lo));
  }
  // Palm: behind the finger depth.
  boxes[2].centre_H = Eigen::Vector3d(0.0, 0.0, -g.finger_depth_m - 0.5 * g.palm_length_m);
  boxes[2].half_H = Eigen::Vector3d(g.palm_half_width_m, g.palm_half_width_m, 0.5 * g.palm_length_m);
  return boxes;
}

double LowestCornerZ(const std::array<HandBox, 3>& boxes, const Eigen::Isometry3d& X_WH) {
  // z of a box's lowest corner = centre z - sum |R_zk| half_k.
  const Eigen::Vector3d row_z = X_WH.linear().row(2).transpose();
  double lowest = 1e300;
  for (const HandBox& b : boxes) {
    const double z_centre = (X_WH * b.centre_H).z();
    const double reach = row_z.cwiseAbs().dot(b.half_H);
    lowest = std::min(lowest, z_centre - reach);
  }
  return lowest;
}

}  // namespace twinpick::planner::grasp
