#pragma once
// The executor: runs a timed joint trajectory in the twin at the physics rate, through the
// arm's PD position servos plus inverse-dynamics feed-forward along the plan (like the Panda's
// own joint controller) and the real gripper linkage and contacts.
// Nothing is welded or attached: the object moves only by contact forces.
#include <functional>
#include <string>
#include <vector>

#include "twin/cell_model.h"
#include "twin/physics_step.h"
#include "common/trajectory.h"
#include "twin/trajectory_log.h"
#include "twin/trajectory_reference.h"

namespace twinpick::twin {

struct ExecutorOptions {
  double log_rate_hz = 50.0;      // executed samples per second of simulated time, (0, 1000]
  double hold_after_s = 1.5;      // keep holding the last knot this long, so the object settles
  double joint_limit_tolerance_rad = 0.01;  // beyond the range by more than this counts as a violation
  // true: inverse dynamics along the plan (M qdd + bias + (damping + kv) qd) fed forward;
  // false: gravity compensation only (the PD servo then lags the plan by about kv / kp = 0.1 s).
  bool feed_forward = true;
  // How the step integrates (twin/physics_step.h): the implicit-fast update, or MuJoCo 2.2.2's
  // own implicit step (RNE derivatives included; ~1.5x slower per replay, the same grasps).
  Integrator integrator = Integrator::kImplicitFast;
  // true: objects resting inside the table's footprint touch its top face through MuJoCo's
  // plane-mesh contacts (twin/flat_face_contacts.h); false: MuJoCo's box-mesh MPR for every pair.
  bool flat_face_contacts = true;
  // Throws InputError("executor options", field, ...) when a value is out of range.
  void Validate() const;
};

// Called at the frame rate with the current state (e.g. to render a video frame).
using FrameCallback = std::function<void(const mjData& d)>;

struct ExecutionResult {
  std::vector<ExecutedSample> samples;
  std::vector<ContactEvent> contacts;   // body-pair touch begin/end events
  int joint_limit_violations = 0;       // (joint, excursion) events beyond the tolerance
  int contact_buffer_overflows = 0;     // mjWARN_CONTACTFULL count
  int constraint_buffer_overflows = 0;  // mjWARN_CNSTRFULL count
  bool diverged = false;                // bad qacc/qpos (simulation blew up)
  // Joint tracking, per physics step: max_j |q_j - q_plan,j(t)| [rad], and where it peaked.
  std::vector<double> tracking_error_rad;
  int tracking_worst_joint = 0;         // 1..7
  double tracking_t_at_max_s = 0.0;
  double tracking_ref_speed_at_max_rad_s = 0.0;  // |qd_ref| at the maximum
  double sim_time_s = 0.0;
  double physics_wall_s = 0.0;          // wall time in mj_step1/mj_step2 and control
  double callback_wall_s = 0.0;         // wall time spent in the frame callback
  long steps = 0;
};

// Run the plan from d's current object state: the arm is first put at the plan's first knot
// (at rest, gripper open as commanded), then driven for the plan's duration + hold_after_s.
// frame_period_s <= 0 disables the callback.
ExecutionResult ExecuteTrajectory(const mjModel& m, mjData& d, const CellIndex& idx,
                                  const JointTrajectory& plan, const ExecutorOptions& options,
                                  const FrameCallback& on_frame = nullptr,
                                  double frame_period_s = 0.0);

// The execution's tracking summary (max, median, p95 of tracking_error_rad).
TrackingError SummariseTracking(const ExecutionResult& execution);

// Body names of every touching body pair in d's contact list (dist <= 0), "a|b" sorted.
std::vector<std::string> TouchingBodyPairs(const mjModel& m, const mjData& d);

}  // namespace twinpick::twin
