#pragma once
// What the target's observed cloud says about a grasp pose before any motion is planned (frames:
// W world, H hand = TCP frame, z_H the approach axis, y_H the closing axis): is there something
// between the pads to close on, and do the open fingers run into the target on their way down?
#include <vector>

#include <Eigen/Geometry>

#include "planner/grasp/antipodal_sampler.h"

namespace twinpick::planner::pickplace {

// Target cloud points inside the closing region of a hand at X_WH opened to width_m: between
// the fingers (|y_H| <= width/2), from the palm to the fingertips (-finger_depth <= z_H <=
// pad_length/2; z_H is the approach axis) and within the pad width (|x_H| <= pad_width/2).
int HandRegionPoints(const Eigen::Isometry3d& X_WH, double width_m, const grasp::GripperGeometry& gripper,
                     const std::vector<Eigen::Vector3d>& cloud_W_m);

// Target cloud points the fully open hand would run into on its straight approach to X_WH
// (approach_back_m along -z_H): inside a finger's box (|x_H| <= pad_width/2, |y_H| from
// max_width/2 to max_width/2 + finger_thickness, z_H up to the fingertip at pad_length/2) swept
// back along the approach, or inside the palm's box at the grasp. Each box is shrunk by inset_m
// first, so that depth noise on a surface the finger only touches does not count.
int OpenHandSweepPoints(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper, double approach_back_m,
                        double inset_m, const std::vector<Eigen::Vector3d>& cloud_W_m);

// The angle [rad] between the closing axis and the normal of the target's outline where the pads
// would meet it: the cloud points of the hand region (-finger_depth <= z_H <= pad_length/2,
// across the whole opening) in `slices` thin slices across the pad width; per slice the outermost
// point towards each pad; the steepest step dy/dx of that outline between neighbouring slices,
// either side, as an angle. A face square to the closing axis gives 0, a box closed across its
// corner 45 deg. -1 when fewer than 3 slices hold 3 points.
inline constexpr int kOutlineSlices = 5;
double ContactOutlineAngleRad(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                              const std::vector<Eigen::Vector3d>& cloud_W_m, int slices = kOutlineSlices);

// How far [m] the target reaches into the pads along the approach: from the fingertips
// (z_H = pad_length/2) back to the target's point nearest the palm in the closing region (the
// whole opening; the third nearest, so that two stray depth pixels do not count), at most the
// pad length. A target whose top only meets the fingertips' last millimetres slips out of the
// pads. -1 when fewer than 3 points lie in the region.
double PadOverlapM(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                   const std::vector<Eigen::Vector3d>& cloud_W_m);

// The check the diffusion planner orders its survivors by: at least min_region_points in the
// closing region of the open hand and fewer than min_sweep_points in the open hand's sweep
// (passed), the target reaching at least min_pad_overlap_m into the pads (deep), and the contact
// outline's angle below max_outline_angle_rad (or unknown).
struct HandRegionCheck {
  int region_points = 0;
  int sweep_points = 0;
  double pad_overlap_m = -1.0;
  double outline_angle_rad = -1.0;
  bool passed = false;
  bool deep = false;
  bool outline_ok = false;
  // Higher first: passed and deep and outline, passed and deep, passed and outline, passed, the rest.
  int Rank() const { return passed ? 1 + (deep ? 2 : 0) + (outline_ok ? 1 : 0) : 0; }
};
struct HandRegionLimits {
  int min_region_points = 3;  // both planners (the baseline's hand-region test)
  int min_sweep_points = 10;
  double sweep_inset_m = 0.002;
  double min_pad_overlap_m = 0.025;  // of the 30 mm pad
  double max_outline_angle_rad = 0.4363323129985824;  // 25 deg
};
HandRegionCheck CheckHandRegion(const Eigen::Isometry3d& X_WH, const grasp::GripperGeometry& gripper,
                                double approach_back_m, const std::vector<Eigen::Vector3d>& cloud_W_m,
                                const HandRegionLimits& limits);

}  // namespace twinpick::planner::pickplace
