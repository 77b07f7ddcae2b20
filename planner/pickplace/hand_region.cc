// The hand-region tests of a grasp pose against the target's observed cloud (see hand_region.h).
#include "planner/pickplace/hand_region.h"

#include <algorithm>
#include <cmath>

namespace twinpick::planner::pickplace {
namespace {

// An axis-aligned box in H, [lo, hi] per axis.
struct BoxH {
  Eigen::Vector3d lo, hi;
  bool Contains(const Eigen::Vector3d& p) const { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }
};

}  // namespace

int HandRegionPoints(const Eigen::Isometry3d& X_WH, double width_m, const grasp::GripperGeometry& gripper,
                     const std::vector<Eigen::Vector3d>& cloud_W_m) {
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  const double half_y = 0.5 * std::min(std::max(width_m, gripper.min_width_m), gripper.max_width_m);
  int count = 0;
  for (const Eigen::Vector3d& p_W : cloud_W_m) {
    const Eigen::Vector3d p = X_HW * p_W;
    if (std::abs(p.x()) <= 0.5 * gripper.pad_width_m && std::abs(p.y()) <= half_y &&
        p.z() >= -gripper.finger_depth_m && p.z() <= 0.5 * gripper.pad_length_m)
      ++count;
  }
  return count;
}

int OpenHandSweepPoints(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper, double approach_back_m,
                        double inset_m, const std::vector<Eigen::Vector3d>& cloud_W_m) {
  // The two fingers swept back along the approach, and the palm at the grasp, each shrunk by inset_m.
  const double half_w = 0.5 * gripper.max_width_m, half_x = 0.5 * gripper.pad_width_m;
  const double tip_z = 0.5 * gripper.pad_length_m, back_z = -gripper.finger_depth_m - approach_back_m;
  const Eigen::Vector3d d = Eigen::Vector3d::Constant(inset_m);
  const BoxH finger_pos{Eigen::Vector3d(-half_x, half_w, back_z) + d,
                        Eigen::Vector3d(half_x, half_w + gripper.finger_thickness_m, tip_z) - d};
  const BoxH finger_neg{Eigen::Vector3d(-half_x, -half_w - gripper.finger_thickness_m, back_z) + d,
                        Eigen::Vector3d(half_x, -half_w, tip_z) - d};
  const double palm_z = -gripper.finger_depth_m;
  const BoxH palm{Eigen::Vector3d(-gripper.palm_half_width_m, -gripper.palm_half_width_m, palm_z - gripper.palm_length_m) + d,
                  Eigen::Vector3d(gripper.palm_half_width_m, gripper.palm_half_width_m, palm_z) - d};
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  int count = 0;
  for (const Eigen::Vector3d& p_W : cloud_W_m) {
    const Eigen::Vector3d p = X_HW * p_W;
    if (finger_pos.Contains(p) || finger_neg.Contains(p) || palm.Contains(p)) ++count;
  }
  return count;
}

double ContactOutlineAngleRad(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                              const std::vector<Eigen::Vector3d>& cloud_W_m, int slices) {
  // Per thin slice across the pad width (centres pad_width/slices apart, 3 mm wide): the two most
  // outlying points towards each pad (the second one is kept: one stray depth pixel does not count).
  const double half_x = 0.5 * gripper.pad_width_m, half_y = 0.5 * gripper.max_width_m + gripper.finger_thickness_m;
  const double pitch = 2.0 * half_x / slices, slice_half = 0.0015;
  struct Slice {
    double max1 = -1e9, max2 = -1e9, min1 = 1e9, min2 = 1e9;
    int count = 0;
  };
  std::vector<Slice> slice(slices);
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  for (const Eigen::Vector3d& p_W : cloud_W_m) {
    const Eigen::Vector3d p = X_HW * p_W;
    if (std::abs(p.x()) > half_x || std::abs(p.y()) > half_y || p.z() < -gripper.finger_depth_m ||
        p.z() > 0.5 * gripper.pad_length_m)
      continue;
    const int i = std::min(slices - 1, static_cast<int>((p.x() + half_x) / pitch));
    if (std::abs(p.x() - (-half_x + (i + 0.5) * pitch)) > slice_half) continue;
    Slice& c = slice[i];
    if (p.y() > c.max1) c.max2 = c.max1, c.max1 = p.y();
    else if (p.y() > c.max2) c.max2 = p.y();
    if (p.y() < c.min1) c.min2 = c.min1, c.min1 = p.y();
    else if (p.y() < c.min2) c.min2 = p.y();
    ++c.count;
  }
  // The steepest step of the outline between neighbouring slices that hold 3 points, either side.
  double steepest = 0.0;
  int last = -1, valid = 0;
  for (int i = 0; i < slices; ++i) {
    if (slice[i].count < 3) continue;
    ++valid;
    if (last >= 0) {
      const double dx = (i - last) * pitch;
      steepest = std::max({steepest, std::abs(slice[i].max2 - slice[last].max2) / dx,
                           std::abs(slice[i].min2 - slice[last].min2) / dx});
    }
    last = i;
  }
  return valid < 3 ? -1.0 : std::atan(steepest);
}

HandRegionCheck CheckHandRegion(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                                double approach_back_m, const std::vector<Eigen::Vector3d>& cloud_W_m,
                                const HandRegionLimits& limits) {
  HandRegionCheck c;
  c.region_points = HandRegionPoints(X_WH, gripper.max_width_m, gripper, cloud_W_m);
  c.sweep_points = OpenHandSweepPoints(X_WH, gripper, approach_back_m, limits.sweep_inset_m, cloud_W_m);
  c.passed = c.region_points >= limits.min_region_points && c.sweep_points < limits.min_sweep_points;
  c.outline_angle_rad = ContactOutlineAngleRad(X_WH, gripper, cloud_W_m);
  c.outline_ok = c.outline_angle_rad < limits.max_outline_angle_rad;
  return c;
}

}  // namespace twinpick::planner::pickplace
