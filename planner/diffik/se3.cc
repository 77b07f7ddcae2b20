#include "planner/diffik/se3.h"

#include <cmath>

namespace twinpick::planner::diffik {
namespace {

// Below this angle [rad] the closed forms lose digits: use their Taylor series.
constexpr double kSmallAngleRad = 1e-3;

// Left Jacobian of SO(3) and its inverse.
Eigen::Matrix3d LeftJacobianSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  double a, b;
  if (t < kSmallAngleRad) {
    a = 0.5 - t * t / 24.0;
    b = 1.0 / 6.0 - t * t / 120.0;
  } else {
    a = (1.0 - std::cos(t)) / (t * t);
    b = (t - std::sin(t)) / (t * t * t);
  }
  return Eigen::Matrix3d::Identity() + a * W + b * W * W;
}

Eigen::Matrix3d LeftJacobianInverseSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  const Eigen::Matrix3d W = Hat(w);
  // 1/t^2 - cot(t/2)/(2t), stable up to t = pi.
  const double c = t < kSmallAngleRad ? 1.0 / 12.0 + t * t / 720.0
                                      : 1.0 / (t * t) - 1.0 / (2.0 * t * std::tan(0.5 * t));
  return Eigen::Matrix3d::Identity() - 0.5 * W + c * W * W;
}

// The coupling block Q(v, w) of the SE(3) left Jacobian [[J, 0], [Q, J]] (Barfoot's form).
Eigen::Matrix3d CouplingQ(const Eigen::Vector3d& w, const Eigen::Vector3d& v) {
  const double t = w.norm();
  const Eigen::Matrix3d P = Hat(w), R = Hat(v);
  double c1, c2, c3;
  if (t < kSmallAngleRad) {
    const double t2 = t * t;
    c1 = 1.0 / 6.0 - t2 / 120.0;
    c2 = 1.0 / 24.0 - t2 / 720.0;
    c3 = 1.0 / 120.0 - t2 / 2520.0;
  } else {
    const double s = std::sin(t), co = std::cos(t);
    c1 = (t - s) / (t * t * t);
    c2 = (t * t + 2.0 * co - 2.0) / (2.0 * t * t * t * t);
    c3 = (2.0 * t - 3.0 * s + t * co) / (2.0 * t * t * t * t * t);
  }
  const Eigen::Matrix3d PR = P * R, RP = R * P, PRP = P * R * P;
  return 0.5 * R + c1 * (PR + RP + PRP) + c2 * (P * PR + RP * P - 3.0 * PRP) + c3 * (PRP * P + P * PRP);
}

}  // namespace

Eigen::Matrix3d Hat(const Eigen::Vector3d& a) {
  Eigen::Matrix3d S;
  S << 0.0, -a.z(), a.y(), a.z(), 0.0, -a.x(), -a.y(), a.x(), 0.0;
  return S;
}

Eigen::Vector3d LogSO3(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(Eigen::Quaterniond(R).normalized());
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d ExpSO3(const Eigen::Vector3d& w) {
  const double t = w.norm();
  if (t < 1e-12) return Eigen::Matrix3d::Identity() + Hat(w);
  return Eigen::AngleAxisd(t, w / t).toRotationMatrix();
}

Vector6d LogSE3(const Eigen::Isometry3d& X) {
  Vector6d xi;
  xi.head<3>() = LogSO3(X.linear());
  xi.tail<3>() = LeftJacobianInverseSO3(xi.head<3>()) * X.translation();
  return xi;
}

Eigen::Isometry3d ExpSE3(const Vector6d& xi) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = ExpSO3(xi.head<3>());
  X.translation() = LeftJacobianSO3(xi.head<3>()) * xi.tail<3>();
  return X;
}

Matrix6d Adjoint(const Eigen::Isometry3d& X) {
  Matrix6d A = Matrix6d::Zero();
  const Eigen::Matrix3d R = X.linear();
  A.topLeftCorner<3, 3>() = R;
  A.bottomRightCorner<3, 3>() = R;
  A.bottomLeftCorner<3, 3>() = Hat(X.translation()) * R;
  return A;
}

Matrix6d LeftJacobianInverseSE3(const Vector6d& xi) {
  const Eigen::Vector3d w = xi.head<3>(), v = xi.tail<3>();
  const Eigen::Matrix3d Ji = LeftJacobianInverseSO3(w);
  Matrix6d A = Matrix6d::Zero();
  A.topLeftCorner<3, 3>() = Ji;
  A.bottomRightCorner<3, 3>() = Ji;
  A.bottomLeftCorner<3, 3>() = -Ji * CouplingQ(w, v) * Ji;
  return A;
}

Eigen::Matrix<double, 6, 7> BodyJacobian(const Eigen::Matrix3d& R_WT, const Eigen::Matrix<double, 6, 7>& J_W) {
  Eigen::Matrix<double, 6, 7> J;
  J.topRows<3>() = R_WT.transpose() * J_W.topRows<3>();
  J.bottomRows<3>() = R_WT.transpose() * J_W.bottomRows<3>();
  return J;
}

}  // namespace twinpick::planner::diffik
