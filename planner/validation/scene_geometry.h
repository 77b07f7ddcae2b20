#pragma once
// The scene as the offline checks see it: the robot's kinematics and collision proxies, the
// static environment (table, rack, obstacles, floor) and every object as MuJoCo's compiled
// convex hull at its resting pose, plus the objects' hull vertices for the gripper checks.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "twin/cell_model.h"

namespace twinpick::planner::validation {

struct ObjectGeometry {
  std::string name;                        // "obj_<i>"
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();  // body pose at rest
  Eigen::Vector3d p_W_com = Eigen::Vector3d::Zero();       // centre of mass at rest (what the judge places)
  std::vector<Eigen::Vector3d> vertices_W; // hull vertices of its mesh geoms at rest [m]
  Eigen::Vector3d box_lo_O = Eigen::Vector3d::Zero(), box_hi_O = Eigen::Vector3d::Zero();  // bounds in the body frame
  std::vector<int> shapes;                 // its shape ids in the collision model
};

// Built once per (model, resting state). d must hold the scene at rest with kinematics
// computed (mj_forward); the arm's configuration in d does not matter.
class SceneGeometry {
 public:
  SceneGeometry(const mjModel& m, const mjData& d, const twin::CellIndex& idx);
  const kinematics::ArmKinematics& kinematics() const { return *kin_; }
  kinematics::CollisionModel& collision() { return *collision_; }
  const std::vector<ObjectGeometry>& objects() const { return objects_; }

 private:
  std::unique_ptr<kinematics::ArmKinematics> kin_;
  std::unique_ptr<kinematics::CollisionModel> collision_;
  std::vector<ObjectGeometry> objects_;
};

// Distance [m] from a world point to an object's body-frame bounding box (0 inside).
double DistanceToObjectBox(const ObjectGeometry& object, const Eigen::Vector3d& p_W);

}  // namespace twinpick::planner::validation
