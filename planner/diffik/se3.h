#pragma once
// SE(3) helpers for the differential IK, twists ordered [w; v] (angular, then linear), as the
// kinematics' Jacobians: exp/log, the adjoint, and the inverse left/right Jacobians of SE(3)
// that make the linearised pose errors exact to first order.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace twinpick::planner::diffik {

using Vector6d = Eigen::Matrix<double, 6, 1>;
using Matrix6d = Eigen::Matrix<double, 6, 6>;

// Skew matrix: Hat(a) b = a x b.
Eigen::Matrix3d Hat(const Eigen::Vector3d& a);

// Rotation vector of R (angle in [0, pi]) and its inverse.
Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R);
Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w);

// Twist xi = [w; v] with X = exp(xi^) and its inverse.
Vector6d LogSE3(const Eigen::Isometry3d& X);
Eigen::Isometry3d ExpSE3(const Vector6d& xi);

// Adjoint of X: maps a twist in X's child frame to its parent frame, [w; v] ordering.
Matrix6d Adjoint(const Eigen::Isometry3d& X);

// Inverse left Jacobian: exp(a) exp(xi) = exp(xi + JlInv(xi) a + O(a^2)).
// The inverse right Jacobian is JlInv(-xi): exp(xi) exp(a) = exp(xi + JlInv(-xi) a + O(a^2)).
Matrix6d LeftJacobianInverseSE3(const Vector6d& xi);

// Body Jacobian of the TCP from the kinematics' world Jacobian (world w, world velocity of the
// TCP point): rows expressed in the TCP frame.
Eigen::Matrix<double, 6, 7> BodyJacobian(const Eigen::Matrix3d& R_WT, const Eigen::Matrix<double, 6, 7>& J_W);

}  // namespace twinpick::planner::diffik
