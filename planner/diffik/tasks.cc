#include "planner/diffik/tasks.h"

namespace twinpick::planner::diffik {

Vector6d FrameTaskError(const Eigen::Isometry3d& X_WT, const Eigen::Isometry3d& X_W_target) {
  return LogSE3(X_WT.inverse() * X_W_target);
}

FrameTaskTerms FrameTaskErrorAndJacobian(const Eigen::Isometry3d& X_WT, const kinematics::Jacobian6x7& J_W,
                                         const Eigen::Isometry3d& X_W_target) {
  // X_TG(q + dq) = exp(-J_body dq) X_TG(q)  =>  de = -JlInv(e) J_body dq.
  FrameTaskTerms t;
  t.error = FrameTaskError(X_WT, X_W_target);
  t.jacobian = LeftJacobianInverseSE3(t.error) * BodyJacobian(X_WT.linear(), J_W);
  return t;
}

Vector6d FrameTaskScales(const FrameTask& task, const DiffIkOptions& options) {
  Vector6d s;
  s.head<3>() = options.orientation_weight * task.weights.head<3>();
  s.tail<3>() = options.position_weight * task.weights.tail<3>();
  return s;
}

double PositionErrorM(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b) {
  return (X_a.translation() - X_b.translation()).norm();
}

double RotationErrorRad(const Eigen::Isometry3d& X_a, const Eigen::Isometry3d& X_b) {
  return LogSO3(X_a.linear().transpose() * X_b.linear()).norm();
}

void AddLeastSquares(const Eigen::MatrixXd& A, const Eigen::VectorXd& b, const Eigen::VectorXd& scales, int offset,
                     Eigen::MatrixXd* H, Eigen::VectorXd* g) {
  // 1/2 x^T H x + g^T x = ||S (A x - b)||^2 + const: H += 2 A^T S^2 A, g -= 2 A^T S^2 b.
  const Eigen::VectorXd s2 = scales.array().square();
  const int n = static_cast<int>(A.cols());
  const Eigen::MatrixXd WA = s2.asDiagonal() * A;
  H->block(offset, offset, n, n).noalias() += 2.0 * A.transpose() * WA;
  g->segment(offset, n).noalias() -= 2.0 * WA.transpose() * b;
}

void AddPostureAndDamping(const Vector7d& q_rad, const Vector7d& q_posture_rad, const DiffIkOptions& options,
                          int offset, Eigen::MatrixXd* H, Eigen::VectorXd* g) {
  const double wp2 = options.posture_weight * options.posture_weight;
  H->block<7, 7>(offset, offset).diagonal().array() += 2.0 * (wp2 + options.damping);
  g->segment<7>(offset) -= 2.0 * wp2 * options.task_gain * (q_posture_rad - q_rad);
}

}  // namespace twinpick::planner::diffik
