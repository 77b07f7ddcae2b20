#pragma once
// The trajectory log (schema "twinpick.log", version 1): metadata, the planned trajectory,
// the executed one and the verdict. A plan file is a log whose executed part is empty.
// The schema is documented in docs/log_schema.md.
#include <array>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include "common/trajectory.h"

namespace twinpick::twin {

inline constexpr const char* kLogSchemaName = "twinpick.log";
inline constexpr int kLogSchemaVersion = 1;

// A pose as position [m] and unit quaternion (w, x, y, z), both in the world frame.
struct PoseWxyz {
  std::array<double, 3> p_m{};
  std::array<double, 4> quat_wxyz{1.0, 0.0, 0.0, 0.0};
};

// Contact event: a pair of bodies started or stopped touching at time t_s.
struct ContactEvent {
  double t_s = 0.0;
  std::string body_a;
  std::string body_b;
  bool begin = true;  // true: started touching; false: stopped
};

// One executed sample, logged at the log rate.
struct ExecutedSample {
  double t_s = 0.0;
  std::array<double, 7> q_rad{};
  std::array<double, 7> qd_rad_s{};
  double gripper_cmd = 0.0;       // command in [0, 1]
  double gripper_opening_m = 0.0; // measured distance between the pads' inner faces
  // The 2F-85's joints [rad] (left driver, coupler, spring link, follower, then right), for the
  // 3D replay; absent (has_finger_q false) in logs written before issue 16.
  bool has_finger_q = false;
  std::array<double, 8> finger_q_rad{};
  PoseWxyz X_WT;                  // TCP pose
  std::vector<PoseWxyz> X_WO;     // every scene object's pose, in scene order
};

struct LogMetadata {
  std::string run_id;
  std::string created_utc;       // ISO 8601
  std::string model_hash;        // ModelHash() of the compiled scene model
  std::uint64_t seed = 0;
  int scenario = 0;
  std::string scene_file;        // the scene JSON this plan is for ("" = embedded default)
  std::string planner;           // e.g. "scripted", "oracle"
  std::string planner_version;
  int target_object = 0;         // index into the scene's objects
  // What the planner planned against (issue 10): "ground truth (oracle)" / "ground truth
  // (scripted)", or "sensors: depth <model>, pose error ..." for the perception planners.
  std::string world;
  // How the plan was validated before it was returned (issue 14, `plan --validate`): one line,
  // e.g. "perceived twin, 10 perturbed runs: 10/10, P >= 72.2 % (candidate 2; 1 turned down)";
  // "" when it was not.
  std::string validation;
  std::map<std::string, double> timings_s;  // named stage timings
};

// How closely the executed arm joints followed the plan (the executor's record, the judge's
// summary): per physics step e = max_j |q_j - q_plan,j(t)|, over the whole execution.
struct TrackingError {
  bool measured = false;      // false in logs written before issue 11
  double max_rad = 0.0;
  double median_rad = 0.0;
  double p95_rad = 0.0;
  int worst_joint = 0;        // 1..7, the joint at the maximum
  double t_at_max_s = 0.0;    // plan time of the maximum
  double ref_speed_at_max_rad_s = 0.0;  // |qd_ref| there: ~0 = the plan held the arm still (a contact pushed it)
};

// The judge's verdict (twin/judge.h fills it).
struct Verdict {
  bool evaluated = false;        // false for a plan that has not been executed
  bool success = false;
  std::string reason;            // one-line summary for the operator
  double tilt_deg = 0.0;         // angle between the object's upright axis and world z
  double place_error_m = 0.0;    // horizontal distance of the centre of mass from the target place position
  bool on_rack = false;
  bool touching_gripper = false;
  bool dropped = false;          // object fell below the table or rack level during transport
  int arm_contacts = 0;          // arm/gripper contacts with table, rack, obstacles or other objects
  int joint_limit_violations = 0;
  int contact_buffer_overflows = 0;     // mjWARN_CONTACTFULL count
  int constraint_buffer_overflows = 0;  // mjWARN_CNSTRFULL count
  TrackingError tracking;               // joint tracking against the plan
  std::vector<std::string> findings;    // every problem found, human-readable
};

struct TrajectoryLog {
  std::string schema = kLogSchemaName;
  int version = kLogSchemaVersion;
  LogMetadata meta;
  JointTrajectory planned;
  std::vector<ExecutedSample> executed;
  std::vector<ContactEvent> contacts;
  Verdict verdict;
};

}  // namespace twinpick::twin
