#pragma once
// Dense motion for a pick-and-place: straight Cartesian segments tracked by Diff-IK at
// <= 5 mm spacing (checked against 2 mm / 1 deg), OMPL PRM in joint space between the lift
// poses with the same collision model, path simplification, time parametrisation within the
// Panda's velocity and (conservative) acceleration limits, gripper close/open with dwell.
#include <array>
#include <cstdint>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planner/diffik/diffik.h"
#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "common/trajectory.h"

namespace twinpick::planner::motion {

using kinematics::Vector7d;

struct CartesianOptions {
  double max_spacing_m = 0.005;
  double position_tol_m = 0.002;
  double rotation_tol_rad = 1.0 * 3.14159265358979 / 180.0;
  diffik::DiffIkOptions diffik;
  // (added) Waypoint rotation step bound, and the largest joint change between consecutive
  // waypoints before the segment is rejected as an IK branch jump.
  double max_rotation_step_rad = 1.0 * 3.14159265358979 / 180.0;
  double max_joint_jump_rad = 0.1;
};

struct CartesianResult {
  bool ok = false;
  std::string message;
  std::vector<Vector7d> q_path;   // one configuration per waypoint, first = start
  double max_position_error_m = 0.0;
  double max_rotation_error_rad = 0.0;
};

// Track the straight line (linear in position, slerp in rotation) from the TCP pose at q_start
// to X_W_end.
CartesianResult TrackStraightSegment(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                     const Vector7d& q_start, const Eigen::Isometry3d& X_W_end,
                                     const CartesianOptions& options = {});

// A carried object's collision geometry (issue 10): capsules fixed in the TCP frame, checked
// against the environment (not against the robot, not against ignored_shape — the object's own
// shape where it was picked up) at margin_m by the PRM's validity test.
struct CarriedCapsule {
  Eigen::Vector3d a_T_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_T_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
};
// The capsule covering points of a carried shape (world frame) in the TCP frame of a grasp at
// X_WH: their box grown by grow_m, one capsule along its longest side whose radius covers the
// box's cross-section. Radius 0 for no points.
CarriedCapsule BoundingCapsule_T(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Isometry3d& X_WH,
                                 double grow_m);

struct CarriedObject {
  std::vector<CarriedCapsule> capsules_T;  // empty: nothing carried
  int ignored_shape = -1;
  double margin_m = 0.005;
};

struct PrmOptions {
  double roadmap_time_s = 0.2;      // roadmap construction budget
  double solve_time_s = 1.0;        // query budget
  double collision_margin_m = 0.01;
  double edge_resolution_rad = 0.02;// max joint step when checking an edge
  bool simplify = true;
  std::uint64_t seed = 1;
  // (added) States whose TCP is below this world height [m] are invalid (a crude keep-out for
  // a carried object, which the collision model does not contain). -inf = off.
  double tcp_floor_z_m = -std::numeric_limits<double>::infinity();
  // (added) Self-collision margin [m]; collision_margin_m applies to the environment. Some
  // non-adjacent proxies are only ~6 mm apart at the ready pose, so the environment margin
  // cannot be used for self pairs.
  double self_margin_m = 0.002;
  // (added) Roadmap growth adds at most this many (checked) milestones per call, within
  // roadmap_time_s; the count usually binds first, which keeps the roadmap reproducible.
  int roadmap_milestones = 1000;
  // (added, issue 10) The object in the hand during a transfer; empty = none.
  CarriedObject carried;
  // Optional: polled while the roadmap grows and while a query searches; true stops them (the
  // query fails). BuildPickPlaceMotion stops a search whose result can no longer matter.
  std::function<bool()> stop_when;
};

struct PrmResult {
  bool ok = false;
  std::string message;
  std::vector<Vector7d> q_path;     // from q_from to q_to, collision-free at the margin
  double planning_time_s = 0.0;
  int roadmap_vertices = 0;         // (added) roadmap size after the query
};

// Joint-space path between two configurations (OMPL PRM/LazyPRM) with the collision model.
// (A fresh JointPathPlanner and one query: the direct joint-space motion when it is free, else
// a roadmap grown for roadmap_time_s and a LazyPRM query of at most solve_time_s.)
PrmResult PlanJointPath(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                        const Vector7d& q_from, const Vector7d& q_to, const PrmOptions& options = {});

// (added) A reusable OMPL LazyPRM roadmap over one collision model. Milestones are checked when
// the roadmap grows; edges are checked lazily at query time and their validity is cached, so
// later queries on the same scene are cheaper. kin and collision must outlive the planner.
// After changing the collision model (SetIgnored, new shapes) call ResetValidity().
// Determinism: OMPL's global seed is set once per process (the first planner's options.seed);
// results also depend on how many OMPL samplers were created before and on time budgets.
class JointPathPlanner {
 public:
  JointPathPlanner(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                   const PrmOptions& options = {});
  ~JointPathPlanner();
  JointPathPlanner(const JointPathPlanner&) = delete;
  JointPathPlanner& operator=(const JointPathPlanner&) = delete;

  // Add up to roadmap_milestones collision-free milestones within time_s of wall time; returns
  // the roadmap size.
  int GrowRoadmap(double time_s);
  // One query: start/goal checks, the direct motion if free, else (growing the roadmap for
  // roadmap_time_s when it is empty) a LazyPRM query of at most solve_time_s, simplified and
  // densely re-checked.
  PrmResult Plan(const Vector7d& q_from, const Vector7d& q_to);
  // Forget the cached validity of milestones and edges.
  void ResetValidity();
  int roadmap_vertices() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// (added) The planner's validity test: q inside the joint limits, no environment pair closer
// than env_margin_m, no self pair closer than self_margin_m.
bool ConfigurationFree(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                       const Vector7d& q_rad, double env_margin_m, double self_margin_m);

// (added) Why q is invalid: joint limits, environment pairs closer than env_margin_m ("<proxy
// geom> vs <shape> at d mm") and self pairs closer than self_margin_m; "" when it is valid.
std::string DescribeCollision(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                              const Vector7d& q_rad, double env_margin_m, double self_margin_m = 0.0);

struct TimingOptions {
  Eigen::Matrix<double, 7, 1> v_max_rad_s;   // default: 0.5 x Panda limits (FACTS §4)
  Eigen::Matrix<double, 7, 1> a_max_rad_s2;  // default: conservative 2 rad/s^2
  double knot_period_s = 0.02;
  TimingOptions();
};

// Time-parametrise a joint path (through every waypoint, within v/a limits), appending knots
// with the given gripper command to `out` starting at out's last time (or 0).
// (added) The path is one curve in joint space parametrised by arc length: a speed limit per
// segment from v_max, an acceleration budget shared between the tangential part and the
// direction changes at the waypoints (sharp corners are passed almost at rest, dense smooth
// paths without stopping), forward/backward passes, trapezoids per segment, knots every
// knot_period_s (the duration is stretched to a whole number of periods). When out is not
// empty, q_path.front() must equal out's last knot (InputError otherwise).
void AppendTimedPath(const std::vector<Vector7d>& q_path, double gripper, const TimingOptions& timing,
                     twinpick::JointTrajectory* out);
// Hold the last configuration for duration_s with a new gripper command (knots every 20 ms,
// the command applies from the first of them). out must not be empty (InputError).
void AppendDwell(double duration_s, double gripper, twinpick::JointTrajectory* out);

// The whole pick-and-place from the six configurations of diffik::SolvePickPlace: start ->
// PRM -> pick entry -> approach -> grasp (straight), close + dwell, lift straight up to the
// entry height, PRM to the place entry, straight down to approach -> place, open + dwell,
// retreat straight up to the place entry, PRM back to q_end.
struct PickPlaceMotionOptions {
  CartesianOptions cartesian;
  PrmOptions prm;
  TimingOptions timing;
  double close_dwell_s = 1.0;
  double open_dwell_s = 0.8;
  int target_shape = -1;            // collision shape of the target object (ignored for the gripper near it)
  // (added) During the transfer the TCP stays above min(lift, place entry height) minus this.
  double transfer_tcp_drop_m = 0.10;
  // (added, issue 10) The carried object's capsules (TCP frame), checked during the transfer;
  // its ignored_shape is set to target_shape. Empty: only the TCP floor above keeps it clear.
  std::vector<CarriedCapsule> carried_capsules_T;
  // Threads for the stages (0 = all cores): with two, the pick side (approach, lift, transfer)
  // runs on a copy of the collision model beside the start and place side (from_start, place
  // approach, retreat); the motion is the same for any count.
  int threads = 1;
};

struct PickPlaceMotion {
  bool ok = false;
  // "" or the first stage that failed, in the order they are planned: "pick_approach", "lift"
  // (the straight pick segments, before the roadmap), "from_start", "transfer", "place_approach",
  // "retreat", "to_end"
  std::string failed_stage;
  std::string message;
  twinpick::JointTrajectory trajectory;
  std::map<std::string, double> timings_s;  // per stage planning time
};

PickPlaceMotion BuildPickPlaceMotion(const kinematics::ArmKinematics& kin, kinematics::CollisionModel& collision,
                                     const diffik::PickPlaceConfigurations& configs,
                                     const Vector7d& q_start, const Vector7d& q_end,
                                     const PickPlaceMotionOptions& options = {});

}  // namespace twinpick::planner::motion
