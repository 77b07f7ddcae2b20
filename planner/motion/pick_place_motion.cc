// The whole pick-and-place as one timed joint trajectory: PRM to the pick entry, straight
// approach and grasp, close, straight lift, PRM transfer, straight place, open, straight
// retreat, PRM to the end configuration.
#include "planner/motion/pick_place_motion.h"

#include <algorithm>
#include <array>
#include <atomic>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "planner/parallel/parallel_for.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Ignores the target shape for the wrist and gripper links while set; restores on destruction.
class TargetIgnore {
 public:
  TargetIgnore(kinematics::CollisionModel& collision, int shape) : collision_(collision), shape_(shape) {}
  ~TargetIgnore() { Set(false); }
  TargetIgnore(const TargetIgnore&) = delete;
  TargetIgnore& operator=(const TargetIgnore&) = delete;
  void Set(bool ignored) {
    if (shape_ < 0 || ignored == ignored_) return;
    collision_.SetIgnored(shape_, kLinks, ignored);
    ignored_ = ignored;
  }

 private:
  inline static const std::vector<int> kLinks = {6, 7};
  kinematics::CollisionModel& collision_;
  int shape_;
  bool ignored_ = false;
};

// Straight segments through the TCP poses in turn, concatenated into one dense path.
CartesianResult TrackThrough(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                             const Vector7d& q_start, const std::vector<Eigen::Isometry3d>& poses,
                             const CartesianOptions& options) {
  CartesianResult all;
  all.ok = true;
  all.q_path.push_back(q_start);
  for (size_t k = 0; k < poses.size(); ++k) {
    const CartesianResult r = TrackStraightSegment(kin, &collision, all.q_path.back(), poses[k], options);
    all.max_position_error_m = std::max(all.max_position_error_m, r.max_position_error_m);
    all.max_rotation_error_rad = std::max(all.max_rotation_error_rad, r.max_rotation_error_rad);
    if (!r.ok) {
      all.ok = false;
      all.message = "segment " + std::to_string(k + 1) + "/" + std::to_string(poses.size()) + ": " + r.message;
      return all;
    }
    all.q_path.insert(all.q_path.end(), r.q_path.begin() + 1, r.q_path.end());
  }
  return all;
}

}  // namespace

PickPlaceMotion BuildPickPlaceMotion(const kinematics::ArmKinematics& kin, kinematics::CollisionModel& collision,
                                     const diffik::PickPlaceConfigurations& configs,
                                     const Vector7d& q_start, const Vector7d& q_end,
                                     const PickPlaceMotionOptions& options) {
  if (!configs.ok) throw twinpick::InputError("pick-place motion", "configs", "must be a solved set (ok = true)");
  if (options.target_shape < -1 || options.target_shape >= collision.num_shapes())
    throw twinpick::InputError("pick-place motion", "target_shape", "must be -1 or a shape id of the collision model");
  if (!(options.close_dwell_s > 0.0) || !(options.open_dwell_s > 0.0))
    throw twinpick::InputError("pick-place motion", "close_dwell_s/open_dwell_s", "must be > 0 s");
  if (!(options.transfer_tcp_drop_m >= 0.0)) throw twinpick::InputError("pick-place motion", "transfer_tcp_drop_m", "must be >= 0 m");
  if (options.threads < 0) throw twinpick::InputError("pick-place motion", "threads", "must be >= 0 (0 = all cores)");

  const auto t_total = Clock::now();
  PickPlaceMotion motion;
  const auto& q = configs.q_rad;  // 0 pick, 1 pick approach, 2 pick entry, 3 place, 4 place approach, 5 place entry

  // The stages in the order they are planned; a failure reports the first one in this order that
  // failed, so the pick segments come first (they fail far more often than the roadmap to the pick
  // entry and cost less). A stage after a failed one is not started, a roadmap search after one
  // stops: the outcome is the serial order's whatever runs beside what.
  enum Stage { kPickApproach, kLift, kFromStart, kTransfer, kPlaceApproach, kRetreat, kToEnd, kNumStages };
  static const char* const kStageNames[kNumStages] = {"pick_approach",  "lift",    "from_start", "transfer",
                                                      "place_approach", "retreat", "to_end"};
  std::atomic<int> first_failed{kNumStages};
  std::array<std::string, kNumStages> failure;
  std::array<double, kNumStages> stage_s;
  stage_s.fill(-1.0);  // not run
  const auto failed_before = [&](int stage) { return first_failed.load() < stage; };

  CartesianResult approach, lift, place, retreat;
  PrmResult to_pick, transfer, to_end;
  Eigen::Isometry3d X_W_lift = Eigen::Isometry3d::Identity();
  std::unique_ptr<JointPathPlanner> start_planner;  // from_start's roadmap, reused by to_end

  // Every stage's work on the collision model it is given (true: done; *why: the failure).
  using StageWork = std::function<bool(kinematics::CollisionModel&, std::string*)>;
  std::array<StageWork, kNumStages> work;
  // pick_approach: entry -> approach -> grasp, straight, gripper open, target ignored by links 6-7.
  work[kPickApproach] = [&](kinematics::CollisionModel& model, std::string* why) {
    TargetIgnore ignore(model, options.target_shape);
    ignore.Set(true);
    approach = TrackThrough(kin, model, q[2], {kin.TcpPose(q[1]), kin.TcpPose(q[0])}, options.cartesian);
    *why = approach.message;
    return approach.ok;
  };
  // lift: straight up from the grasp to the entry height, gripper closed, target ignored as above.
  work[kLift] = [&](kinematics::CollisionModel& model, std::string* why) {
    TargetIgnore ignore(model, options.target_shape);
    ignore.Set(true);
    X_W_lift = kin.TcpPose(approach.q_path.back());
    X_W_lift.translation().z() = kin.TcpPose(q[2]).translation().z();
    lift = TrackThrough(kin, model, approach.q_path.back(), {X_W_lift}, options.cartesian);
    *why = lift.message;
    return lift.ok;
  };
  // from_start: joint-space path to the pick entry (target shape an obstacle like any other).
  work[kFromStart] = [&](kinematics::CollisionModel& model, std::string* why) {
    PrmOptions start_options = options.prm;
    start_options.stop_when = [&] { return failed_before(kFromStart); };
    start_planner = std::make_unique<JointPathPlanner>(kin, model, start_options);
    to_pick = start_planner->Plan(q_start, q[2]);
    *why = to_pick.message;
    return to_pick.ok;
  };
  // transfer: joint-space path lift -> place entry; the carried object's capsules (when given)
  // are checked with every state, and the TCP is kept above a floor below the two heights.
  work[kTransfer] = [&](kinematics::CollisionModel& model, std::string* why) {
    PrmOptions transfer_options = options.prm;
    transfer_options.tcp_floor_z_m =
        std::min(X_W_lift.translation().z(), kin.TcpPose(q[5]).translation().z()) - options.transfer_tcp_drop_m;
    transfer_options.carried.capsules_T = options.carried_capsules_T;
    transfer_options.carried.ignored_shape = options.target_shape;
    transfer_options.stop_when = [&] { return failed_before(kTransfer); };
    JointPathPlanner transfer_planner(kin, model, transfer_options);
    transfer = transfer_planner.Plan(lift.q_path.back(), q[5]);
    *why = transfer.message;
    return transfer.ok;
  };
  // place_approach: place entry -> approach -> place, straight, gripper closed.
  work[kPlaceApproach] = [&](kinematics::CollisionModel& model, std::string* why) {
    place = TrackThrough(kin, model, q[5], {kin.TcpPose(q[4]), kin.TcpPose(q[3])}, options.cartesian);
    *why = place.message;
    return place.ok;
  };
  // retreat: back along the approach axis, then up to the place entry, gripper open.
  work[kRetreat] = [&](kinematics::CollisionModel& model, std::string* why) {
    retreat = TrackThrough(kin, model, place.q_path.back(), {kin.TcpPose(q[4]), kin.TcpPose(q[5])}, options.cartesian);
    *why = retreat.message;
    return retreat.ok;
  };
  // to_end: joint-space path to the end configuration (the from_start roadmap reused).
  work[kToEnd] = [&](kinematics::CollisionModel&, std::string* why) {
    to_end = start_planner->Plan(retreat.q_path.back(), q_end);
    *why = to_end.message;
    return to_end.ok;
  };
  // Runs `stage` on `model` unless an earlier stage failed; records its time and its failure.
  const auto run = [&](int stage, kinematics::CollisionModel& model) {
    if (failed_before(stage)) return false;
    const auto t = Clock::now();
    std::string why;
    const bool ok = work[stage](model, &why);
    stage_s[stage] = Seconds(t);
    if (ok) return true;
    failure[stage] = why;
    for (int seen = first_failed.load(); stage < seen && !first_failed.compare_exchange_weak(seen, stage);) {
    }
    return false;
  };
  // Stages in turn on `model` until one fails.
  const auto run_all = [&](std::initializer_list<int> stages, kinematics::CollisionModel& model) {
    for (const int stage : stages)
      if (!run(stage, model)) return;
  };
  // Two threads: the pick side (approach, lift, transfer) on a copy of the model with its own
  // ignore marks, beside the start and place side (from_start, place approach, retreat) on the
  // caller's; one thread: every stage in order on the caller's.
  if (parallel::ResolveThreads(options.threads) >= 2) {
    kinematics::CollisionModel pick_model = collision.Clone();
    parallel::ParallelFor(2, 2, [&](int side) {
      if (side == 0) run_all({kPickApproach, kLift, kTransfer}, pick_model);
      else run_all({kFromStart, kPlaceApproach, kRetreat}, collision);
    });
  } else {
    run_all({kPickApproach, kLift, kFromStart, kTransfer, kPlaceApproach, kRetreat}, collision);
  }
  run(kToEnd, collision);
  for (int s = 0; s < kNumStages; ++s)
    if (stage_s[s] >= 0.0) motion.timings_s[kStageNames[s]] = stage_s[s];
  motion.timings_s["total"] = Seconds(t_total);
  if (const int s = first_failed.load(); s < kNumStages) {
    motion.ok = false;
    motion.failed_stage = kStageNames[s];
    motion.message = motion.failed_stage + ": " + failure[s];
    return motion;
  }

  // The trajectory in path order: from_start, the approach, close + dwell, the lift, the transfer,
  // the place approach, open + dwell, the retreat, to_end.
  twinpick::JointTrajectory& traj = motion.trajectory;
  AppendTimedPath(to_pick.q_path, 0.0, options.timing, &traj);
  AppendTimedPath(approach.q_path, 0.0, options.timing, &traj);
  AppendDwell(options.close_dwell_s, 1.0, &traj);
  AppendTimedPath(lift.q_path, 1.0, options.timing, &traj);
  AppendTimedPath(transfer.q_path, 1.0, options.timing, &traj);
  AppendTimedPath(place.q_path, 1.0, options.timing, &traj);
  AppendDwell(options.open_dwell_s, 0.0, &traj);
  AppendTimedPath(retreat.q_path, 0.0, options.timing, &traj);
  AppendTimedPath(to_end.q_path, 0.0, options.timing, &traj);
  motion.ok = true;
  motion.timings_s["total"] = Seconds(t_total);
  motion.message = "pick-and-place motion of " + std::to_string(traj.size()) + " knots, " +
                   std::to_string(traj.back().t_s) + " s";
  return motion;
}

}  // namespace twinpick::planner::motion
