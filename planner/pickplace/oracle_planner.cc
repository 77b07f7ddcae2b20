#include "planner/pickplace/oracle_planner.h"

#include <chrono>
#include <array>
#include <cmath>
#include <limits>

#include "planner/grasp/body_mesh.h"
#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "planner/pickplace/place_targets.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "twin/cell_names.h"

namespace twinpick::planner::pickplace {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

Eigen::Isometry3d BodyPose(const mjData& d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
  X.linear() = Eigen::Quaterniond(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2],
                                  d.xquat[4 * body + 3]).toRotationMatrix();
  return X;
}

// The body frame X_WO moved, across the upright axis only, to the centre of mass com_W: the
// frame's origin then stands over the object's centre, at the height the origin had.
Eigen::Isometry3d CentredOnCom(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& com_W,
                               const Eigen::Vector3d& upright_axis_O) {
  const Eigen::Vector3d up_O = upright_axis_O.normalized();
  const Eigen::Vector3d com_O = X_WO.inverse() * com_W;
  Eigen::Isometry3d X = X_WO;
  X.translation() = X_WO * (com_O - com_O.dot(up_O) * up_O);
  return X;
}

// The escape from a trapped coupled solve (the paper's named limitation): the pick group starts
// at the grasp's own collision-free IK solution, the place group at an IK of the hand at the place
// for the place yaw (of `yaws` around world z) the arm reaches nearest its ready posture; the
// coupled QP then solves from there, with the entry (and last the approach) shortened when the
// configurations linked to the pick leave the reach (measured: at the far edge of scenario 2 the
// entry 30 cm above the grasp is what the arm cannot reach).
diffik::PickPlaceConfigurations SolveFromGraspSeeds(const kinematics::ArmKinematics& kin,
                                                    const kinematics::CollisionModel& collision,
                                                    diffik::PickPlaceSpec spec, const kinematics::Vector7d& q_pick_rad,
                                                    const kinematics::Vector7d& q_ready_rad, int yaws,
                                                    const OracleOptions& options) {
  const Eigen::Isometry3d X_OH = spec.X_WO_pick.inverse() * spec.X_WH_pick;
  const Eigen::Isometry3d X_WO_place = spec.X_WO_place;
  double best_distance = std::numeric_limits<double>::infinity();
  kinematics::Vector7d q_place_rad = q_ready_rad;
  for (int k = 0; k < yaws; ++k) {
    Eigen::Isometry3d X_WO = X_WO_place;
    X_WO.linear() = Eigen::AngleAxisd(2.0 * M_PI * k / yaws, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
                    X_WO_place.linear();
    const diffik::IkResult ik =
        diffik::SolvePoseIk(kin, &collision, q_ready_rad, X_WO * X_OH, options.diffik, 1e-3, 1e-2, 100);
    if (!ik.converged || (ik.q_rad - q_ready_rad).norm() >= best_distance) continue;
    best_distance = (ik.q_rad - q_ready_rad).norm();
    q_place_rad = ik.q_rad;
    spec.X_WO_place = X_WO;
  }
  if (!std::isfinite(best_distance)) {
    diffik::PickPlaceConfigurations none;
    none.message = "no collision-free hand pose at the place for any of " + std::to_string(yaws) + " yaws";
    return none;
  }
  const std::array<kinematics::Vector7d, 6> seeds = {q_pick_rad, q_pick_rad, q_pick_rad,
                                                     q_place_rad, q_place_rad, q_place_rad};
  // The entry (the approach raised entry_up_m) is what leaves the reach at the far edge of the
  // table: lower it step by step (the PRM transfer starts from wherever the entry is).
  diffik::PickPlaceConfigurations configs;
  std::string messages;
  const double entry_m = spec.entry_up_m, back_m = spec.approach_back_m;
  const std::array<std::array<double, 2>, 4> ladder = {{{entry_m, back_m},
                                                        {0.5 * entry_m, back_m},
                                                        {0.25 * entry_m, back_m},
                                                        {0.25 * entry_m, 0.5 * back_m}}};
  for (const auto& [entry_up_m, approach_back_m] : ladder) {
    spec.entry_up_m = entry_up_m;
    spec.approach_back_m = approach_back_m;
    configs = diffik::SolvePickPlace(kin, &collision, spec, seeds, options.diffik, options.pick_place_iterations);
    if (configs.ok) return configs;
    messages += (messages.empty() ? "" : "; ") + std::string("entry ") + std::to_string(entry_up_m * 100.0).substr(0, 4) +
                " cm, approach " + std::to_string(approach_back_m * 100.0).substr(0, 4) + " cm: " + configs.message;
  }
  configs.message = messages;
  return configs;
}

}  // namespace

const char* ToString(PlanFailure failure) {
  switch (failure) {
    case PlanFailure::kNone: return "none";
    case PlanFailure::kNoGrasp: return "no grasp";
    case PlanFailure::kIk: return "IK";
    case PlanFailure::kTrajectory: return "trajectory";
    case PlanFailure::kPrm: return "PRM";
  }
  return "?";
}

void OracleOptions::Validate() const {
  if (max_grasps_tried < 1 || max_grasps_tried > 1000)
    throw twinpick::InputError("oracle options", "max_grasps_tried", "must be in [1, 1000]");
  if (max_grasps_checked < max_grasps_tried || max_grasps_checked > 10000)
    throw twinpick::InputError("oracle options", "max_grasps_checked", "must be in [max_grasps_tried, 10000]");
  if (escape_place_yaws < 1 || escape_place_yaws > 72)
    throw twinpick::InputError("oracle options", "escape_place_yaws", "must be in [1, 72]");
  if (!(min_approach_down >= -1.0 && min_approach_down <= 1.0))
    throw twinpick::InputError("oracle options", "min_approach_down", "must be in [-1, 1]");
  if (!(place_clearance_m >= 0.0 && place_clearance_m <= 0.05))
    throw twinpick::InputError("oracle options", "place_clearance_m", "must be in [0, 0.05] m");
  std::string why;
  if (!grasps.IsValid(&why)) throw twinpick::InputError("oracle options", "grasps", why);
  if (!diffik.IsValid(&why)) throw twinpick::InputError("oracle options", "diffik", why);
}

OracleResult PlanOracle(const mjModel& m, const mjData& d, const twin::CellIndex& idx, const twin::Scene& scene,
                        const OracleOptions& options) {
  options.Validate();
  const auto t_start = Clock::now();
  OracleResult result;
  const int target = scene.target_object;
  if (target < 0 || target >= static_cast<int>(idx.object_bodies.size()))
    throw twinpick::InputError("scene", "target_object", "must index one of the scene's objects");

  // The planner's world: kinematics, static environment, every object as its convex hull.
  const kinematics::ArmKinematics kin(m, idx);
  kinematics::CollisionModel collision(m, d, idx, kin);
  int target_shape = -1;
  grasp::MeshW target_mesh;
  for (size_t i = 0; i < idx.object_bodies.size(); ++i) {
    // MuJoCo's own compiled hull of the object's drawn mesh geom (the twin collides with the same
    // hull; a hollow object's gripper contacts are its pieces, inside the hull up to a voxel).
    int shape = -1;
    for (int g = 0; g < m.ngeom; ++g)
      if (m.geom_bodyid[g] == idx.object_bodies[i] && m.geom_type[g] == mjGEOM_MESH &&
          m.geom_group[g] != twin::names::kCollisionOnlyGroup)  // not a hollow object's pieces
        shape = collision.AddCompiledMeshHull(m, d, g, "obj_" + std::to_string(i));
    if (static_cast<int>(i) == target) {
      target_shape = shape;
      target_mesh = grasp::BodyMeshW(m, d, idx.object_bodies[i]);
    }
  }
  result.timings_s["world_model"] = Since(t_start);
  const int body = idx.object_bodies[target];
  const Eigen::Vector3d com_W = grasp::BodyComW(m, d, body);

  // Grasp candidates on the ground-truth mesh whose approach points down at least min_approach_down.
  const auto sample = [&](const grasp::AntipodalOptions& grasps) {
    const auto t = Clock::now();
    std::vector<grasp::GraspCandidate> out;
    for (const auto& c : grasp::SampleAntipodalGrasps(target_mesh, com_W, options.gripper, grasps))
      if (c.X_WH.linear().col(2).z() <= -options.min_approach_down) out.push_back(c);
    result.timings_s["grasps"] += Since(t);
    result.grasp_candidates += static_cast<int>(out.size());
    return out;
  };
  std::vector<grasp::GraspCandidate> candidates = sample(options.grasps);
  if (candidates.empty()) {
    result.failure = PlanFailure::kNoGrasp;
    result.message = "no feasible antipodal grasp on the target";
    result.timings_s["total"] = Since(t_start);
    return result;
  }

  // Try candidates in score order: coupled pick/place IK, then the dense motion. The object's frame
  // is moved across its upright axis onto its centre of mass (a mesh origin may lie anywhere: a
  // scanned can's 8.4 cm off its axis), so the place puts the object's centre on the target.
  const Eigen::Vector3d& upright_axis_O = scene.objects[target].descriptor.upright_axis_O;
  const Eigen::Isometry3d X_WO = CentredOnCom(BodyPose(d, body), com_W, upright_axis_O);
  const Eigen::Isometry3d X_WO_place =
      UprightPlacePose(X_WO, upright_axis_O, scene.place_target_W_m, options.place_clearance_m);
  kinematics::Vector7d q_ready;
  for (int j = 0; j < 7; ++j) q_ready[j] = twin::kReadyPoseRad[j];
  motion::PickPlaceMotionOptions motion_options = options.motion;
  motion_options.target_shape = target_shape;
  double ik_s = 0.0, motion_s = 0.0;
  Clock::time_point t0;
  PlanFailure last_failure = PlanFailure::kIk;
  std::string last_message;
  for (int pass = 0; pass < (options.spread_grasps ? 2 : 1) && !result.ok; ++pass) {
    // Second pass: the sampler without its preference for top-down approaches (side and angled
    // grasps of tall objects reach where a top-down hand cannot).
    if (pass == 1) {
      grasp::AntipodalOptions spread = options.grasps;
      spread.weights.vertical = 0.0;
      spread.seed = options.grasps.seed + 1;
      spread.max_candidates = 2 * options.grasps.max_candidates;
      candidates = sample(spread);
    }
    int checked = 0, tried = 0;
    for (const auto& candidate : candidates) {
      if (tried >= options.max_grasps_tried || checked >= options.max_grasps_checked) break;
      ++checked;
      // Collision-aware reachability pre-check: a pose IK to the grasp with the collision limits
      // (the gripper may touch the target); a grasp it cannot reach is not worth the coupled QP.
      collision.SetIgnored(target_shape, {7}, true);
      t0 = Clock::now();
      const diffik::IkResult reach =
          diffik::SolvePoseIk(kin, &collision, q_ready, candidate.X_WH, options.diffik, 1e-3, 1e-2, 100);
      ik_s += Since(t0);
      if (!reach.converged) {
        collision.SetIgnored(target_shape, {7}, false);
        ++result.grasps_unreachable;
        // The reason of a tried candidate (IK, motion) says more than "out of reach": keep it.
        if (result.grasps_tried == 0) {
          last_failure = PlanFailure::kIk;
          last_message = "grasp pose out of collision-free reach";
        }
        continue;
      }
      ++result.grasps_tried;
      ++tried;
      diffik::PickPlaceSpec spec;
      spec.X_WH_pick = candidate.X_WH;
      spec.X_WO_pick = X_WO;
      spec.X_WO_place = X_WO_place;
      spec.place_mode = diffik::PlaceMode::kUprightAnyYaw;
      // The coupled QP from the ready pose; when trapped, the escape from the grasp's own seeds.
      t0 = Clock::now();
      auto configs = diffik::SolvePickPlace(kin, &collision, spec, q_ready, options.diffik,
                                            options.pick_place_iterations);
      bool escaped = false;
      if (!configs.ok && options.escape) {
        ++result.escapes;
        const auto retry = SolveFromGraspSeeds(kin, collision, spec, reach.q_rad, q_ready, options.escape_place_yaws, options);
        if (retry.ok) {
          configs = retry;
          escaped = true;
        } else {
          configs.message += "; escape: " + retry.message;
        }
      }
      ik_s += Since(t0);
      collision.SetIgnored(target_shape, {7}, false);
      if (!configs.ok) {
        last_failure = PlanFailure::kIk;
        last_message = "pick-place IK: " + configs.message;
        continue;
      }
      // The carried object (its mesh, in the hand at this grasp) is checked along the transfer.
      motion_options.carried_capsules_T = {motion::BoundingCapsule_T(target_mesh.vertices_W, candidate.X_WH, 0.0)};
      t0 = Clock::now();
      const auto motion = motion::BuildPickPlaceMotion(kin, collision, configs, q_ready, q_ready, motion_options);
      motion_s += Since(t0);
      for (const auto& [stage, s] : motion.timings_s) result.timings_s["motion_" + stage] += s;
      if (!motion.ok) {
        const bool prm = motion.failed_stage == "transfer" || motion.failed_stage == "to_start" ||
                         motion.failed_stage == "from_start" || motion.failed_stage.find("prm") != std::string::npos;
        last_failure = prm ? PlanFailure::kPrm : PlanFailure::kTrajectory;
        last_message = "motion (" + motion.failed_stage + "): " + motion.message;
        continue;
      }
      result.ok = true;
      result.escaped = escaped;
      result.plan = motion.trajectory;
      result.message = "grasp " + std::to_string(result.grasps_tried) + " of " + std::to_string(candidates.size()) +
                       ", width " + std::to_string(candidate.width_m * 1000.0) + " mm" +
                       (escaped ? ", coupled IK escaped from the grasp's own seeds" : "") +
                       (pass == 1 ? ", from the spread (side and angled) candidates" : "");
      break;
    }
  }
  result.timings_s["pick_place_ik"] = ik_s;
  result.timings_s["motion"] = motion_s;
  result.timings_s["total"] = Since(t_start);
  if (!result.ok) {
    result.failure = last_failure;
    result.message = last_message + " (" + std::to_string(result.grasps_tried) + " grasp(s) tried, " +
                     std::to_string(result.grasps_unreachable) + " out of collision-free reach, " +
                     std::to_string(result.escapes) + " escape(s))";
  }
  return result;
}

}  // namespace twinpick::planner::pickplace
