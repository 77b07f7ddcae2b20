#include "twin/executor.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <optional>
#include <set>

#include "twin/flat_face_contacts.h"
#include "twin/gravity_compensation.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "twin/trajectory_reference.h"

namespace twinpick::twin {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::duration d) { return std::chrono::duration<double>(d).count(); }

PoseWxyz SitePose(const mjData& d, int site) {
  PoseWxyz pose;
  for (int k = 0; k < 3; ++k) pose.p_m[k] = d.site_xpos[3 * site + k];
  mjtNum quat[4];
  mju_mat2Quat(quat, d.site_xmat + 9 * site);
  for (int k = 0; k < 4; ++k) pose.quat_wxyz[k] = quat[k];
  return pose;
}

PoseWxyz BodyPose(const mjData& d, int body) {
  PoseWxyz pose;
  for (int k = 0; k < 3; ++k) pose.p_m[k] = d.xpos[3 * body + k];
  for (int k = 0; k < 4; ++k) pose.quat_wxyz[k] = d.xquat[4 * body + k];
  return pose;
}

ExecutedSample MakeSample(const mjModel& m, const mjData& d, const CellIndex& idx, double gripper_cmd) {
  ExecutedSample s;
  s.t_s = d.time;
  for (int j = 0; j < 7; ++j) {
    s.q_rad[j] = d.qpos[idx.arm_qpos[j]];
    s.qd_rad_s[j] = d.qvel[idx.arm_dof[j]];
  }
  s.gripper_cmd = gripper_cmd;
  s.gripper_opening_m = GripperOpeningM(m, d, idx);
  s.has_finger_q = idx.finger_qpos[0] >= 0;
  for (int k = 0; k < 8 && s.has_finger_q; ++k) s.finger_q_rad[k] = d.qpos[idx.finger_qpos[k]];
  s.X_WT = SitePose(d, idx.tcp_site);
  for (int b : idx.object_bodies) s.X_WO.push_back(BodyPose(d, b));
  return s;
}

// Put the arm at q (at rest) and the gripper actuator at its command, then recompute.
void PlaceArm(const mjModel& m, mjData& d, const CellIndex& idx, const TrajectoryPoint& p) {
  for (int j = 0; j < 7; ++j) {
    d.qpos[idx.arm_qpos[j]] = p.q_rad[j];
    d.qvel[idx.arm_dof[j]] = 0.0;
    d.ctrl[idx.arm_actuator[j]] = p.q_rad[j];
  }
  d.ctrl[idx.gripper_actuator] = p.gripper;
  mj_forward(&m, &d);
}

}  // namespace

void ExecutorOptions::Validate() const {
  if (!(log_rate_hz > 0.0 && log_rate_hz <= 1000.0))
    throw InputError("executor options", "log_rate_hz", "must be in (0, 1000] Hz");
  if (!(hold_after_s >= 0.0 && hold_after_s <= 60.0))
    throw InputError("executor options", "hold_after_s", "must be in [0, 60] s");
  if (!(joint_limit_tolerance_rad >= 0.0 && joint_limit_tolerance_rad <= 0.5))
    throw InputError("executor options", "joint_limit_tolerance_rad", "must be in [0, 0.5] rad");
}

TrackingError SummariseTracking(const ExecutionResult& execution) {
  TrackingError out;
  if (execution.tracking_error_rad.empty()) return out;
  std::vector<double> e = execution.tracking_error_rad;
  std::sort(e.begin(), e.end());
  // Nearest-rank quantiles.
  const auto quantile = [&e](double q) {
    const size_t k = static_cast<size_t>(std::ceil(q * static_cast<double>(e.size())));
    return e[std::min(e.size() - 1, k == 0 ? 0 : k - 1)];
  };
  out.measured = true;
  out.max_rad = e.back();
  out.median_rad = quantile(0.5);
  out.p95_rad = quantile(0.95);
  out.worst_joint = execution.tracking_worst_joint;
  out.t_at_max_s = execution.tracking_t_at_max_s;
  out.ref_speed_at_max_rad_s = execution.tracking_ref_speed_at_max_rad_s;
  return out;
}

std::vector<std::string> TouchingBodyPairs(const mjModel& m, const mjData& d) {
  // Name of the body owning a geom; static world geoms are "world".
  const auto body_name = [&m](int geom) {
    const int body = m.geom_bodyid[geom];
    const char* name = mj_id2name(&m, mjOBJ_BODY, body);
    return (body == 0 || name == nullptr) ? std::string("world") : std::string(name);
  };
  std::set<std::string> pairs;
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    if (c.dist > 0.0) continue;
    std::string a = body_name(c.geom1);
    std::string b = body_name(c.geom2);
    if (b < a) std::swap(a, b);
    pairs.insert(a + "|" + b);
  }
  return {pairs.begin(), pairs.end()};
}

ExecutionResult ExecuteTrajectory(const mjModel& m, mjData& d, const CellIndex& idx,
                                  const JointTrajectory& plan, const ExecutorOptions& options,
                                  const FrameCallback& on_frame, double frame_period_s) {
  options.Validate();
  if (plan.size() < 2) throw InputError("plan", "planned", "needs at least 2 points");
  ExecutionResult result;
  const int warn_contact0 = d.warning[mjWARN_CONTACTFULL].number;
  const int warn_cnstr0 = d.warning[mjWARN_CNSTRFULL].number;

  // Start at rest at the first knot; time runs from the plan's first knot time.
  d.time = plan.front().t_s;
  PlaceArm(m, d, idx, plan.front());
  const double t_end = plan.back().t_s + options.hold_after_s;
  const double log_period_s = 1.0 / options.log_rate_hz;
  double next_log_t = d.time;
  double next_frame_t = d.time;
  std::set<std::string> touching;
  std::array<bool, 7> outside{};
  const TrajectoryReference reference(plan);
  std::vector<mjtNum> scratch;
  double tracking_max = -1.0;
  PhysicsStepper stepper(m, options.integrator);
  std::optional<FlatFaceContactScope> flat_faces;
  if (options.flat_face_contacts) flat_faces.emplace();

  while (d.time < t_end - 0.5 * m.opt.timestep) {
    const auto t0 = Clock::now();
    // Position and velocity stages, then PD targets + feed-forward, then integrate.
    mj_step1(&m, &d);
    const ReferenceState target = reference.At(d.time);
    d.ctrl[idx.gripper_actuator] = target.gripper;
    if (options.feed_forward) {
      // Servo input kp (q_ref + kv/kp qd_ref - q) - kv qd = kp (q_ref - q) + kv (qd_ref - qd), within
      // the actuator's torque limit; the inverse dynamics through qfrc_applied.
      for (int j = 0; j < 7; ++j) d.ctrl[idx.arm_actuator[j]] = target.q_rad[j] + ServoLagS(m, idx, j) * target.qd_rad_s[j];
      ApplyArmFeedForward(m, d, idx, target, &scratch);
    } else {
      for (int j = 0; j < 7; ++j) d.ctrl[idx.arm_actuator[j]] = target.q_rad[j];
      ApplyArmGravityCompensation(m, d, idx);
    }
    // Tracking: the state this step starts from against the plan at this time.
    double step_error = 0.0;
    int step_joint = 0;
    for (int j = 0; j < 7; ++j) {
      const double e = std::abs(d.qpos[idx.arm_qpos[j]] - target.q_rad[j]);
      if (e > step_error) {
        step_error = e;
        step_joint = j + 1;
      }
    }
    result.tracking_error_rad.push_back(step_error);
    if (step_error > tracking_max) {
      tracking_max = step_error;
      result.tracking_worst_joint = step_joint;
      result.tracking_t_at_max_s = d.time;
      double speed2 = 0.0;
      for (int j = 0; j < 7; ++j) speed2 += target.qd_rad_s[j] * target.qd_rad_s[j];
      result.tracking_ref_speed_at_max_rad_s = std::sqrt(speed2);
    }

    // Log and observe the state the step starts from.
    if (d.time >= next_log_t - 1e-9) {
      result.samples.push_back(MakeSample(m, d, idx, target.gripper));
      std::set<std::string> now;
      for (auto& p : TouchingBodyPairs(m, d)) now.insert(p);
      for (const auto& p : now)
        if (!touching.count(p)) result.contacts.push_back({d.time, p.substr(0, p.find('|')), p.substr(p.find('|') + 1), true});
      for (const auto& p : touching)
        if (!now.count(p)) result.contacts.push_back({d.time, p.substr(0, p.find('|')), p.substr(p.find('|') + 1), false});
      touching = std::move(now);
      next_log_t += log_period_s;
    }
    // Joint-limit excursions: count each time a joint leaves its range by more than the tolerance.
    for (int j = 0; j < 7; ++j) {
      const int jid = idx.arm_joint[j];
      const double q = d.qpos[idx.arm_qpos[j]];
      const bool out = q < m.jnt_range[2 * jid] - options.joint_limit_tolerance_rad ||
                       q > m.jnt_range[2 * jid + 1] + options.joint_limit_tolerance_rad;
      if (out && !outside[j]) ++result.joint_limit_violations;
      outside[j] = out;
    }
    stepper.Step2(m, d);
    ++result.steps;
    result.physics_wall_s += Seconds(Clock::now() - t0);

    // Divergence: MuJoCo resets the state on bad accelerations and raises a warning.
    if (d.warning[mjWARN_BADQACC].number > 0 || d.warning[mjWARN_BADQPOS].number > 0 ||
        d.warning[mjWARN_BADQVEL].number > 0) {
      result.diverged = true;
      break;
    }
    // Frames for the video at their own rate.
    if (on_frame && frame_period_s > 0.0 && d.time >= next_frame_t - 1e-9) {
      const auto tf = Clock::now();
      on_frame(d);
      result.callback_wall_s += Seconds(Clock::now() - tf);
      next_frame_t += frame_period_s;
    }
  }
  // Final sample after the settle hold.
  mj_forward(&m, &d);
  result.samples.push_back(MakeSample(m, d, idx, plan.back().gripper));
  result.sim_time_s = d.time - plan.front().t_s;
  result.contact_buffer_overflows = d.warning[mjWARN_CONTACTFULL].number - warn_contact0;
  result.constraint_buffer_overflows = d.warning[mjWARN_CNSTRFULL].number - warn_cnstr0;
  return result;
}

}  // namespace twinpick::twin
