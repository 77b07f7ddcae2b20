#pragma once
// The planners' world model, shared by the diffusion and baseline planners and the pre-place
// refinement: arm kinematics, the static cell (table, rack, obstacles) and every object as
// MuJoCo's compiled convex hull of its mesh (the target's hull ignored by the gripper while it
// grasps), the target's pose (the paper's input "target 6D pose") and upright axis.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "twin/cell_model.h"
#include "twin/scene.h"

namespace twinpick::planner::pickplace {

struct PlanningWorld {
  std::unique_ptr<kinematics::ArmKinematics> kin;
  std::unique_ptr<kinematics::CollisionModel> collision;
  int target_shape = -1;                                     // collision shape of the target
  Eigen::Isometry3d X_WO_pick = Eigen::Isometry3d::Identity();  // target body pose
  Eigen::Vector3d upright_axis_O = Eigen::Vector3d::UnitZ();
  kinematics::Vector7d q_ready_rad = kinematics::Vector7d::Zero();
};

// Throws twin::InputError when the scene's target index is out of range.
PlanningWorld BuildPlanningWorld(const mjModel& m, const mjData& d, const twin::CellIndex& idx,
                                 const twin::Scene& scene);

// World pose of body `body` in d.
Eigen::Isometry3d BodyPoseW(const mjData& d, int body);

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
