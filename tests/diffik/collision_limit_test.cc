// The collision limit: a task that pulls the TCP through an obstacle (5 cm below the table top,
// or below a box) leaves the robot stopped at the margin d_min, with every QP feasible; without
// the limit the same task goes through.
#include <gtest/gtest.h>

#include "planner/diffik/diffik.h"
#include "tests/diffik/diffik_fixture.h"

namespace twinpick::planner::diffik {
namespace {

using testing::Cell;

// Closest robot-environment distance at q [m] (1 m when nothing is within 1 m).
double MinDistance(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& col, const Vector7d& q) {
  kinematics::ArmKinematics::Frames f;
  kin.ComputeFrames(q, &f);
  double d = 1.0;
  for (const auto& p : col.ClosePairs(f, 1.0)) d = std::min(d, p.distance_m);
  return d;
}

// Drive the TCP toward X_target for `steps` steps; checks feasibility and the margin each step.
Vector7d DriveInto(const testing::CellKinematics& cell, const Eigen::Isometry3d& X_target, const DiffIkOptions& o,
                   int steps, double* min_seen_m) {
  qp::DenseQpSolver solver;
  FrameTask task;
  task.X_W_target = X_target;
  Vector7d q = testing::ReadyQ();
  *min_seen_m = 1.0;
  int rows_seen = 0;
  for (int k = 0; k < steps; ++k) {
    const StepResult s = SolveStep(*cell.kin, cell.collision.get(), q, task, testing::ReadyQ(), o, solver);
    EXPECT_EQ(s.status, qp::QpStatus::kOptimal) << "step " << k;
    if (s.status != qp::QpStatus::kOptimal) break;
    rows_seen += s.collision_rows;
    q += s.dq_rad;
    *min_seen_m = std::min(*min_seen_m, MinDistance(*cell.kin, *cell.collision, q));
  }
  EXPECT_GT(rows_seen, 0);
  return q;
}

Eigen::Isometry3d DownPose(double x, double y, double z) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::Vector3d(1.0, -1.0, -1.0).asDiagonal();  // z down, fingers along world y
  X.translation() = Eigen::Vector3d(x, y, z);
  return X;
}

TEST(CollisionLimit, StopsTheGripperAtTheMarginAboveTheTable) {
  const auto& cell = Cell();
  DiffIkOptions o;
  const Eigen::Isometry3d X_target = DownPose(0.5, 0.1, -0.05);  // 5 cm into the table
  double min_seen = 0.0;
  const Vector7d q = DriveInto(cell, X_target, o, 150, &min_seen);
  EXPECT_GE(min_seen, o.collision_margin_m - 1e-3);
  // It got there: pressed against the margin, not stopped far away.
  const double final_d = MinDistance(*cell.kin, *cell.collision, q);
  EXPECT_LE(final_d, o.collision_margin_m + 2e-3);
  EXPECT_NEAR(cell.kin->TcpPose(q).translation().x(), 0.5, 0.01);
  // Without the limit the same task goes through the table.
  const IkResult free = SolvePoseIk(*cell.kin, nullptr, testing::ReadyQ(), X_target, o);
  EXPECT_TRUE(free.converged) << free.message;
  EXPECT_LT(MinDistance(*cell.kin, *cell.collision, free.q_rad), 0.0);
}

TEST(CollisionLimit, LargerMarginIsHonouredToo) {
  const auto& cell = Cell();
  DiffIkOptions o;
  o.collision_margin_m = 0.03;
  o.collision_activation_m = 0.08;
  double min_seen = 0.0;
  const Vector7d q = DriveInto(cell, DownPose(0.45, -0.1, -0.05), o, 150, &min_seen);
  EXPECT_GE(min_seen, o.collision_margin_m - 1e-3);
  EXPECT_LE(MinDistance(*cell.kin, *cell.collision, q), o.collision_margin_m + 2e-3);
}

TEST(CollisionLimit, StopsAboveABoxObstacle) {
  // A 20 x 20 x 4 cm box floating 25 cm above the table, under the TCP's way down.
  const testing::CellKinematics cell = testing::MakeCell(
      "<worldbody><geom name='test_box' type='box' pos='0.45 0 0.25' size='0.10 0.10 0.02'/></worldbody>");
  DiffIkOptions o;
  double min_seen = 0.0;
  const Vector7d q = DriveInto(cell, DownPose(0.45, 0.0, 0.10), o, 150, &min_seen);
  EXPECT_GE(min_seen, o.collision_margin_m - 1e-3);
  EXPECT_LE(MinDistance(*cell.kin, *cell.collision, q), o.collision_margin_m + 2e-3);
  // Stopped above the box top (z = 0.27), the target (z = 0.10) not reached.
  EXPECT_GT(cell.kin->TcpPose(q).translation().z(), 0.27);
}

TEST(CollisionLimit, SolvePoseIkReportsNonConvergenceWhenBlocked) {
  const auto& cell = Cell();
  const IkResult r = SolvePoseIk(*cell.kin, cell.collision.get(), testing::ReadyQ(), DownPose(0.5, 0.1, -0.05),
                                 DiffIkOptions{}, 1e-4, 1e-3, 100);
  EXPECT_FALSE(r.converged);
  EXPECT_GT(r.position_error_m, 0.05);
  EXPECT_GE(MinDistance(*cell.kin, *cell.collision, r.q_rad), DiffIkOptions{}.collision_margin_m - 1e-3);
}

}  // namespace
}  // namespace twinpick::planner::diffik
