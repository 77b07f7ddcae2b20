#pragma once
// The dense collision sweep: the commanded trajectory (linear in joint space between knots)
// sampled so that neither the TCP nor any collision-proxy endpoint moves more than
// max_step_m between samples; at each sample every robot-environment pair (table, rack,
// obstacles, floor, objects as compiled hulls) closer than the clearance margin and every
// non-adjacent self pair closer than the self margin is a violation.
//
// The target object around the grasp: its resting hull is ignored for links 6-7 (wrist and
// gripper) from the moment the TCP enters the grasp zone (grasp_zone_m around the TCP
// position at the close, found backwards from the close knot) until the close, and for every
// link after the close (the object is in the hand; its resting place is empty). Before the
// grasp zone it is an obstacle like any other object. The carried object itself is not swept
// (the physics execution covers it).
#include <vector>

#include "planner/validation/check_result.h"
#include "planner/validation/gripper_events.h"
#include "planner/validation/scene_geometry.h"
#include "common/trajectory.h"

namespace twinpick::planner::validation {

struct SweepOptions {
  double clearance_margin_m = 0.005;  // robot vs environment and objects
  double self_margin_m = 0.001;       // robot vs itself (non-adjacent proxies)
  double max_step_m = 0.001;          // travel of the TCP and of every proxy endpoint between samples
  double grasp_zone_m = 0.12;         // radius around the grasp TCP position (10 cm approach + 2 cm)
  double plot_clip_m = 0.10;          // clearances above this are reported as this (speed)
  long max_samples = 5'000'000;       // safety bound
};

struct ClearanceSample {
  double t_s = 0.0;
  double environment_m = 0.0;  // smallest robot-environment distance (clipped at plot_clip_m)
  double self_m = 0.0;         // smallest self distance (clipped)
};

// The closest the robot came to something over the whole sweep (for the 3D replay's highlight).
struct ClosestApproach {
  double t_s = -1.0;            // plan time of the minimum; -1: nothing came within the sweep's horizon
  double distance_m = 0.0;      // signed distance (< 0: penetration)
  std::string where;            // "panda_link5:panda_link5_col vs table_top"
  std::string geom_a;           // the robot proxy's MJCF geom ("" when it has none)
  std::string geom_b;           // the other shape's name (an MJCF geom for the cell and objects) or robot geom
};

struct SweepResult {
  CheckResult environment;      // id "environment"
  CheckResult self;             // id "self"
  ClosestApproach closest_environment;
  ClosestApproach closest_self;
  std::vector<ClearanceSample> clearance;  // one per segment (its minimum), for plots
  long samples = 0;
  double max_sample_step_m = 0.0;  // largest point travel between two samples actually used
  double t_grasp_zone_s = -1.0;    // start of the target's exemption for links 6-7 (-1: none)
};

// close: the plan's first close event (nullptr: the target is an obstacle throughout).
SweepResult SweepCollisions(const twinpick::JointTrajectory& plan, SceneGeometry& geometry, int target,
                            const GripperEvent* close, const SweepOptions& options = {});

}  // namespace twinpick::planner::validation
