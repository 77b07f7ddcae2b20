// SE(3) helpers: exp/log round trip, the adjoint identity, the inverse left/right Jacobians
// against finite differences of log(exp(a) exp(xi)).
#include "planner/diffik/se3.h"

#include <random>

#include <gtest/gtest.h>

namespace twinpick::planner::diffik {
namespace {

Vector6d RandomTwist(std::mt19937& rng, double angle_rad) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  Vector6d xi;
  for (int i = 0; i < 6; ++i) xi[i] = u(rng);
  xi.head<3>() *= angle_rad / xi.head<3>().norm();
  return xi;
}

TEST(Se3, ExpLogRoundTripIncludingSmallAndLargeAngles) {
  std::mt19937 rng(1);
  for (double angle : {0.0, 1e-7, 1e-4, 0.3, 1.5, 3.0}) {
    for (int i = 0; i < 10; ++i) {
      const Vector6d xi = RandomTwist(rng, angle);
      const Vector6d back = LogSE3(ExpSE3(xi));
      EXPECT_LT((back - xi).norm(), 1e-9) << "angle " << angle;
    }
  }
}

TEST(Se3, ExpMatchesTheMatrixExponential) {
  // exp of the 4x4 twist matrix by a long Taylor series.
  std::mt19937 rng(2);
  const Vector6d xi = RandomTwist(rng, 1.2);
  Eigen::Matrix4d A = Eigen::Matrix4d::Zero();
  A.topLeftCorner<3, 3>() = Hat(xi.head<3>());
  A.topRightCorner<3, 1>() = xi.tail<3>();
  Eigen::Matrix4d E = Eigen::Matrix4d::Identity(), term = Eigen::Matrix4d::Identity();
  for (int k = 1; k < 40; ++k) {
    term = term * A / k;
    E += term;
  }
  EXPECT_LT((ExpSE3(xi).matrix() - E).norm(), 1e-12);
}

TEST(Se3, AdjointConjugatesTwists) {
  std::mt19937 rng(3);
  const Eigen::Isometry3d X = ExpSE3(RandomTwist(rng, 2.0));
  const Vector6d xi = RandomTwist(rng, 0.7);
  const Eigen::Isometry3d lhs = X * ExpSE3(xi) * X.inverse();
  EXPECT_LT((lhs.matrix() - ExpSE3(Adjoint(X) * xi).matrix()).norm(), 1e-12);
}

TEST(Se3, InverseLeftAndRightJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(4);
  const double h = 1e-6;
  for (double angle : {1e-5, 0.2, 1.0, 2.5}) {
    const Vector6d xi = RandomTwist(rng, angle);
    const Matrix6d Jl = LeftJacobianInverseSE3(xi), Jr = LeftJacobianInverseSE3(-xi);
    for (int i = 0; i < 6; ++i) {
      Vector6d a = Vector6d::Zero();
      a[i] = h;
      const Vector6d fd_l = (LogSE3(ExpSE3(a) * ExpSE3(xi)) - LogSE3(ExpSE3(-a) * ExpSE3(xi))) / (2 * h);
      const Vector6d fd_r = (LogSE3(ExpSE3(xi) * ExpSE3(a)) - LogSE3(ExpSE3(xi) * ExpSE3(-a))) / (2 * h);
      EXPECT_LT((fd_l - Jl.col(i)).norm(), 1e-6) << "angle " << angle << " col " << i;
      EXPECT_LT((fd_r - Jr.col(i)).norm(), 1e-6) << "angle " << angle << " col " << i;
    }
  }
}

}  // namespace
}  // namespace twinpick::planner::diffik
