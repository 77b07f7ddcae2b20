#include "twin/judge.h"

#include <cmath>
#include <sstream>

#include <Eigen/Geometry>

#include "common/input_error.h"

namespace twinpick::twin {
namespace {

bool InSubtree(const mjModel& m, int body, int root) {
  for (int b = body; b > 0; b = m.body_parentid[b])
    if (b == root) return true;
  return false;
}

Eigen::Vector3d ToVec(const std::array<double, 3>& a) { return {a[0], a[1], a[2]}; }
Eigen::Quaterniond ToQuat(const std::array<double, 4>& q) { return {q[0], q[1], q[2], q[3]}; }

// Classify the other side of a robot contact; "" when it is an allowed contact.
std::string ForbiddenPartner(const mjModel& m, const CellIndex& idx, const std::string& robot_side,
                             const std::string& other, const std::string& target_name) {
  const int ob = mj_name2id(&m, mjOBJ_BODY, other.c_str());
  const bool robot_gripper = robot_side.rfind("gripper_", 0) == 0;
  if (other == target_name) return robot_gripper ? "" : "arm link touched the target object";
  if (other == "world") return "table";
  if (ob == idx.rack_body) return "rack";
  if (ob >= 0 && idx.IsRobotBody(m, ob)) {
    const bool other_gripper = other.rfind("gripper_", 0) == 0;
    return (robot_gripper && other_gripper) ? "" : "self-collision";
  }
  if (other.rfind("obstacle_", 0) == 0) return "obstacle";
  if (other.rfind("obj_", 0) == 0) return "another object";
  return other;
}

}  // namespace

void JudgeOptions::Validate() const {
  if (!(max_tilt_deg > 0.0 && max_tilt_deg < 90.0)) throw InputError("judge options", "max_tilt_deg", "must be in (0, 90) deg");
  if (!(max_place_error_m > 0.0 && max_place_error_m < 1.0)) throw InputError("judge options", "max_place_error_m", "must be in (0, 1) m");
  if (!(drop_slip_m > 0.0 && drop_slip_m < 1.0)) throw InputError("judge options", "drop_slip_m", "must be in (0, 1) m");
  if (!(lift_detect_m > 0.0 && lift_detect_m < 1.0)) throw InputError("judge options", "lift_detect_m", "must be in (0, 1) m");
  if (!(max_tracking_error_rad > 0.0 && max_tracking_error_rad < 1.0))
    throw InputError("judge options", "max_tracking_error_rad", "must be in (0, 1) rad");
}

double TiltDeg(const mjData& d, int body, const Eigen::Vector3d& upright_axis_O) {
  const Eigen::Quaterniond R_WO(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2], d.xquat[4 * body + 3]);
  const Eigen::Vector3d up_W = R_WO * upright_axis_O.normalized();
  return std::acos(std::clamp(up_W.z(), -1.0, 1.0)) * 180.0 / M_PI;
}

bool BodiesTouch(const mjModel& m, const mjData& d, int body_a, int body_b) {
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    if (c.dist > 0.0) continue;
    const int b1 = m.geom_bodyid[c.geom1];
    const int b2 = m.geom_bodyid[c.geom2];
    if ((InSubtree(m, b1, body_a) && InSubtree(m, b2, body_b)) ||
        (InSubtree(m, b2, body_a) && InSubtree(m, b1, body_b)))
      return true;
  }
  return false;
}

Verdict JudgeOutcome(const mjModel& m, const mjData& d, const CellIndex& idx, const JudgeTask& task,
                     const ExecutionResult& execution, const JudgeOptions& options) {
  options.Validate();
  if (task.target_object < 0 || task.target_object >= static_cast<int>(idx.object_bodies.size()))
    throw InputError("judge", "target_object", "must index one of the scene's " +
                                                   std::to_string(idx.object_bodies.size()) + " objects");
  Verdict v;
  v.evaluated = true;
  const int body = idx.object_bodies[task.target_object];
  const std::string target_name = mj_id2name(&m, mjOBJ_BODY, body);

  // Final object state: tilt, place error, resting on the rack, still touching the gripper.
  v.tilt_deg = TiltDeg(d, body, task.upright_axis_O);
  const Eigen::Vector3d p_WO(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
  // The place error is the object's centre of mass, not its frame origin: a mesh's origin may lie
  // anywhere (a scanned can's 8.4 cm off its axis), and the target is where the object should stand.
  const Eigen::Vector3d p_W_com(d.xipos[3 * body], d.xipos[3 * body + 1], d.xipos[3 * body + 2]);
  v.place_error_m = (p_W_com - task.place_target_W_m).head<2>().norm();
  v.on_rack = BodiesTouch(m, d, body, idx.rack_body);
  v.touching_gripper = false;
  for (int b = 1; b < m.nbody; ++b)
    if (idx.IsGripperBody(m, b) && BodiesTouch(m, d, body, b)) v.touching_gripper = true;

  // Drops: while the gripper is commanded closed and the object has been lifted, its
  // position in the TCP frame must not drift by more than drop_slip_m; or it left the table.
  const double z0 = execution.samples.empty() ? p_WO.z() : execution.samples.front().X_WO[task.target_object].p_m[2];
  bool held = false, ever_lifted = false;
  double t_first_close_s = -1.0;  // first sample with the gripper commanded closed
  Eigen::Vector3d p_TO_at_lift = Eigen::Vector3d::Zero();
  for (const auto& s : execution.samples) {
    const Eigen::Vector3d p_WOs = ToVec(s.X_WO[task.target_object].p_m);
    const Eigen::Vector3d p_TO = ToQuat(s.X_WT.quat_wxyz).conjugate() * (p_WOs - ToVec(s.X_WT.p_m));
    if (s.gripper_cmd < 0.5) { held = false; continue; }
    if (t_first_close_s < 0) t_first_close_s = s.t_s;
    if (!held && p_WOs.z() > z0 + options.lift_detect_m) { held = true; ever_lifted = true; p_TO_at_lift = p_TO; }
    if (held && (p_TO - p_TO_at_lift).norm() > options.drop_slip_m) v.dropped = true;
  }
  if (p_WO.z() < -0.05) v.dropped = true;

  // Robot contacts with the table, rack, obstacles, other objects, itself (the first named in the reason).
  std::string first_contact;
  for (const auto& c : execution.contacts) {
    if (!c.begin) continue;
    const int ba = mj_name2id(&m, mjOBJ_BODY, c.body_a.c_str());
    const int bb = mj_name2id(&m, mjOBJ_BODY, c.body_b.c_str());
    const bool ra = ba > 0 && idx.IsRobotBody(m, ba);
    const bool rb = bb > 0 && idx.IsRobotBody(m, bb);
    if (!ra && !rb) continue;
    const std::string what = ra ? ForbiddenPartner(m, idx, c.body_a, c.body_b, target_name)
                                : ForbiddenPartner(m, idx, c.body_b, c.body_a, target_name);
    if (what.empty()) continue;
    ++v.arm_contacts;
    std::ostringstream f;
    f << "t=" << c.t_s << " s: " << (ra ? c.body_a : c.body_b) << " touched " << what << " ("
      << (ra ? c.body_b : c.body_a) << ")";
    if (first_contact.empty()) first_contact = f.str();
    v.findings.push_back(f.str());
  }
  v.joint_limit_violations = execution.joint_limit_violations;
  // Joint tracking: the twin ran the plan it was given only if it followed it closely.
  v.tracking = SummariseTracking(execution);
  if (v.tracking.measured && v.tracking.max_rad > options.max_tracking_error_rad) {
    std::ostringstream f;
    f << "joint tracking error " << v.tracking.max_rad << " rad at joint " << v.tracking.worst_joint << ", t="
      << v.tracking.t_at_max_s << " s (limit " << options.max_tracking_error_rad << " rad): the execution left the plan"
      << (v.tracking.ref_speed_at_max_rad_s < 0.01 ? " while the plan held the arm still (a contact pushed it)"
                                                    : " while moving");
    v.findings.push_back(f.str());
  }
  v.contact_buffer_overflows = execution.contact_buffer_overflows;
  v.constraint_buffer_overflows = execution.constraint_buffer_overflows;

  // Findings in order of severity; the first one is the headline reason.
  std::vector<std::string> failures;
  auto fmt = [](const char* what, double value, const char* unit, double limit) {
    std::ostringstream s;
    s << what << " " << value << " " << unit << " (limit " << limit << " " << unit << ")";
    return s.str();
  };
  if (execution.diverged) failures.push_back("simulation diverged (bad accelerations)");
  if (v.dropped) failures.push_back("object dropped during transport");
  if (!v.on_rack) {
    // Say why when the log shows it: never grasped, or grasped and never lifted.
    std::ostringstream why;
    why << "object is not resting on the rack";
    const bool logged = !execution.samples.empty();
    if (logged && t_first_close_s < 0) why << ": the gripper never closed";
    if (logged && t_first_close_s >= 0 && !ever_lifted)
      why << ": it was never lifted (the gripper closed at t = " << t_first_close_s << " s; the object rose less than "
          << options.lift_detect_m * 1000.0 << " mm while it was closed)";
    failures.push_back(why.str());
  }
  if (v.tilt_deg > options.max_tilt_deg) failures.push_back(fmt("object tipped: tilt", v.tilt_deg, "deg", options.max_tilt_deg));
  if (v.place_error_m > options.max_place_error_m) failures.push_back(fmt("object off target: horizontal error", v.place_error_m, "m", options.max_place_error_m));
  if (v.touching_gripper) failures.push_back("object still touches the gripper after release");
  if (v.arm_contacts > 0)
    failures.push_back(std::to_string(v.arm_contacts) + " forbidden robot contact(s), the first at " + first_contact);
  if (v.joint_limit_violations > 0) failures.push_back(std::to_string(v.joint_limit_violations) + " joint limit violation(s)");
  if (v.contact_buffer_overflows > 0) failures.push_back("MuJoCo contact buffer overflow (raise <size nconmax>)");
  if (v.constraint_buffer_overflows > 0) failures.push_back("MuJoCo constraint buffer overflow (raise <size njmax>)");
  v.success = failures.empty();
  v.reason = v.success ? "placed upright on the rack" : failures.front();
  v.findings.insert(v.findings.begin(), failures.begin(), failures.end());
  return v;
}

}  // namespace twinpick::twin
