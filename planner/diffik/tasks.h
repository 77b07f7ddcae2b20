#pragma once
// The objective terms of the differential IK (mink's tasks): each adds a weighted least-squares
// residual ||W (A dq - b)||^2 to the QP objective 1/2 x^T H x + g^T x of one configuration block.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/diffik/diffik.h"
#include "planner/diffik/se3.h"

namespace twinpick::planner::diffik {

// Frame task at the TCP: error e = log(X_WT^-1 X_W_target) as a twist [w; v] (the same vector
// in the TCP and in the target frame), and the task Jacobian J_task with
// e(q + dq) = e(q) - J_task dq + O(dq^2), so a step with J_task dq = gain e closes that fraction.
struct FrameTaskTerms {
  Vector6d error = Vector6d::Zero();
  Eigen::Matrix<double, 6, 7> jacobian = Eigen::Matrix<double, 6, 7>::Zero();
};
Vector6d FrameTaskError(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_W_target);
FrameTaskTerms FrameTaskErrorAndJacobian(const Eigen::Isometry3d& X_WT, const kinematics::Jacobian6x7& J_W,
                                         const Eigen::Isometry3d& X_W_target);

// Residual scales W of the frame task: orientation_weight * weights[0..2], position_weight * weights[3..5].
Vector6d FrameTaskScales(const FrameTask& task, const DiffIkOptions& options);

// Position [m] and rotation [rad] distance between two poses.
double PositionErrorM(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b);
double RotationErrorRad(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b);

// Adds ||diag(scales) (A x_block - b)||^2 to (H, g) for the variables [offset, offset + A.cols()).
void AddLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& scales, int offset,
                     Eigen::MatrixXd* H, Eigen::VectorXd* g);

// Posture task ||w_p (dq - gain (q_posture - q))||^2 and damping lambda ||dq||^2 on one block.
void AddPostureAndDamping(const Vector7d& q_rad, const Vector7d& q_posture_rad, const DiffIkOptions& options,
                          int offset, Eigen::MatrixXd* H, Eigen::VectorXd* g);

}  // namespace twinpick::planner::diffik
