#include "twin/grasp_simulation.h"

#include <cmath>

#include "common/input_error.h"
#include "twin/scene.h"
#include "twin/scene_mjcf.h"

namespace twinpick::twin {
namespace {

// The floating-hand model with one object at the origin, no table, no gravity.
FloatingHandModelOptions ObjectModelOptions(const ObjectDescriptor& object, const TriangleMesh& mesh_O) {
  Scene scene;
  SceneObject o;
  o.descriptor = object;
  scene.objects.push_back(o);
  FloatingHandModelOptions options;
  options.gravity = false;
  options.with_table = false;
  options.multi_contact = false;
  options.objects_mjcf = SceneToMjcfWithMeshes(scene, {mesh_O});
  return options;
}

const GraspSimulationOptions& Validated(const GraspSimulationOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("grasp simulation options", "", why);
  return options;
}

Eigen::Isometry3d BodyPose(const mjData& d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Quaterniond(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2],
                                  d.xquat[4 * body + 3]).toRotationMatrix();
  X.translation() = Eigen::Vector3d(d.xpos + 3 * body);
  return X;
}

// Whether the object touches the left finger and the right finger.
void FingerContacts(const FloatingHandModel& hand, const mjData& d, int object_body, bool* left, bool* right) {
  *left = *right = false;
  for (int c = 0; c < d.ncon; ++c) {
    const mjContact& con = d.contact[c];
    if (con.dist > 0.0) continue;
    int other = -1;
    if (hand.BodyOfGeom(con.geom1) == object_body) other = con.geom2;
    else if (hand.BodyOfGeom(con.geom2) == object_body) other = con.geom1;
    if (other < 0) continue;
    *left = *left || hand.IsLeftFingerGeom(other);
    *right = *right || hand.IsRightFingerGeom(other);
  }
}

}  // namespace

Eigen::Vector3d DisturbanceDirection_H(int i) {
  Eigen::Vector3d v = Eigen::Vector3d::Zero();
  v[i / 2] = (i % 2 == 0) ? 1.0 : -1.0;
  return v;
}

bool GraspSimulationOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(grip_force_scale > 0.0 && grip_force_scale <= 1.0)) return fail("grip_force_scale must be in (0, 1]");
  if (!(close_max_s > 0.05 && close_max_s <= 10.0)) return fail("close_max_s must be in (0.05, 10] s");
  if (!(close_settle_speed > 0.0)) return fail("close_settle_speed must be > 0 rad/s");
  if (!(close_settle_s >= 0.0 && close_settle_s < close_max_s)) return fail("close_settle_s must be in [0, close_max_s)");
  if (!(force_max_N > 0.0 && force_max_N <= 10000.0)) return fail("force_max_N must be in (0, 10000] N");
  if (!(ramp_s >= 0.01 && ramp_s <= 10.0)) return fail("ramp_s must be in [0.01, 10] s");
  if (!(max_shift_m > 0.0 && max_shift_m < 0.1)) return fail("max_shift_m must be in (0, 0.1) m");
  if (!(max_turn_rad > 0.0 && max_turn_rad < 3.14)) return fail("max_turn_rad must be in (0, pi) rad");
  if (!(min_opening_m >= 0.0 && min_opening_m < 0.08)) return fail("min_opening_m must be in [0, 0.08) m");
  if (!(penetration_tol_m >= 0.0 && penetration_tol_m < 0.02)) return fail("penetration_tol_m must be in [0, 0.02) m");
  return true;
}

const char* ToString(GraspSimStatus status) {
  switch (status) {
    case GraspSimStatus::kHeld: return "held";
    case GraspSimStatus::kNoGrasp: return "no_grasp";
    case GraspSimStatus::kCollision: return "collision";
  }
  return "unknown";
}

ObjectGraspSimulator::ObjectGraspSimulator(const ObjectDescriptor& object, const TriangleMesh& mesh_O,
                                           const std::string& mjcf_dir, const GraspSimulationOptions& options)
    : hand_(mjcf_dir, ObjectModelOptions(object, mesh_O)), options_(Validated(options)) {
  hand_.ScaleGripForce(options_.grip_force_scale);
  const mjModel& m = hand_.model();
  object_body_ = hand_.ObjectBody(0);
  for (int j = 0; j < m.njnt; ++j) {
    if (!hand_.IsHandBody(m.jnt_bodyid[j]) || m.jnt_type[j] == mjJNT_FREE) continue;
    finger_qpos_.push_back(m.jnt_qposadr[j]);
    finger_dof_.push_back(m.jnt_dofadr[j]);
  }
  data_ = MakeData(m);
  grasped_ = MakeData(m);
  RecordFreeAirClosing();
}

void ObjectGraspSimulator::RecordFreeAirClosing() {
  // Close the hand 1 m away from the object and keep every step's finger state.
  const mjModel& m = hand_.model();
  mjData& d = *data_;
  mj_resetData(&m, &d);
  Eigen::Isometry3d X_far = Eigen::Isometry3d::Identity();
  X_far.translation() = Eigen::Vector3d(0, 0, 1.0);
  hand_.PlaceHand(d, X_far);
  hand_.CommandGripper(d, 1.0);
  mj_forward(&m, &d);
  while (d.time < options_.close_max_s) {
    ClosingSnapshot s;
    s.opening_m = hand_.OpeningM(d);
    s.time_s = d.time;
    for (int a : finger_qpos_) s.qpos.push_back(d.qpos[a]);
    for (int a : finger_dof_) s.qvel.push_back(d.qvel[a]);
    s.act.assign(d.act, d.act + m.na);
    const bool closed = s.opening_m < options_.min_opening_m;
    closing_.push_back(std::move(s));
    if (closed) break;  // fingers together: the rest is squeezing
    mj_step(&m, &d);
  }
}

void ObjectGraspSimulator::RestoreClosing(mjData& d, const ClosingSnapshot& s) const {
  for (size_t i = 0; i < finger_qpos_.size(); ++i) d.qpos[finger_qpos_[i]] = s.qpos[i];
  for (size_t i = 0; i < finger_dof_.size(); ++i) d.qvel[finger_dof_[i]] = s.qvel[i];
  for (size_t i = 0; i < s.act.size(); ++i) d.act[i] = s.act[i];
  d.time = s.time_s;
}

GraspSimulationResult ObjectGraspSimulator::Simulate(const Eigen::Isometry3d& X_OH, double preclose_width_m) {
  const mjModel& m = hand_.model();
  mjData& d = *data_;
  GraspSimulationResult result;
  // Reset: object at the origin (qpos0), hand open at the grasp pose.
  mj_resetData(&m, &d);
  hand_.PlaceHand(d, X_OH);
  hand_.CommandGripper(d, 0.0);
  mj_forward(&m, &d);
  const int hit = FirstHandContact(hand_, d, options_.penetration_tol_m,
                                   [&](int geom) { return hand_.BodyOfGeom(geom) == object_body_; });
  if (hit >= 0) {
    result.status = GraspSimStatus::kCollision;
    const char* name = mj_id2name(&m, mjOBJ_GEOM, hit);
    result.message = std::string("open hand penetrates the object at the grasp pose (") + (name ? name : "?") + ")";
    return result;
  }
  // Start the close part-way when the candidate's width is known (and the fingers stay clear).
  hand_.CommandGripper(d, 1.0);
  if (preclose_width_m > 0.0) {
    const ClosingSnapshot* start = nullptr;
    for (const ClosingSnapshot& s : closing_)
      if (s.opening_m >= preclose_width_m + 0.008) start = &s;
    if (start != nullptr) {
      RestoreClosing(d, *start);
      mj_forward(&m, &d);
      if (FirstHandContact(hand_, d, 0.0, [&](int geom) { return hand_.BodyOfGeom(geom) == object_body_; }) >= 0) {
        mj_resetData(&m, &d);  // the part-closed fingers would touch: start open
        hand_.PlaceHand(d, X_OH);
        hand_.CommandGripper(d, 1.0);
      }
    }
  }
  // Close until the drive stops moving.
  const double dt = m.opt.timestep;
  double still_s = 0.0;
  while (d.time < options_.close_max_s) {
    mj_step(&m, &d);
    ++result.steps;
    still_s = std::abs(d.ten_velocity[0]) < options_.close_settle_speed ? still_s + dt : 0.0;
    if (still_s >= options_.close_settle_s && hand_.OpeningM(d) < 0.083) break;
  }
  mj_forward(&m, &d);
  result.opening_m = hand_.OpeningM(d);
  bool left = false, right = false;
  FingerContacts(hand_, d, object_body_, &left, &right);
  if (!left || !right || result.opening_m < options_.min_opening_m) {
    result.status = GraspSimStatus::kNoGrasp;
    result.message = !left && !right ? "closed on nothing"
                     : (!left || !right) ? "the object touches one finger only"
                                         : "fingers closed completely";
    return result;
  }
  result.status = GraspSimStatus::kHeld;
  const Eigen::Isometry3d X_HO0 = hand_.X_WH(d).inverse() * BodyPose(d, object_body_);
  result.X_HO_grasped = X_HO0;
  const Eigen::Matrix3d R_WH0 = hand_.X_WH(d).rotation();
  mj_copyData(grasped_.get(), &m, &d);
  // Disturbances: a force ramp on the object's COM along each hand direction.
  const int ramp_steps = static_cast<int>(std::ceil(options_.ramp_s / dt));
  for (int i = 0; i < kNumDisturbanceDirections; ++i) {
    mj_copyData(&d, &m, grasped_.get());
    const Eigen::Vector3d dir_W = R_WH0 * DisturbanceDirection_H(i);
    double held_force_N = 0.0;
    for (int s = 1; s <= ramp_steps; ++s) {
      const double force_N = options_.force_max_N * s / ramp_steps;
      for (int a = 0; a < 3; ++a) d.xfrc_applied[6 * object_body_ + a] = force_N * dir_W[a];
      mj_step(&m, &d);
      ++result.steps;
      // Compare the object's pose in the hand with the grasped one.
      const Eigen::Isometry3d X_HO = hand_.X_WH(d).inverse() * BodyPose(d, object_body_);
      const double shift_m = (X_HO.translation() - X_HO0.translation()).norm();
      const double turn_rad = Eigen::AngleAxisd(X_HO0.rotation().transpose() * X_HO.rotation()).angle();
      if (shift_m > options_.max_shift_m || turn_rad > options_.max_turn_rad || !std::isfinite(shift_m)) break;
      held_force_N = force_N;
    }
    for (int a = 0; a < 6; ++a) d.xfrc_applied[6 * object_body_ + a] = 0.0;
    result.rejection_force_N[i] = held_force_N;
  }
  return result;
}

}  // namespace twinpick::twin
