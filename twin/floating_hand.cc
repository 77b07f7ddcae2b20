// The VGN-style floating-hand grasp trial (twin/floating_hand.h): gravity on, the whole scene.
#include "twin/floating_hand.h"

#include <algorithm>
#include <cmath>

#include "twin/floating_hand_model.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

constexpr double kApproachSpeed_mps = 0.2;
constexpr double kLiftSpeed_mps = 0.2;
constexpr double kHoldAfterLift_s = 0.4;
constexpr double kCloseMax_s = 1.0;
constexpr double kTouchTolerance_m = 0.0002;  // contacts deeper than this count as touching (the stiff pads: ~0.3 mm)

// Whether `body` touches the left and the right finger (dist <= 0).
void FingerContacts(const FloatingHandModel& hand, const mjData& d, int body, bool* left, bool* right) {
  *left = *right = false;
  for (int c = 0; c < d.ncon; ++c) {
    const mjContact& con = d.contact[c];
    if (con.dist > 0.0) continue;
    int other = -1;
    if (hand.BodyOfGeom(con.geom1) == body) other = con.geom2;
    else if (hand.BodyOfGeom(con.geom2) == body) other = con.geom1;
    if (other < 0) continue;
    *left = *left || hand.IsLeftFingerGeom(other);
    *right = *right || hand.IsRightFingerGeom(other);
  }
}

std::string GeomName(const mjModel& m, int geom) {
  const char* name = mj_id2name(&m, mjOBJ_GEOM, geom);
  return name ? name : ("geom " + std::to_string(geom));
}

// Step while moving the mocap target linearly from X_from to X_to over duration_s.
template <typename OnStep>
bool MoveTarget(const FloatingHandModel& hand, mjData& d, const Eigen::Isometry3d& X_from,
                const Eigen::Isometry3d& X_to, double duration_s, OnStep on_step) {
  const mjModel& m = hand.model();
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / m.opt.timestep)));
  for (int s = 1; s <= n; ++s) {
    Eigen::Isometry3d X = X_to;
    X.translation() = X_from.translation() + (X_to.translation() - X_from.translation()) * (double(s) / n);
    hand.SetTarget(d, X);
    mj_step(&m, &d);
    if (!on_step()) return false;
  }
  return true;
}

}  // namespace

bool FloatingTrialOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!(pregrasp_back_m >= 0.0 && pregrasp_back_m <= 0.3)) return fail("pregrasp_back_m must be in [0, 0.3] m");
  if (!(lift_m > 0.0 && lift_m <= 0.5)) return fail("lift_m must be in (0, 0.5] m");
  if (!(min_lift_m > 0.0 && min_lift_m <= lift_m)) return fail("min_lift_m must be in (0, lift_m] m");
  return true;
}

const char* ToString(FloatingTrialOutcome outcome) {
  switch (outcome) {
    case FloatingTrialOutcome::kSuccess: return "success";
    case FloatingTrialOutcome::kCollision: return "collision";
    case FloatingTrialOutcome::kSlipped: return "slipped";
    case FloatingTrialOutcome::kNoGrasp: return "no_grasp";
  }
  return "unknown";
}

FloatingTrialResult RunFloatingGraspTrial(const Scene& scene, int target_index, const Eigen::Isometry3d& X_WH,
                                          const std::string& mjcf_dir, const FloatingTrialOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw InputError("floating trial options", "", why);
  if (target_index < 0 || target_index >= static_cast<int>(scene.objects.size()))
    throw InputError("floating trial", "target_index",
                     "must be in [0, " + std::to_string(scene.objects.size()) + ")");
  if (!X_WH.matrix().allFinite()) throw InputError("floating trial", "X_WH", "non-finite grasp pose");
  // Model: table, the scene's objects and obstacles, the floating hand; gravity on.
  FloatingHandModelOptions model_options;
  model_options.objects_mjcf = SceneToMjcf(scene);
  const FloatingHandModel hand(mjcf_dir, model_options);
  const mjModel& m = hand.model();
  DataPtr data = MakeData(m);
  mjData& d = *data;
  hand.CancelHandGravity(d);
  const int target = hand.ObjectBody(target_index);
  FloatingTrialResult result;

  // Pregrasp: the open hand back along -z_H; touching anything there is a collision.
  Eigen::Isometry3d X_pre = X_WH;
  X_pre.translation() -= X_WH.rotation().col(2) * options.pregrasp_back_m;
  hand.PlaceHand(d, X_pre);
  hand.CommandGripper(d, 0.0);
  mj_forward(&m, &d);
  const double z0_m = d.xpos[3 * target + 2];
  int hit = FirstHandContact(hand, d, kTouchTolerance_m, [](int) { return true; });
  if (hit >= 0) {
    result.outcome = FloatingTrialOutcome::kCollision;
    result.message = "pregrasp pose in collision with " + GeomName(m, hit);
    return result;
  }

  // Approach in a straight line; touching anything but the target before the target is a collision.
  bool touched_target = false;
  const bool approached = MoveTarget(hand, d, X_pre, X_WH, options.pregrasp_back_m / kApproachSpeed_mps, [&] {
    if (touched_target) return true;
    if (FirstHandContact(hand, d, 0.0, [&](int g) { return hand.BodyOfGeom(g) == target; }) >= 0) {
      touched_target = true;
      return true;
    }
    hit = FirstHandContact(hand, d, kTouchTolerance_m, [&](int g) { return hand.BodyOfGeom(g) != target; });
    return hit < 0;
  });
  if (!approached) {
    result.outcome = FloatingTrialOutcome::kCollision;
    result.message = "approach collides with " + GeomName(m, hit);
    return result;
  }

  // Close until the drive stops moving.
  hand.CommandGripper(d, 1.0);
  const double t_close = d.time;
  double still_s = 0.0;
  while (d.time - t_close < kCloseMax_s) {
    mj_step(&m, &d);
    still_s = std::abs(d.ten_velocity[0]) < 0.02 ? still_s + m.opt.timestep : 0.0;
    if (d.time - t_close > 0.1 && still_s >= 0.05) break;
  }
  mj_forward(&m, &d);
  bool left = false, right = false;
  FingerContacts(hand, d, target, &left, &right);
  if (!left || !right) {
    result.outcome = FloatingTrialOutcome::kNoGrasp;
    result.message = !left && !right ? "closed on nothing" : "the target touches one finger only";
    result.target_lift_m = d.xpos[3 * target + 2] - z0_m;
    return result;
  }

  // Lift straight up, hold, and judge.
  Eigen::Isometry3d X_lift = X_WH;
  X_lift.translation().z() += options.lift_m;
  MoveTarget(hand, d, X_WH, X_lift, options.lift_m / kLiftSpeed_mps, [] { return true; });
  MoveTarget(hand, d, X_lift, X_lift, kHoldAfterLift_s, [] { return true; });
  mj_forward(&m, &d);
  result.target_lift_m = d.xpos[3 * target + 2] - z0_m;
  FingerContacts(hand, d, target, &left, &right);
  if (result.target_lift_m >= options.min_lift_m && left && right) {
    result.outcome = FloatingTrialOutcome::kSuccess;
    result.message = "lifted";
  } else {
    result.outcome = FloatingTrialOutcome::kSlipped;
    result.message = "the target did not come along";
  }
  return result;
}

}  // namespace twinpick::twin
