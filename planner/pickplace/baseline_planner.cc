// The DFS baseline planner (see baseline_planner.h).
#include "planner/pickplace/baseline_planner.h"

#include <chrono>
#include <cmath>

#include "planner/grasp/ff_detection.h"
#include "planner/pickplace/initial_configurations.h"
#include "planner/pickplace/place_targets.h"
#include "planner/parallel/parallel_for.h"
#include "planner/pickplace/planning_world.h"

namespace twinpick::planner::pickplace {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
constexpr double kPi = 3.14159265358979323846;
constexpr double kIkPositionTolM = 1e-4, kIkRotationTolRad = 1e-3;
constexpr int kIkIterations = 200;

// A straight-segment trajectory's three configurations (grasp/place, approach, entry).
struct SegmentSolve {
  bool ok = false;
  std::string message;
  std::array<kinematics::Vector7d, 3> q;  // at the pose, approach, entry
};

// IK for the pose, its approach (back along z_H) and entry (approach raised), then the straight
// entry -> approach -> pose segments (and, for the pick, the lift straight up to the entry height).
SegmentSolve SolveSegments(const PlanningWorld& w, const Eigen::Isometry3d& X_WH, const kinematics::Vector7d& q_seed,
                           const PlannerOptions& o, bool pick) {
  SegmentSolve s;
  const diffik::PickPlaceSpec spec_defaults;
  Eigen::Isometry3d back = Eigen::Isometry3d::Identity();
  back.translation() = Eigen::Vector3d(0, 0, -spec_defaults.approach_back_m);
  Eigen::Isometry3d up = Eigen::Isometry3d::Identity();
  up.translation() = Eigen::Vector3d(0, 0, spec_defaults.entry_up_m);
  const Eigen::Isometry3d X_app = X_WH * back, X_entry = up * X_WH * back;
  kinematics::CollisionModel& collision = *w.collision;
  // The wrist and gripper may touch the target along the pick's straight segments (as the motion
  // stage treats them); the entry is checked against it when the motion is built.
  static const std::vector<int> kSegmentLinks = {6, 7};
  if (pick) collision.SetIgnored(w.target_shape, kSegmentLinks, true);
  // Approach first (from the seed), then the pose and the entry from the approach: the three
  // stay on one IK branch.
  const auto app = diffik::SolvePoseIk(*w.kin, &collision, q_seed, X_app, o.diffik, kIkPositionTolM,
                                       kIkRotationTolRad, kIkIterations);
  const auto at = app.converged ? diffik::SolvePoseIk(*w.kin, &collision, app.q_rad, X_WH, o.diffik, kIkPositionTolM,
                                                      kIkRotationTolRad, kIkIterations)
                                : app;
  const auto entry = at.converged ? diffik::SolvePoseIk(*w.kin, &collision, app.q_rad, X_entry, o.diffik,
                                                        kIkPositionTolM, kIkRotationTolRad, kIkIterations)
                                  : at;
  if (!app.converged || !at.converged || !entry.converged) {
    if (pick) collision.SetIgnored(w.target_shape, kSegmentLinks, false);
    const char* which = !app.converged ? " approach IK: " : (!at.converged ? " IK: " : " entry IK: ");
    s.message = std::string(pick ? "pick" : "place") + which + entry.message + " (" +
                std::to_string(entry.position_error_m * 1000.0) + " mm, " + std::to_string(entry.rotation_error_rad) +
                " rad)";
    return s;
  }
  // Straight segments as the motion stage tracks them.
  motion::CartesianResult seg = motion::TrackStraightSegment(*w.kin, &collision, entry.q_rad, X_app, o.motion.cartesian);
  if (seg.ok) seg = motion::TrackStraightSegment(*w.kin, &collision, seg.q_path.back(), X_WH, o.motion.cartesian);
  if (seg.ok && pick) {
    Eigen::Isometry3d X_lift = w.kin->TcpPose(seg.q_path.back());
    X_lift.translation().z() = X_entry.translation().z();
    seg = motion::TrackStraightSegment(*w.kin, &collision, seg.q_path.back(), X_lift, o.motion.cartesian);
  }
  if (pick) collision.SetIgnored(w.target_shape, kSegmentLinks, false);
  if (!seg.ok) {
    s.message = std::string(pick ? "pick" : "place") + " trajectory: " + seg.message;
    return s;
  }
  s.ok = true;
  s.q = {at.q_rad, app.q_rad, entry.q_rad};
  return s;
}

}  // namespace

std::vector<Eigen::Isometry3d> BaselinePlacePoses(const PlaceTarget& target, const Eigen::Isometry3d& X_WO_pick,
                                                  const Eigen::Vector3d& upright_axis_O,
                                                  const Eigen::Vector3d& p_place_target_W_m, int yaws) {
  const std::vector<ResolvedPlace> places = ResolvePlaceTargets(target, X_WO_pick, upright_axis_O, p_place_target_W_m);
  std::vector<Eigen::Isometry3d> poses;
  for (const ResolvedPlace& r : places) {
    if (r.mode == diffik::PlaceMode::kUprightAnyYaw) {
      for (int i = 0; i < yaws; ++i) {
        Eigen::Isometry3d X = r.X_WO_place;
        X.linear() = Eigen::AngleAxisd(2.0 * kPi * i / yaws, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X.linear();
        poses.push_back(X);
      }
    } else if (r.mode == diffik::PlaceMode::kRegion) {
      poses.push_back(r.X_WO_place);
      for (const auto& [sx, sy] : {std::pair{1, 1}, {1, -1}, {-1, 1}, {-1, -1}}) {
        Eigen::Isometry3d X = r.X_WO_place;
        X.translation() += Eigen::Vector3d(sx * r.region_half_extent_m.x(), sy * r.region_half_extent_m.y(), 0.0);
        poses.push_back(X);
      }
    } else {
      poses.push_back(r.X_WO_place);
    }
  }
  return poses;
}

PickPlaceResult BaselinePlanner::Plan(const PickPlaceRequest& request) const {
  ValidateRequest(request, false);
  const PlannerOptions& o = request.options;
  const auto t_start = Clock::now();
  PickPlaceResult result;

  // Perception: the TSDF volumes of frames[0] beside the collision world and the perceived target
  // (on o.threads; the search below is sequential).
  PerceivedRequest perceived = PerceiveRequest(request, parallel::ResolveThreads(o.threads), &result.timings_s);
  const perception::PerceptionInput& perception = perceived.perception;
  PlanningWorld& world = perceived.world;
  auto t0 = Clock::now();
  const std::vector<Eigen::Isometry3d> place_poses =
      BaselinePlacePoses(o.place, world.X_WO_pick, world.upright_axis_O, world.place_target_W_m, o.place_yaws);
  result.timings_s["world_model"] += Since(t0);

  // The FF detector's grasps, highest GRS first.
  t0 = Clock::now();
  learning::DetectorVolumes detected;
  const learning::DetectorVolumes* volumes = &RequestVolumes(request, perception, &detected);
  result.timings_s["detect"] = Since(t0);
  t0 = Clock::now();
  grasp::FfDetectionOptions ff;
  ff.quality_threshold = o.ff_quality_threshold;
  ff.max_grasps = o.baseline_max_grasps;
  ff.order = o.ablations.grs_sorting ? grasp::FfOrder::kGrs : grasp::FfOrder::kQuality;
  const std::vector<grasp::FfGrasp> grasps = grasp::DetectFfGrasps(*volumes, ff);
  result.timings_s["ff_detection"] = Since(t0);
  result.candidates = static_cast<int>(grasps.size());
  if (grasps.empty()) {
    result.failure = FailureClass::kNoCandidate;
    result.message = "the detector found no grasp above quality " + std::to_string(o.ff_quality_threshold);
    result.timings_s["total"] = Since(t_start);
    return result;
  }

  // Place seed: top-down above the place target.
  const kinematics::Vector7d q_place_seed =
      diffik::SolvePoseIk(*world.kin, world.collision.get(), world.q_ready_rad,
                          TopDownPose(world.place_target_W_m + Eigen::Vector3d(0, 0, 0.25), 0.0), o.diffik,
                          1e-3, 1e-2, kIkIterations)
          .q_rad;
  motion::PickPlaceMotionOptions motion_options = o.motion;
  motion_options.target_shape = world.target_shape;
  motion_options.threads = parallel::ResolveThreads(o.threads);  // the two sides of each motion
  FailureClass last_failure = FailureClass::kInvalidGrasp;
  std::string last_message = "no grasp's hand region holds the target's cloud";
  double hand_region_s = 0.0, pick_s = 0.0, place_s = 0.0, motion_s = 0.0;
  // Depth first: grasp -> hand region -> pick trajectory -> place poses -> place trajectory -> motion.
  for (size_t gi = 0; gi < grasps.size() && !result.ok; ++gi) {
    const grasp::FfGrasp& g = grasps[gi];
    t0 = Clock::now();
    const int points = HandRegionPoints(g.X_WH, g.width_m, o.gripper, perception.target_cloud_W_m);
    hand_region_s += Since(t0);
    if (points < o.hand_region.min_region_points) continue;
    ++result.survivors;
    t0 = Clock::now();
    ++result.pick_trajectory_solves;
    const SegmentSolve pick = SolveSegments(world, g.X_WH, world.q_ready_rad, o, true);
    pick_s += Since(t0);
    if (!pick.ok) {
      last_failure = pick.message.find("IK") != std::string::npos ? FailureClass::kIk : FailureClass::kTrajectory;
      last_message = pick.message;
      continue;
    }
    const Eigen::Isometry3d X_OH = world.X_WO_pick.inverse() * world.kin->TcpPose(pick.q[0]);
    for (size_t pi = 0; pi < place_poses.size(); ++pi) {
      t0 = Clock::now();
      ++result.place_trajectory_solves;
      const SegmentSolve place = SolveSegments(world, place_poses[pi] * X_OH, q_place_seed, o, false);
      place_s += Since(t0);
      if (!place.ok) {
        last_failure = place.message.find("IK") != std::string::npos ? FailureClass::kIk : FailureClass::kTrajectory;
        last_message = place.message;
        continue;
      }
      PlanCandidate c;
      c.configs.ok = true;
      c.configs.message = "baseline IK";
      c.configs.q_rad = {pick.q[0], pick.q[1], pick.q[2], place.q[0], place.q[1], place.q[2]};
      c.configs.X_WH_place = world.kin->TcpPose(place.q[0]);
      c.configs.X_WO_place = c.configs.X_WH_place * X_OH.inverse();
      c.X_WH_pick = world.kin->TcpPose(pick.q[0]);
      c.width_m = g.width_m;
      c.validness = g.quality;
      c.grs_N = g.grs_N;
      c.place_index = static_cast<int>(pi);
      t0 = Clock::now();
      motion_options.carried_capsules_T = CarriedCapsules_T(world, c.X_WH_pick);
      const motion::PickPlaceMotion motion = motion::BuildPickPlaceMotion(
          *world.kin, *world.collision, c.configs, world.q_ready_rad, world.q_ready_rad, motion_options);
      motion_s += Since(t0);
      for (const auto& [stage, s] : motion.timings_s) result.timings_s["motion_" + stage] += s;
      if (!motion.ok) {
        last_failure = IsPrmStage(motion.failed_stage) ? FailureClass::kPrm : FailureClass::kTrajectory;
        last_message = "motion (" + motion.failed_stage + "): " + motion.message;
        continue;
      }
      // Validate before returning: a complete plan the caller turns down makes way for the next.
      std::string why;
      if (request.accept_plan && !request.accept_plan(motion.trajectory, &why)) {
        ++result.validation_rejections;
        last_failure = FailureClass::kValidation;
        last_message = "validation: " + why;
        continue;
      }
      result.ok = true;
      result.plan = motion.trajectory;
      result.chosen = c;
      result.message = "grasp " + std::to_string(gi + 1) + " of " + std::to_string(grasps.size()) + ", place pose " +
                       std::to_string(pi + 1) + " of " + std::to_string(place_poses.size()) + ", GRS " +
                       std::to_string(g.grs_N) + " N";
      break;
    }
  }
  result.timings_s["hand_region"] = hand_region_s;
  result.timings_s["pick_trajectory"] = pick_s;
  result.timings_s["place_trajectory"] = place_s;
  result.timings_s["motion"] = motion_s;
  result.trajectory_ik_s = pick_s + place_s + motion_s;
  if (!result.ok) {
    result.failure = last_failure;
    result.message = last_message + " (" + std::to_string(result.candidates) + " grasps, " +
                     std::to_string(result.pick_trajectory_solves) + " pick / " +
                     std::to_string(result.place_trajectory_solves) + " place trajectory solves)";
  }
  result.timings_s["total"] = Since(t_start);
  return result;
}

}  // namespace twinpick::planner::pickplace
