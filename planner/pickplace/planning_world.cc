// The perception planners' world from a sensors-only request (planning_world.h).
#include "planner/pickplace/planning_world.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <string>

#include "planner/parallel/parallel_for.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {

PlanningWorld BuildPlanningWorld(const PickPlaceRequest& request) {
  const twin::StaticCell& cell = *request.cell;
  const PlannerOptions& o = request.options;
  PlanningWorld w;
  w.kin = std::make_unique<kinematics::ArmKinematics>(*cell.model, cell.idx);
  w.collision = std::make_unique<kinematics::CollisionModel>(*cell.model, *cell.data, cell.idx, *w.kin);

  // The depth world over the pick square (grown by the margin).
  const auto t0 = std::chrono::steady_clock::now();
  perception::DepthWorldOptions dw = o.depth_world;
  perception::SetPickRegion(cell.pick_area_centre_W_m, cell.pick_area_side_m, o.pick_region_margin_m,
                            cell.table_top_z_m, dw.region_max_W_m.z() - dw.region_min_W_m.z(), &dw);
  // The arm at capture time, as capsules: its own points are not obstacles.
  kinematics::ArmKinematics::Frames frames;
  w.kin->ComputeFrames(request.q_capture_rad, &frames);
  struct Capsule {
    Eigen::Vector3d a, b;
    double r;
  };
  std::vector<Capsule> arm;
  Eigen::Vector3d arm_lo = Eigen::Vector3d::Constant(INFINITY), arm_hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const kinematics::CapsuleProxy& p : w.kin->proxies()) {
    const Eigen::Isometry3d& X = frames.X_WL[p.link];
    Capsule c{X * p.a_L, X * p.b_L, p.radius_m + o.robot_filter_margin_m};
    arm_lo = arm_lo.cwiseMin(Eigen::Vector3d(c.a.cwiseMin(c.b).array() - c.r));
    arm_hi = arm_hi.cwiseMax(Eigen::Vector3d(c.a.cwiseMax(c.b).array() + c.r));
    arm.push_back(c);
  }
  // A pixel is the arm's when its ray, camera to point, passes within the grown capsules: the
  // arm's surface and the mixed depths at its silhouette both go.
  const auto on_arm = [&arm, arm_lo, arm_hi](const Eigen::Vector3d& p, const Eigen::Vector3d& camera) {
    if ((p.cwiseMax(camera).array() < arm_lo.array()).any() || (p.cwiseMin(camera).array() > arm_hi.array()).any())
      return false;
    for (const Capsule& c : arm)
      if (kinematics::CapsuleCapsuleDistance(camera, p, 0.0, c.a, c.b, c.r).distance_m < 0.0) return true;
    return false;
  };
  const perception::DepthWorld depth = perception::BuildDepthWorld(request.frames, request.target_label,
                                                                   cell.table_top_z_m, dw, on_arm);
  w.object = perception::PerceiveObject(depth);
  if (!w.object.ok)
    throw twinpick::InputError("pick-place request", "frames[0].mask",
                           "the target shows only " + std::to_string(w.object.observed_points) +
                               " point(s) above the table inside the pick region; at least 20 are needed");
  // Collision shapes: the other objects (observed + hidden) and the target, spheres of half a voxel.
  if (!depth.obstacle_voxels_W.empty())
    w.obstacle_shape = w.collision->AddPointCloud(depth.obstacle_voxels_W, depth.voxel_m, "seen_objects");
  w.target_shape = w.collision->AddPointCloud(depth.target_voxels_W, depth.voxel_m, "target");
  w.obstacle_voxels = static_cast<int>(depth.obstacle_voxels_W.size());
  w.voxel_m = depth.voxel_m;

  // The perceived target frame and its completed shape in it.
  w.X_WO_pick.linear() = request.target.X_WO.linear();
  w.X_WO_pick.translation() = w.object.footprint_centre_W_m;
  w.upright_axis_O = request.target.upright_axis_O.normalized();
  const Eigen::Isometry3d X_OW = w.X_WO_pick.inverse();
  for (const Eigen::Vector3d& p : w.object.points_W) w.object_points_O.push_back(X_OW * p);
  // Place height: the lowest point of the shape once its upright axis is turned onto +z.
  const Eigen::Vector3d up_W = w.X_WO_pick.linear() * w.upright_axis_O;
  const Eigen::Matrix3d R_fix = Eigen::Quaterniond::FromTwoVectors(up_W, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  double lowest = INFINITY;
  for (const Eigen::Vector3d& p : w.object.points_W) lowest = std::min(lowest, (R_fix * (p - w.X_WO_pick.translation())).z());
  w.base_offset_m = -(lowest - 0.5 * depth.voxel_m);
  w.place_target_W_m = cell.place_target_W_m + Eigen::Vector3d(0, 0, w.base_offset_m);
  w.build_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  for (int j = 0; j < 7; ++j) w.q_ready_rad[j] = twin::kReadyPoseRad[j];
  return w;
}

std::vector<motion::CarriedCapsule> CarriedCapsules_T(const PlanningWorld& world, const Eigen::Isometry3d& X_WH_pick) {
  // The completed shape's voxel centres grown by half a voxel.
  if (world.object.points_W.empty()) return {};
  return {motion::BoundingCapsule_T(world.object.points_W, X_WH_pick, 0.5 * world.voxel_m)};
}

PerceivedRequest PerceiveRequest(const PickPlaceRequest& request, int threads, std::map<std::string, double>* timings_s) {
  using Clock = std::chrono::steady_clock;
  PerceivedRequest out;
  double tsdf_s = 0.0, world_s = 0.0;
  // Task 0 the TSDF volumes, task 1 the world: independent reads of the same frames.
  parallel::ParallelFor(2, threads, [&](int task) {
    const auto t0 = Clock::now();
    if (task == 0) {
      out.perception = RequestPerception(request);
      tsdf_s = std::chrono::duration<double>(Clock::now() - t0).count();
    } else {
      out.world = BuildPlanningWorld(request);
      world_s = std::chrono::duration<double>(Clock::now() - t0).count();
    }
  });
  (*timings_s)["tsdf"] += tsdf_s;
  (*timings_s)["world_model"] += world_s;
  (*timings_s)["collision_world"] += out.world.build_s;
  return out;
}

}  // namespace twinpick::planner::pickplace
