#pragma once
// Gripper events of a plan (the command crossing 0.5) and their consistency with the motion:
// the plan starts open, closes once with the target between the pads and the arm at rest,
// opens once afterwards with the carried object over the place target, at rest again.
#include <vector>

#include <Eigen/Core>

#include "planner/validation/check_result.h"
#include "planner/validation/scene_geometry.h"
#include "common/trajectory.h"

namespace twinpick::planner::validation {

inline constexpr double kGripperClosedThreshold = 0.5;  // command >= this: closing/closed

struct GripperEvent {
  bool close = true;        // true: open -> closed; false: closed -> open
  double t_s = 0.0;         // time of the first knot with the new command
  size_t knot = 0;
  Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();  // TCP at that knot
};

std::vector<GripperEvent> FindGripperEvents(const twinpick::JointTrajectory& plan, const kinematics::ArmKinematics& kin);

struct GripperCheckOptions {
  double grasp_tolerance_m = 0.01;   // TCP at most this far outside the target's bounding box at the close
  double settle_window_s = 0.5;      // after a close/open command the TCP must stay ...
  double settle_travel_m = 0.005;    // ... within this distance (the fingers need time)
  double max_place_error_m = 0.05;   // carried object's centre of mass to the place target, horizontally (the judge's bound)
  double max_release_height_m = 0.05;// object's lowest point above the place target at the open, at most
  double max_release_depth_m = 0.01; // ... and not pushed below it by more than this
};

// Check id "gripper". target: index into geometry.objects(); p_place_W: the scene's place target.
CheckResult CheckGripperEvents(const twinpick::JointTrajectory& plan, const std::vector<GripperEvent>& events,
                               const SceneGeometry& geometry, int target, const Eigen::Vector3d& p_place_W,
                               const GripperCheckOptions& options = {});

}  // namespace twinpick::planner::validation
