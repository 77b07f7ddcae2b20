// The hand-region tests of a grasp pose against the target's observed cloud (see hand_region.h).
// Each test works on the cloud in the hand frame; CheckHandRegion transforms it once for all three.
#include "planner/pickplace/hand_region.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

namespace twinpick::planner::pickplace {
namespace {

// An axis-aligned box in H, [lo, hi] per axis.
struct BoxH {
  Eigen::Vector3d lo, hi;
  bool Contains(const Eigen::Vector3d& p) const { return (p.array() >= lo.array()).all() && (p.array() <= hi.array()).all(); }
};

std::vector<Eigen::Vector3d> InHandFrame(const Eigen::Isometry3d& X_WH, const std::vector<Eigen::Vector3d>& cloud_W) {
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  std::vector<Eigen::Vector3d> cloud_H;
  cloud_H.reserve(cloud_W.size());
  for (const Eigen::Vector3d& p_W : cloud_W) cloud_H.push_back(X_HW * p_W);
  return cloud_H;
}

// From the palm to the fingertips (-finger_depth <= z_H <= pad_length/2), within the pad width,
// |y_H| <= half_y.
BoxH ClosingRegion(const grasp::GripperGeometry& gripper, double half_y) {
  const double half_x = 0.5 * gripper.pad_width_m;
  return {Eigen::Vector3d(-half_x, -half_y, -gripper.finger_depth_m),
          Eigen::Vector3d(half_x, half_y, 0.5 * gripper.pad_length_m)};
}

int RegionPointsH(double width_m, const grasp::GripperGeometry& gripper, const std::vector<Eigen::Vector3d>& cloud_H) {
  const BoxH region =
      ClosingRegion(gripper, 0.5 * std::min(std::max(width_m, gripper.min_width_m), gripper.max_width_m));
  return static_cast<int>(std::count_if(cloud_H.begin(), cloud_H.end(), [&](const Eigen::Vector3d& p) { return region.Contains(p); }));
}

int SweepPointsH(const grasp::GripperGeometry& gripper, double approach_back_m, double inset_m,
                 const std::vector<Eigen::Vector3d>& cloud_H) {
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
  return static_cast<int>(std::count_if(cloud_H.begin(), cloud_H.end(), [&](const Eigen::Vector3d& p) {
    return finger_pos.Contains(p) || finger_neg.Contains(p) || palm.Contains(p);
  }));
}

double PadOverlapH(const grasp::GripperGeometry& gripper, const std::vector<Eigen::Vector3d>& cloud_H) {
  // The three target points nearest the palm in the closing region of the fully open hand.
  const BoxH region = ClosingRegion(gripper, 0.5 * gripper.max_width_m);
  std::array<double, 3> nearest_z;
  nearest_z.fill(std::numeric_limits<double>::infinity());
  int count = 0;
  for (const Eigen::Vector3d& p : cloud_H) {
    if (!region.Contains(p)) continue;
    ++count;
    if (p.z() >= nearest_z[2]) continue;
    nearest_z[2] = p.z();
    std::sort(nearest_z.begin(), nearest_z.end());
  }
  if (count < 3) return -1.0;
  const double tip_z = 0.5 * gripper.pad_length_m;
  return tip_z - std::max(nearest_z[2], -tip_z);
}

double OutlineAngleH(const grasp::GripperGeometry& gripper, const std::vector<Eigen::Vector3d>& cloud_H, int slices) {
  // Per thin slice across the pad width (centres pad_width/slices apart, 3 mm wide): the two most
  // outlying points towards each pad (the second one is kept: one stray depth pixel does not count).
  const double half_x = 0.5 * gripper.pad_width_m;
  const BoxH region = ClosingRegion(gripper, 0.5 * gripper.max_width_m + gripper.finger_thickness_m);
  const double pitch = 2.0 * half_x / slices, slice_half = 0.0015;
  struct Slice {
    double max1 = -1e9, max2 = -1e9, min1 = 1e9, min2 = 1e9;
    int count = 0;
  };
  std::vector<Slice> slice(slices);
  for (const Eigen::Vector3d& p : cloud_H) {
    if (!region.Contains(p)) continue;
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

}  // namespace

int HandRegionPoints(const Eigen::Isometry3d& X_WH, double width_m, const grasp::GripperGeometry& gripper,
                     const std::vector<Eigen::Vector3d>& cloud_W_m) {
  return RegionPointsH(width_m, gripper, InHandFrame(X_WH, cloud_W_m));
}

int OpenHandSweepPoints(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper, double approach_back_m,
                        double inset_m, const std::vector<Eigen::Vector3d>& cloud_W_m) {
  return SweepPointsH(gripper, approach_back_m, inset_m, InHandFrame(X_WH, cloud_W_m));
}

double PadOverlapM(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                   const std::vector<Eigen::Vector3d>& cloud_W_m) {
  return PadOverlapH(gripper, InHandFrame(X_WH, cloud_W_m));
}

double ContactOutlineAngleRad(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                              const std::vector<Eigen::Vector3d>& cloud_W_m, int slices) {
  return OutlineAngleH(gripper, InHandFrame(X_WH, cloud_W_m), slices);
}

HandRegionCheck CheckHandRegion(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                                double approach_back_m, const std::vector<Eigen::Vector3d>& cloud_W_m,
                                const HandRegionLimits& limits) {
  const std::vector<Eigen::Vector3d> cloud_H = InHandFrame(X_WH, cloud_W_m);
  HandRegionCheck c;
  c.region_points = RegionPointsH(gripper.max_width_m, gripper, cloud_H);
  c.sweep_points = SweepPointsH(gripper, approach_back_m, limits.sweep_inset_m, cloud_H);
  c.passed = c.region_points >= limits.min_region_points && c.sweep_points < limits.min_sweep_points;
  c.pad_overlap_m = PadOverlapH(gripper, cloud_H);
  c.deep = c.pad_overlap_m >= limits.min_pad_overlap_m;
  c.outline_angle_rad = OutlineAngleH(gripper, cloud_H, kOutlineSlices);
  c.outline_ok = c.outline_angle_rad < limits.max_outline_angle_rad;
  return c;
}

}  // namespace twinpick::planner::pickplace
