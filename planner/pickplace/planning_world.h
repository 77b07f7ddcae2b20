#pragma once
// The perception planners' world model (issue 10), built from a sensors-only request: arm
// kinematics and the static cell from the cell's MJCF, the objects as the depth frames show
// them (planner/perception/depth_world.h: observed surfaces + their shadows, the target apart,
// ignored by the gripper while it grasps), and the target as perceived: its frame (the pose
// estimate's rotation, origin at the observed footprint centre on the table), its completed
// shape and the place height that shape gives.
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "planner/motion/pick_place_motion.h"
#include "planner/perception/depth_world.h"
#include "planner/pickplace/pick_place_planner.h"

namespace twinpick::planner::pickplace {

struct PlanningWorld {
  std::unique_ptr<kinematics::ArmKinematics> kin;
  std::unique_ptr<kinematics::CollisionModel> collision;
  int target_shape = -1;                                        // the target's voxels (collision shape)
  int obstacle_shape = -1;                                      // everything else seen (-1: nothing seen)
  Eigen::Isometry3d X_WO_pick = Eigen::Isometry3d::Identity();  // the perceived target frame
  Eigen::Vector3d upright_axis_O = Eigen::Vector3d::UnitZ();
  Eigen::Vector3d place_target_W_m = Eigen::Vector3d::Zero();   // cell's place target raised by base_offset_m
  double base_offset_m = 0.0;    // lowest point of the uprighted shape below the frame origin
  perception::PerceivedObject object;                           // extent, completed shape (world)
  std::vector<Eigen::Vector3d> object_points_O;                 // completed shape in the target frame
  int obstacle_voxels = 0;
  double voxel_m = 0.01;                                        // depth world voxel edge
  kinematics::Vector7d q_ready_rad = kinematics::Vector7d::Zero();
  double build_s = 0.0;                                         // time to build the depth world
};

// Throws twinpick::InputError when the request is malformed or the target cannot be perceived
// (fewer than 20 target points in the pick region).
PlanningWorld BuildPlanningWorld(const PickPlaceRequest& request);

// Both perception planners' first stage: the TSDF volumes of frames[0] (RequestPerception) and
// the world (BuildPlanningWorld), side by side on `threads` (the TSDF's error first when both
// fail). Adds each one's own time to timings_s: "tsdf", "world_model", "collision_world".
struct PerceivedRequest {
  perception::PerceptionInput perception;
  PlanningWorld world;
};
PerceivedRequest PerceiveRequest(const PickPlaceRequest& request, int threads, std::map<std::string, double>* timings_s);

// The carried object's collision capsule in the TCP frame for a grasp at X_WH_pick: the
// completed shape's box in the hand frame covered by one capsule along its longest side.
std::vector<motion::CarriedCapsule> CarriedCapsules_T(const PlanningWorld& world, const Eigen::Isometry3d& X_WH_pick);

// Failure class of a failed motion stage: the joint-space stages are PRM, the straight
// segments trajectory.
inline bool IsPrmStage(const std::string& stage) {
  return stage == "from_start" || stage == "transfer" || stage == "to_end" || stage.find("prm") != std::string::npos;
}

// Links whose collision with the target is ignored at the grasp (the gripper).
inline const std::vector<int>& GraspIgnoredLinks() {
  static const std::vector<int> links = {7};
  return links;
}

}  // namespace twinpick::planner::pickplace
