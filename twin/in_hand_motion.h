#pragma once
// Why an object was dropped or tipped (issue 11): from an execution's samples, how it was held
// (the centre of mass's offset from the grasp axis), whether and when it slid or turned in the
// hand, in which phase of the plan and at what acceleration, and the load it felt against what a
// floating-hand grasp simulation of the same grasp predicts it can reject.
// Frames: W world, T TCP (z approach, y closing axis), O object.
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "twin/cell_model.h"
#include "twin/object_catalog.h"
#include "common/trajectory.h"
#include "twin/trajectory_log.h"

namespace twinpick::twin {

struct InHandMotionOptions {
  double close_s = 0.6;          // the gripper's closing time after the close knot [s]
  double slide_onset_m = 0.005;  // in-hand motion starts once the object moved this far in T ...
  double turn_onset_deg = 5.0;   // ... or turned this far
  double lift_detect_m = 0.02;   // lifted: this far above its start while gripped
  double vertical_speed_m_s = 0.02;  // TCP rising / descending faster than this: lift / place
};

struct InHandMotion {
  bool analysed = false;
  bool gripped = false;          // the plan closes the gripper
  bool lifted = false;           // the object rose while gripped
  double grasp_com_offset_m = 0;  // centre of mass's distance from the grasp axis (y_T through the TCP)
  double max_slide_m = 0;        // largest translation of the object in T between grasp and release
  double max_turn_deg = 0;       // largest rotation likewise
  double grasp_t_s = -1;         // the fingers closed (the in-hand reference sample)
  double release_t_s = -1;       // the plan opens the gripper
  double onset_t_s = -1;         // first sample past the slide / turn thresholds (-1: none)
  std::string onset_phase;       // "closing", "lift", "transfer", "place descent" ("" when none)
  double onset_tcp_accel_m_s2 = 0;  // TCP acceleration at the onset
  double load_peak_N = 0;        // largest m |a_O - g| while held before the onset (or release)
  // "never lifted", "turned in hand", "slid in hand", "held until release"
  std::string mode;
  Eigen::Isometry3d X_OT_grasp = Eigen::Isometry3d::Identity();  // the grasp as executed (TCP in O)
};

// Analyse the target's motion in the hand. samples: the execution's (ExecutionResult::samples),
// plan: what was executed. target: index into idx.object_bodies.
InHandMotion AnalyseInHandMotion(const mjModel& m, const CellIndex& idx, int target, const JointTrajectory& plan,
                                 const std::vector<ExecutedSample>& samples, const InHandMotionOptions& options = {});

// One line for the operator, e.g. "turned in hand 23 deg during transfer (t=4.1 s, TCP 3.2 m/s^2),
// grasp 48 mm off the centre of mass, load 12.1 N vs predicted rejection 8.0 N".
std::string Describe(const InHandMotion& motion, double predicted_rejection_N);

}  // namespace twinpick::twin
