#pragma once
// The 2F-85 alone, floating (no arm), in the cell's table + scene: the VGN-style grasp trial used by
// `twinpick grasp-eval` (FACTS §1: VGN's benchmark uses a floating hand only, no reachability) and
// the gravity-less grasp simulation behind the grasp labels (planner/grasp, `twinpick datagen`).
// Frames: W world, H hand = TCP frame (z approach, y closing axis), O object.
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/scene.h"

namespace twinpick::twin {

struct FloatingTrialOptions {
  double pregrasp_back_m = 0.05;   // start this far back along -z_H, open, and approach in a straight line
  double lift_m = 0.10;            // lift straight up after closing
  double min_lift_m = 0.05;        // success: the target rose at least this much and stays between the pads
  bool IsValid(std::string* why) const;
};

enum class FloatingTrialOutcome { kSuccess, kCollision, kSlipped, kNoGrasp };
const char* ToString(FloatingTrialOutcome outcome);

struct FloatingTrialResult {
  FloatingTrialOutcome outcome = FloatingTrialOutcome::kNoGrasp;
  std::string message;
  double target_lift_m = 0.0;      // how far the target rose
};

// One trial on scene (objects at their rest poses, gravity on): the open hand appears at the
// pregrasp pose (kCollision when it touches anything there or while approaching before contact
// with the target), moves to X_WH, closes, lifts. kNoGrasp: closed on nothing; kSlipped: the
// target did not come along. Deterministic.
FloatingTrialResult RunFloatingGraspTrial(const Scene& scene, int target_index, const Eigen::Isometry3d& X_WH,
                                          const std::string& mjcf_dir, const FloatingTrialOptions& options = {});

}  // namespace twinpick::twin
