#pragma once
// The scripted pick-and-place of the twin issue: a top-down grasp computed from the target's
// ground-truth pose and shape, straight vertical approach/lift/place segments solved by a
// simple IK, joint-space transfer, quintic time scaling. It exercises plan -> replay -> judge
// for real until the oracle and learned planners exist. It does no collision checking.
#include <map>
#include <string>

#include <Eigen/Core>

#include "twin/cell_model.h"
#include "common/trajectory.h"

namespace twinpick::planner {

struct ScriptedPlanOptions {
  double joint_speed_rad_s = 1.0;     // peak joint speed of the time scaling
  double tcp_speed_m_s = 0.15;        // peak TCP speed on the straight segments
  double cartesian_step_m = 0.005;    // IK waypoint spacing on straight segments
  double knot_period_s = 0.02;        // output knot spacing
  double pregrasp_height_m = 0.15;    // approach from this far above the grasp
  double lift_height_m = 0.20;        // lift this far above the grasp
  double grasp_below_top_m = 0.035;   // TCP this far below the object's top
  double min_tcp_above_base_m = 0.03; // ...but never lower than this above its base
  double place_clearance_m = 0.008;   // release with the base this far above the rack
  double close_dwell_s = 1.2;         // wait for the gripper to close
  double open_dwell_s = 0.8;          // wait for the gripper to open
  double max_object_width_m = 0.080;  // 2F-85 stroke minus margin
  void Validate() const;              // throws twinpick::InputError
};

struct ScriptedPlanResult {
  bool ok = false;
  std::string message;                // why it failed, or a summary
  twinpick::JointTrajectory plan;
  double grasp_width_m = 0.0;
  std::map<std::string, double> timings_s;
};

// Plan for object `target_object` (index into idx.object_bodies) resting in state d, to be
// placed with its base centre at place_target_W_m. d is not modified.
ScriptedPlanResult PlanScriptedPickPlace(const mjModel& m, const mjData& d, const twin::CellIndex& idx,
                                         int target_object, const Eigen::Vector3d& place_target_W_m,
                                         const ScriptedPlanOptions& options = {});

// The arm's "ready" configuration (FACTS §4) [rad].
std::array<double, 7> ReadyConfiguration();

}  // namespace twinpick::planner
