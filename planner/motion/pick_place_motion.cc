// The whole pick-and-place as one timed joint trajectory: PRM to the pick entry, straight
// approach and grasp, close, straight lift, PRM transfer, straight place, open, straight
// retreat, PRM to the end configuration.
#include "planner/motion/pick_place_motion.h"

#include <algorithm>
#include <chrono>
#include <string>
#include <vector>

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

  const auto t_total = Clock::now();
  PickPlaceMotion motion;
  twinpick::JointTrajectory& traj = motion.trajectory;
  const auto& q = configs.q_rad;  // 0 pick, 1 pick approach, 2 pick entry, 3 place, 4 place approach, 5 place entry
  TargetIgnore ignore(collision, options.target_shape);
  const auto fail = [&](const std::string& stage, const std::string& message) {
    motion.ok = false;
    motion.failed_stage = stage;
    motion.message = stage + ": " + message;
    motion.timings_s["total"] = Seconds(t_total);
    return motion;
  };

  // The straight pick segments first: they fail far more often than the roadmap to the pick
  // entry and cost less, and they start from the entry configuration, not from that path's end.
  // pick_approach: entry -> approach -> grasp, straight, gripper open, target ignored by links 6-7.
  auto t = Clock::now();
  ignore.Set(true);
  const CartesianResult approach = TrackThrough(kin, collision, q[2], {kin.TcpPose(q[1]), kin.TcpPose(q[0])}, options.cartesian);
  motion.timings_s["pick_approach"] = Seconds(t);
  if (!approach.ok) return fail("pick_approach", approach.message);

  // lift: straight up from the grasp to the entry height, gripper closed.
  t = Clock::now();
  Eigen::Isometry3d X_W_lift = kin.TcpPose(approach.q_path.back());
  X_W_lift.translation().z() = kin.TcpPose(q[2]).translation().z();
  const CartesianResult lift = TrackThrough(kin, collision, approach.q_path.back(), {X_W_lift}, options.cartesian);
  motion.timings_s["lift"] = Seconds(t);
  if (!lift.ok) return fail("lift", lift.message);
  ignore.Set(false);

  // from_start: joint-space path to the pick entry (target shape an obstacle like any other).
  t = Clock::now();
  JointPathPlanner planner(kin, collision, options.prm);
  const PrmResult to_pick = planner.Plan(q_start, q[2]);
  motion.timings_s["from_start"] = Seconds(t);
  if (!to_pick.ok) return fail("from_start", to_pick.message);

  // The trajectory in path order: from_start, the approach, close + dwell, the lift.
  AppendTimedPath(to_pick.q_path, 0.0, options.timing, &traj);
  AppendTimedPath(approach.q_path, 0.0, options.timing, &traj);
  AppendDwell(options.close_dwell_s, 1.0, &traj);
  AppendTimedPath(lift.q_path, 1.0, options.timing, &traj);

  // transfer: joint-space path lift -> place entry; the carried object's capsules (when given)
  // are checked with every state, and the TCP is kept above a floor below the two heights.
  t = Clock::now();
  PrmOptions transfer_options = options.prm;
  transfer_options.tcp_floor_z_m =
      std::min(X_W_lift.translation().z(), kin.TcpPose(q[5]).translation().z()) - options.transfer_tcp_drop_m;
  transfer_options.carried.capsules_T = options.carried_capsules_T;
  transfer_options.carried.ignored_shape = options.target_shape;
  JointPathPlanner transfer_planner(kin, collision, transfer_options);
  const PrmResult transfer = transfer_planner.Plan(lift.q_path.back(), q[5]);
  motion.timings_s["transfer"] = Seconds(t);
  if (!transfer.ok) return fail("transfer", transfer.message);
  AppendTimedPath(transfer.q_path, 1.0, options.timing, &traj);

  // place_approach: place entry -> approach -> place, straight, gripper closed.
  t = Clock::now();
  const CartesianResult place = TrackThrough(kin, collision, q[5], {kin.TcpPose(q[4]), kin.TcpPose(q[3])}, options.cartesian);
  motion.timings_s["place_approach"] = Seconds(t);
  if (!place.ok) return fail("place_approach", place.message);
  AppendTimedPath(place.q_path, 1.0, options.timing, &traj);
  AppendDwell(options.open_dwell_s, 0.0, &traj);

  // retreat: back along the approach axis, then up to the place entry, gripper open.
  t = Clock::now();
  const CartesianResult retreat =
      TrackThrough(kin, collision, place.q_path.back(), {kin.TcpPose(q[4]), kin.TcpPose(q[5])}, options.cartesian);
  motion.timings_s["retreat"] = Seconds(t);
  if (!retreat.ok) return fail("retreat", retreat.message);
  AppendTimedPath(retreat.q_path, 0.0, options.timing, &traj);

  // to_end: joint-space path to the end configuration (same model as from_start: roadmap reused).
  t = Clock::now();
  const PrmResult to_end = planner.Plan(retreat.q_path.back(), q_end);
  motion.timings_s["to_end"] = Seconds(t);
  if (!to_end.ok) return fail("to_end", to_end.message);
  AppendTimedPath(to_end.q_path, 0.0, options.timing, &traj);

  motion.ok = true;
  motion.timings_s["total"] = Seconds(t_total);
  motion.message = "pick-and-place motion of " + std::to_string(traj.size()) + " knots, " +
                   std::to_string(traj.back().t_s) + " s";
  return motion;
}

}  // namespace twinpick::planner::motion
