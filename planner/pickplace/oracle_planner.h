#pragma once
// The oracle pick-and-place planner: ground-truth object meshes and poses (no perception),
// antipodal grasps on the target's mesh, the paper's coupled multi-configuration Diff-IK for
// the pick, place (upright, any yaw), approach and entry configurations, then dense Cartesian
// segments and PRM transfers. It is the ceiling the learned planners are measured against.
#include <map>
#include <string>

#include <mujoco/mujoco.h>

#include "planner/diffik/diffik.h"
#include "planner/grasp/antipodal_sampler.h"
#include "planner/motion/pick_place_motion.h"
#include "twin/cell_model.h"
#include "twin/scene.h"
#include "common/trajectory.h"

namespace twinpick::planner::pickplace {

struct OracleOptions {
  // The antipodal sampler as the grasp labels use it for low objects: when the hand would reach
  // into the table, its contacts may sit up to 10 mm toward the fingertips (issue 12).
  OracleOptions() { grasps.max_pad_offset_m = 0.010; }
  grasp::GripperGeometry gripper;
  grasp::AntipodalOptions grasps;
  int max_grasps_tried = 10;         // candidates given the coupled QP, in score order
  int max_grasps_checked = 60;       // candidates given the reachability pre-check
  bool escape = true;                // a trapped coupled solve restarts from the grasp's own IK (issue 11)
  int escape_place_yaws = 8;         // place yaws (around world z) tried for the escape's place seed
  bool spread_grasps = true;         // when every candidate fails: a second set without the top-down preference
  double min_approach_down = 0.0;    // keep grasps whose approach axis has z_W <= -this (0: horizontal too)
  double place_clearance_m = 0.005;  // object base this far above the rack when released
  diffik::DiffIkOptions diffik;
  int pick_place_iterations = 300;
  motion::PickPlaceMotionOptions motion;
  void Validate() const;             // throws twinpick::InputError("oracle options", field, ...)
};

// Why a plan failed, for the evaluation's failure classes.
enum class PlanFailure { kNone, kNoGrasp, kIk, kTrajectory, kPrm };
const char* ToString(PlanFailure failure);

struct OracleResult {
  bool ok = false;
  PlanFailure failure = PlanFailure::kNone;
  std::string message;
  twinpick::JointTrajectory plan;
  int grasp_candidates = 0;
  int grasps_tried = 0;        // candidates given the coupled QP
  int grasps_unreachable = 0;  // candidates the collision-aware pre-check refused
  int escapes = 0;             // coupled solves restarted from the grasp's own seeds
  bool escaped = false;        // the plan came from an escape
  std::map<std::string, double> timings_s;  // grasps, pick_place_ik, motion (and its stages), total
};

// Plan for the scene's target in the state d (objects at rest, as the scene put them).
OracleResult PlanOracle(const mjModel& m, const mjData& d, const twin::CellIndex& idx, const twin::Scene& scene,
                        const OracleOptions& options = {});

}  // namespace twinpick::planner::pickplace
