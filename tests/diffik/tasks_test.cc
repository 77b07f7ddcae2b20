// Tasks and limits of the differential IK against finite differences on the real cell kinematics:
// the frame task error derivative vs its Jacobian, the least-squares terms vs their objective,
// the collision rows vs the change of the pair distance, the joint/step bounds.
#include "planner/diffik/tasks.h"

#include <gtest/gtest.h>

#include "planner/diffik/limits.h"
#include "tests/diffik/diffik_fixture.h"

namespace twinpick::planner::diffik {
namespace {

using testing::Cell;

TEST(FrameTask, ErrorDerivativeMatchesTaskJacobian) {
  const auto& kin = *Cell().kin;
  std::mt19937 rng(7);
  const double h = 1e-6;
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7d q = testing::RandomNearReady(kin, rng, 0.8);
    // Targets from near (linear regime) to far (large rotation): J must be exact at any error.
    const Eigen::Isometry3d X_target = kin.TcpPose(testing::RandomNearReady(kin, rng, 0.2 + 0.2 * trial));
    Eigen::Isometry3d X_WT;
    kinematics::Jacobian6x7 J_W;
    kin.TcpPoseAndJacobian(q, &X_WT, &J_W);
    const FrameTaskTerms t = FrameTaskErrorAndJacobian(X_WT, J_W, X_target);
    EXPECT_LT((t.error - FrameTaskError(X_WT, X_target)).norm(), 1e-15);
    for (int j = 0; j < 7; ++j) {
      Vector7d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Vector6d de = (FrameTaskError(kin.TcpPose(qp), X_target) - FrameTaskError(kin.TcpPose(qm), X_target)) / (2 * h);
      // e(q + dq) = e(q) - J dq.
      EXPECT_LT((de + t.jacobian.col(j)).norm(), 1e-6) << "trial " << trial << " joint " << j;
    }
  }
}

TEST(FrameTask, ErrorIsZeroAtTargetAndMatchesPoseDistances) {
  const auto& kin = *Cell().kin;
  const Eigen::Isometry3d X = kin.TcpPose(testing::ReadyQ());
  EXPECT_LT(FrameTaskError(X, X).norm(), 1e-12);
  Eigen::Isometry3d Y = X;
  Y.translation() += Eigen::Vector3d(0.03, 0.0, -0.04);
  Y.linear() = Y.linear() * Eigen::AngleAxisd(0.2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_NEAR(PositionErrorM(X, Y), 0.05, 1e-12);
  EXPECT_NEAR(RotationErrorRad(X, Y), 0.2, 1e-12);
  EXPECT_NEAR(FrameTaskError(X, Y).head<3>().norm(), 0.2, 1e-12);
}

TEST(LeastSquares, TermsReproduceTheWeightedResidual) {
  // 1/2 x^T H x + g^T x must equal ||S (A x - b)||^2 - ||S b||^2 for every x.
  std::mt19937 rng(3);
  std::normal_distribution<double> n01;
  Eigen::MatrixXd A(6, 7);
  Eigen::VectorXd b(6), s(6), x(9);
  for (int i = 0; i < A.size(); ++i) A.data()[i] = n01(rng);
  for (int i = 0; i < 6; ++i) b[i] = n01(rng), s[i] = 0.5 + std::abs(n01(rng));
  for (int i = 0; i < 9; ++i) x[i] = n01(rng);
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(9, 9);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(9);
  AddLeastSquares(A, b, s, 2, &H, &g);
  const double qp_value = 0.5 * x.dot(H * x) + g.dot(x);
  const Eigen::VectorXd r = s.asDiagonal() * (A * x.segment(2, 7) - b);
  EXPECT_NEAR(qp_value, r.squaredNorm() - (s.asDiagonal() * b).squaredNorm(), 1e-10);
  EXPECT_EQ(H.topRows(2).norm() + H.leftCols(2).norm() + g.head(2).norm(), 0.0);
}

TEST(Posture, TermsPullTowardThePosture) {
  // Minimiser of posture + damping alone: dq = wp^2 gain (q_post - q) / (wp^2 + lambda).
  DiffIkOptions o;
  o.posture_weight = 0.1;
  o.damping = 0.01;
  o.task_gain = 0.5;
  Vector7d q = testing::ReadyQ(), q_post = q;
  q_post[2] += 0.4;
  Eigen::MatrixXd H = Eigen::MatrixXd::Zero(7, 7);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(7);
  AddPostureAndDamping(q, q_post, o, 0, &H, &g);
  const Eigen::VectorXd dq = H.ldlt().solve(-g);
  EXPECT_NEAR(dq[2], 0.01 * 0.5 * 0.4 / 0.02, 1e-12);
  EXPECT_NEAR(dq.norm(), std::abs(dq[2]), 1e-12);
}

TEST(JointStepBounds, ClampToRangeAndStep) {
  const auto& kin = *Cell().kin;
  Vector7d q = testing::ReadyQ();
  q[3] = kin.q_max_rad()[3] - 0.03;  // near the upper limit
  q[5] = kin.q_min_rad()[5] - 0.5;   // outside below: may come back by one step
  Vector7d lb, ub;
  JointStepBounds(kin, q, 0.1, &lb, &ub);
  EXPECT_NEAR(ub[3], 0.03, 1e-12);
  EXPECT_NEAR(lb[3], -0.1, 1e-12);
  EXPECT_NEAR(lb[5], 0.1, 1e-12);
  EXPECT_NEAR(ub[5], 0.1, 1e-12);
  EXPECT_NEAR(lb[0], -0.1, 1e-12);
  EXPECT_NEAR(ub[0], 0.1, 1e-12);
}

TEST(CollisionRows, RowsPredictTheDistanceChange) {
  // Gripper lowered close to the table: every row -n^T J_p must equal -d(distance)/dq.
  const auto& cell = Cell();
  const auto& kin = *cell.kin;
  Eigen::Isometry3d X_low = kin.TcpPose(testing::ReadyQ());
  X_low.translation() = Eigen::Vector3d(0.5, 0.1, 0.05);
  const IkResult low = SolvePoseIk(kin, nullptr, testing::ReadyQ(), X_low, DiffIkOptions{});
  ASSERT_TRUE(low.converged);
  const Vector7d q = low.q_rad;
  kinematics::ArmKinematics::Frames frames;
  kin.ComputeFrames(q, &frames);
  DiffIkOptions o;
  const auto pairs = cell.collision->ClosePairs(frames, 0.3);
  ASSERT_FALSE(pairs.empty());
  o.self_collision = false;
  const CollisionRows rows = BuildCollisionRows(kin, *cell.collision, frames, o, 0.3);
  ASSERT_GT(rows.rows(), 0);
  ASSERT_LE(rows.rows(), static_cast<int>(pairs.size()));
  const double h = 1e-6;
  int checked = 0;
  for (int row = 0; row < rows.rows(); ++row) {
    const int i = rows.pair[row];
    EXPECT_NEAR(rows.h[row], o.collision_gain * std::max(0.0, pairs[i].distance_m - o.collision_margin_m), 1e-12);
    for (int j = 0; j < 7; ++j) {
      double dist[2] = {0, 0};
      bool found = true;
      for (int s = 0; s < 2; ++s) {
        Vector7d qq = q;
        qq[j] += s == 0 ? h : -h;
        kinematics::ArmKinematics::Frames f;
        kin.ComputeFrames(qq, &f);
        bool hit = false;
        for (const auto& p : cell.collision->ClosePairs(f, 0.3))
          if (p.proxy == pairs[i].proxy && p.shape == pairs[i].shape) dist[s] = p.distance_m, hit = true;
        found = found && hit;
      }
      if (!found) continue;
      EXPECT_NEAR(-(dist[0] - dist[1]) / (2 * h), rows.G(row, j), 1e-5) << "pair " << i << " joint " << j;
      ++checked;
    }
  }
  EXPECT_GT(checked, 7);
  EXPECT_LT(rows.min_distance_m, 0.3);
}

TEST(CollisionRows, ProxyDisplacementBoundsTheRealMotion) {
  const auto& kin = *Cell().kin;
  std::mt19937 rng(5);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7d q = testing::RandomNearReady(kin, rng, 0.6);
    std::uniform_real_distribution<double> u(-1e-3, 1e-3);
    Vector7d dq;
    for (int j = 0; j < 7; ++j) dq[j] = u(rng);
    kinematics::ArmKinematics::Frames f0, f1;
    kin.ComputeFrames(q, &f0);
    kin.ComputeFrames(q + dq, &f1);
    const double bound = MaxProxyDisplacementM(kin, f0, dq);
    double moved = 0.0;
    for (const auto& c : kin.proxies())
      for (const auto& p : {c.a_L, c.b_L}) moved = std::max(moved, (f1.X_WL[c.link] * p - f0.X_WL[c.link] * p).norm());
    EXPECT_GE(bound * (1 + 1e-3), moved);
    EXPECT_GT(bound, 0.0);
  }
}

TEST(CollisionRows, ProxyDisplacementEqualsThePointJacobians) {
  // The displacement field per link gives the same bound as the proxies' Jacobians times dq.
  const auto& kin = *Cell().kin;
  std::mt19937 rng(9);
  for (int trial = 0; trial < 10; ++trial) {
    const Vector7d q = testing::RandomNearReady(kin, rng, 0.8);
    std::uniform_real_distribution<double> u(-2e-2, 2e-2);
    Vector7d dq;
    for (int j = 0; j < 7; ++j) dq[j] = u(rng);
    kinematics::ArmKinematics::Frames f;
    kin.ComputeFrames(q, &f);
    double reference = 0.0;
    for (const auto& c : kin.proxies()) {
      const Eigen::Vector3d a_W = f.X_WL[c.link] * c.a_L, b_W = f.X_WL[c.link] * c.b_L;
      const Eigen::Matrix<double, 6, 1> Va = kin.FrameJacobian(f, c.link, a_W) * dq;
      const double vb = (kin.PointJacobian(f, c.link, b_W) * dq).norm();
      reference = std::max(reference, std::max(Va.tail<3>().norm(), vb) + c.radius_m * Va.head<3>().norm());
    }
    EXPECT_NEAR(MaxProxyDisplacementM(kin, f, dq), reference, 1e-12 + 1e-9 * reference);
  }
}

TEST(DiffIkOptions, ValidationRejectsBadValues) {
  DiffIkOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why)) << why;
  auto bad = [&](auto change) {
    DiffIkOptions b;
    change(b);
    std::string w;
    return !b.IsValid(&w) && !w.empty();
  };
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.task_gain = 0.0; }));
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.task_gain = 1.5; }));
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.damping = 0.0; }));
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.max_joint_step_rad = -1.0; }));
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.collision_activation_m = 0.005; }));
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.collision_gain = 0.0; }));
  EXPECT_TRUE(bad([](DiffIkOptions& b) { b.position_weight = NAN; }));
}

}  // namespace
}  // namespace twinpick::planner::diffik
