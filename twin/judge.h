#pragma once
// The judge: after release, retreat and settling, did the pick-and-place succeed, and what
// else went wrong on the way?
#include <Eigen/Core>

#include "twin/cell_model.h"
#include "twin/executor.h"
#include "twin/trajectory_log.h"

namespace twinpick::twin {

struct JudgeOptions {
  double max_tilt_deg = 15.0;         // upright: angle of the upright axis to world z
  double max_place_error_m = 0.05;    // horizontal distance of the object's centre of mass to the target
  double drop_slip_m = 0.03;          // object moved this far in the hand frame while held = dropped
  double lift_detect_m = 0.02;        // object counts as lifted once this far above its start
  double max_tracking_error_rad = 0.005;  // executed joints this far from the plan: a finding
  void Validate() const;              // throws InputError("judge options", field, ...)
};

// What is being judged: which object, where it should go, which way is up.
struct JudgeTask {
  int target_object = 0;                                 // index into CellIndex::object_bodies
  Eigen::Vector3d place_target_W_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d upright_axis_O = Eigen::Vector3d::UnitZ();
};

// Judge the final state d (after the executor's hold) and the execution record.
Verdict JudgeOutcome(const mjModel& m, const mjData& d, const CellIndex& idx, const JudgeTask& task,
                     const ExecutionResult& execution, const JudgeOptions& options = {});

// Angle [deg] between the object's upright axis (object frame) and world +z.
double TiltDeg(const mjData& d, int body, const Eigen::Vector3d& upright_axis_O);

// True when any geom of body a touches (dist <= 0) any geom of body b (or of b's subtree).
bool BodiesTouch(const mjModel& m, const mjData& d, int body_a, int body_b);

}  // namespace twinpick::twin
