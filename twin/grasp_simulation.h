#pragma once
// Gravity-less grasp simulation of one object in the floating 2F-85 (FACTS §1, data pipeline):
// the hand appears open at a grasp pose around the object, closes, and the object must be held
// between both fingers; then a growing external force on the object's centre of mass along each
// of the 6 hand-frame directions (+-x, +-y, +-z of H) measures how much the grasp rejects.
// Frames: O object (the simulation's world, the object starts at the origin), H hand = TCP frame.
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/floating_hand_model.h"
#include "twin/object_catalog.h"

namespace twinpick::twin {

inline constexpr int kNumDisturbanceDirections = 6;
// Direction i in the hand frame: 0 +x, 1 -x, 2 +y, 3 -y, 4 +z, 5 -z.
Eigen::Vector3d DisturbanceDirection_H(int i);

struct GraspSimulationOptions {
  // Grip force relative to mjcf/robotiq_2f85.xml (10 N m drive limit, ~90-115 N per pad). The
  // labels use 0.25 (~25 N per pad, the real 2F-85's low setting; it grips 20-235 N) so that the
  // rejection forces spread over the GRS bins' scale (15 / 30 N) instead of saturating.
  double grip_force_scale = 0.25;
  double close_max_s = 0.8;          // give up closing after this long
  double close_settle_speed = 0.02;  // closing done when the drive speed stays below this [rad/s] ...
  double close_settle_s = 0.05;      // ... for this long
  double force_max_N = 100.0;        // ramp end (a grasp that survives it scores this)
  double ramp_s = 0.3;               // 0 -> force_max_N linearly
  double max_shift_m = 0.01;         // the object counts as held while within this of its grasped pose ...
  double max_turn_rad = 0.17453292519943295;  // ... and turned by less than this (10 deg)
  double min_opening_m = 0.002;      // fingers closer than this: closed on nothing
  double penetration_tol_m = 0.002;  // initial hand-object penetration tolerated (contact slack)
  bool IsValid(std::string* why) const;
};

enum class GraspSimStatus { kHeld, kNoGrasp, kCollision };
const char* ToString(GraspSimStatus status);

struct GraspSimulationResult {
  GraspSimStatus status = GraspSimStatus::kNoGrasp;
  std::string message;
  double opening_m = 0.0;                                  // after closing
  std::array<double, kNumDisturbanceDirections> rejection_force_N{};  // per direction; 0 unless held
  Eigen::Isometry3d X_HO_grasped = Eigen::Isometry3d::Identity();     // object in hand after closing
  int steps = 0;                                           // physics steps used (all phases)
};

// One object (no table, no gravity) and the floating hand; reusable for many grasps.
class ObjectGraspSimulator {
 public:
  // mesh_O: the object's mesh in its own frame [m]. Throws InputError for invalid options or
  // a model that does not compile.
  ObjectGraspSimulator(const ObjectDescriptor& object, const TriangleMesh& mesh_O, const std::string& mjcf_dir,
                       const GraspSimulationOptions& options = {});

  // The hand open at TCP pose X_OH, close, check the hold, then the 6 disturbance ramps.
  // preclose_width_m > 0 (the candidate's contact width): the fingers start from the free-air
  // closing motion at the moment the opening is preclose_width_m + 8 mm (same speed and
  // actuator state as a real close, fewer steps); they start fully open when that pose would
  // penetrate the object or when preclose_width_m <= 0. Deterministic (every run starts from a
  // reset state).
  GraspSimulationResult Simulate(const Eigen::Isometry3d& X_OH, double preclose_width_m = 0.0);

  const FloatingHandModel& hand() const { return hand_; }

 private:
  // One state of the free-air closing motion (gripper joints only).
  struct ClosingSnapshot {
    double opening_m = 0.0, time_s = 0.0;
    std::vector<double> qpos, qvel, act;
  };
  void RecordFreeAirClosing();
  void RestoreClosing(mjData& d, const ClosingSnapshot& s) const;

  FloatingHandModel hand_;
  GraspSimulationOptions options_;
  int object_body_ = -1;
  std::vector<int> finger_qpos_, finger_dof_;  // the gripper's joints (not the hand's free joint)
  std::vector<ClosingSnapshot> closing_;       // free-air close, every step, opening decreasing
  DataPtr data_, grasped_;
};

}  // namespace twinpick::twin
