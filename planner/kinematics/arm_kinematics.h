#pragma once
// Fast fixed-size kinematics of the Panda + gripper, read once from the cell's compiled MJCF
// (one source of truth: body offsets, joint axes and the TCP site come from mjModel; no
// second hand-written copy of the robot). Spatial quantities are in the world frame W.
// Jacobian convention: rows 0-2 angular velocity w, rows 3-5 linear velocity v of the point,
// i.e. V = [w; v] = J q_dot (the paper's xi = [w; v]).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "twin/cell_model.h"

namespace twinpick::planner::kinematics {

using Vector7d = Eigen::Matrix<double, 7, 1>;
using Jacobian6x7 = Eigen::Matrix<double, 6, 7>;
using Jacobian3x7 = Eigen::Matrix<double, 3, 7>;

// A robot collision proxy: a capsule (segment a_L-b_L, radius) or a sphere (a_L == b_L) fixed
// on link `link` (1..7; the gripper counts as link 7, at the model's open configuration).
struct CapsuleProxy {
  int link = 0;
  Eigen::Vector3d a_L = Eigen::Vector3d::Zero();
  Eigen::Vector3d b_L = Eigen::Vector3d::Zero();
  double radius_m = 0.0;
  std::string geom_name;
};

class ArmKinematics {
 public:
  // Link frames of one configuration: X_WL[0] = base (panda_link0), X_WL[i] = panda_link<i>.
  struct Frames {
    std::array<Eigen::Isometry3d, 8> X_WL;
    Eigen::Isometry3d X_WT;                  // TCP site
    std::array<Eigen::Vector3d, 7> axis_W;   // joint i+1 axis in world
    std::array<Eigen::Vector3d, 7> origin_W; // joint i+1 origin in world
  };

  // Reads the chain panda_link0..7, the joints and the tcp site from m; proxies from the
  // collision geoms (contype/conaffinity != 0) of the arm and gripper bodies.
  ArmKinematics(const mjModel& m, const twin::CellIndex& idx);

  void ComputeFrames(const Vector7d& q_rad, Frames* frames) const;
  Eigen::Isometry3d TcpPose(const Vector7d& q_rad) const;
  // The fast path: TCP pose and its 6x7 Jacobian (target <= 1 us).
  void TcpPoseAndJacobian(const Vector7d& q_rad, Eigen::Isometry3d* X_WT, Jacobian6x7* J) const;
  // Linear velocity Jacobian of a point rigidly attached to link `link` (1..7), at world p_W.
  Jacobian3x7 PointJacobian(const Frames& frames, int link, const Eigen::Vector3d& p_W) const;
  // Full 6x7 Jacobian of a point on link `link` (angular rows, then linear rows).
  Jacobian6x7 FrameJacobian(const Frames& frames, int link, const Eigen::Vector3d& p_W) const;

  const std::vector<CapsuleProxy>& proxies() const { return proxies_; }
  const Vector7d& q_min_rad() const { return q_min_rad_; }
  const Vector7d& q_max_rad() const { return q_max_rad_; }
  const Eigen::Isometry3d& X_L7T() const { return X_L7T_; }  // TCP in link-7 frame

 private:
  std::array<Eigen::Isometry3d, 7> X_PL_;  // link i+1 in its parent at q = 0
  Eigen::Isometry3d X_WL0_;
  Eigen::Isometry3d X_L7T_;
  Vector7d q_min_rad_, q_max_rad_;
  std::vector<CapsuleProxy> proxies_;
  // Added by the implementation: hinge axis and anchor in the link frame, and the joint
  // value at which X_PL_ holds (MuJoCo turns a hinge by q - qpos0).
  std::array<Eigen::Vector3d, 7> axis_L_;
  std::array<Eigen::Vector3d, 7> anchor_L_;
  Vector7d q_ref_rad_;
};

// Pose of body `body` in the frame of its ancestor `ancestor`, every joint in between at qpos0
// (MuJoCo's body_pos/body_quat hold the frames at qpos0). Throws twinpick::InputError when
// `ancestor` is not an ancestor of `body` (or the body itself).
Eigen::Isometry3d BodyInAncestor(const mjModel& m, int body, int ancestor);

// The robot's collision proxies, read from m: one per geom with contype|conaffinity != 0 on a
// panda_link<i> body (link i; link 0 = the fixed base) or a gripper_* body (link 7, at qpos0 =
// open). Capsules and spheres as they are; cylinders, boxes, ellipsoids and meshes become a
// covering capsule (docs/kinematics.md). Endpoints in the link frame.
std::vector<CapsuleProxy> ReadRobotProxies(const mjModel& m, const twin::CellIndex& idx);

}  // namespace twinpick::planner::kinematics
