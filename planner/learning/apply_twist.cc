// ApplyTwist: move a hand pose by a world-axes twist about its TCP point.
#include <Eigen/Geometry>

#include "planner/learning/grasp_networks.h"

namespace twinpick::planner::learning {

Eigen::Isometry3d ApplyTwist(const Eigen::Isometry3d& X_WH, const Vector6d& V, double dt_s) {
  // Rotation: exp([w] dt) applied on the left (world axes); translation: the TCP point moves by v dt.
  const Eigen::Vector3d rotation_vector = V.head<3>() * dt_s;
  const double angle_rad = rotation_vector.norm();
  Eigen::Matrix3d R_delta = Eigen::Matrix3d::Identity();
  if (angle_rad > 1e-12) R_delta = Eigen::AngleAxisd(angle_rad, rotation_vector / angle_rad).toRotationMatrix();
  Eigen::Isometry3d X_new = Eigen::Isometry3d::Identity();
  X_new.linear() = R_delta * X_WH.linear();
  X_new.translation() = X_WH.translation() + V.tail<3>() * dt_s;
  return X_new;
}

}  // namespace twinpick::planner::learning
