// SolveStep / SolvePoseIk on the cell's Panda: reachable targets from ready, joint limits at
// every step, the step's velocity bound, bad input.
#include <gtest/gtest.h>

#include "planner/diffik/diffik.h"
#include "tests/diffik/diffik_fixture.h"
#include "common/input_error.h"

namespace twinpick::planner::diffik {
namespace {

using testing::Cell;

TEST(SolvePoseIk, ReachesRandomReachableTargetsFromReady) {
  // Targets = FK of random configurations (TCP above the table); start at ready every time.
  const auto& kin = *Cell().kin;
  std::mt19937 rng(11);
  DiffIkOptions o;
  int tried = 0, reached = 0;
  double total_iterations = 0;
  while (tried < 24) {
    const Vector7d q_goal = testing::RandomNearReady(kin, rng, 0.7);
    const Eigen::Isometry3d X_target = kin.TcpPose(q_goal);
    if (X_target.translation().z() < 0.05) continue;
    ++tried;
    const IkResult r = SolvePoseIk(kin, nullptr, testing::ReadyQ(), X_target, o);
    EXPECT_TRUE(r.converged) << "target " << tried << ": " << r.message << " pos " << r.position_error_m
                             << " rot " << r.rotation_error_rad;
    if (!r.converged) continue;
    ++reached;
    total_iterations += r.iterations;
    // The returned configuration really has the pose, inside the joint range.
    const Eigen::Isometry3d X = kin.TcpPose(r.q_rad);
    EXPECT_LE((X.translation() - X_target.translation()).norm(), 1e-4);
    EXPECT_LE(Eigen::AngleAxisd(X.linear().transpose() * X_target.linear()).angle(), 1e-3);
    EXPECT_TRUE((r.q_rad.array() >= kin.q_min_rad().array() - 1e-9).all());
    EXPECT_TRUE((r.q_rad.array() <= kin.q_max_rad().array() + 1e-9).all());
  }
  EXPECT_EQ(reached, tried);
  ::testing::Test::RecordProperty("mean_iterations", std::to_string(total_iterations / std::max(reached, 1)));
}

TEST(SolvePoseIk, AlreadyAtTargetTakesNoStep) {
  const auto& kin = *Cell().kin;
  const IkResult r = SolvePoseIk(kin, nullptr, testing::ReadyQ(), kin.TcpPose(testing::ReadyQ()), DiffIkOptions{});
  EXPECT_TRUE(r.converged);
  EXPECT_EQ(r.iterations, 0);
}

TEST(SolvePoseIk, UnreachableTargetIsAResultNotAnException) {
  const auto& kin = *Cell().kin;
  Eigen::Isometry3d far = kin.TcpPose(testing::ReadyQ());
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.5);  // beyond the ~0.85 m reach
  // Without the stall exit it runs to max_iterations.
  const IkResult r = SolvePoseIk(kin, nullptr, testing::ReadyQ(), far, DiffIkOptions{}, 1e-4, 1e-3, 60, 0);
  EXPECT_FALSE(r.converged);
  EXPECT_EQ(r.iterations, 60);
  EXPECT_GT(r.position_error_m, 0.9);
  EXPECT_NE(r.message.find("not converged after 60"), std::string::npos) << r.message;
}

TEST(SolvePoseIk, ArmStretchedTowardAnUnreachableTargetStopsWhenItStalls) {
  // Stretched out toward a point 2 m away, the TCP error stops falling: the default stall window
  // ends the run long before max_iterations, with the same (not converged) answer.
  const auto& kin = *Cell().kin;
  Eigen::Isometry3d far = kin.TcpPose(testing::ReadyQ());
  far.translation() = Eigen::Vector3d(2.0, 0.0, 0.5);
  const IkResult capped = SolvePoseIk(kin, nullptr, testing::ReadyQ(), far, DiffIkOptions{}, 1e-4, 1e-3, 200, 0);
  const IkResult r = SolvePoseIk(kin, nullptr, testing::ReadyQ(), far, DiffIkOptions{}, 1e-4, 1e-3, 200);
  EXPECT_FALSE(r.converged);
  EXPECT_LT(r.iterations, 100);
  EXPECT_GT(r.iterations, kPoseIkStallWindow);
  EXPECT_NE(r.message.find("stalled after"), std::string::npos) << r.message;
  // The 180-odd iterations it skipped would not have brought the TCP 1 % closer.
  EXPECT_GT(capped.position_error_m, 0.99 * r.position_error_m);
}

TEST(SolvePoseIk, NegativeStallWindowIsAnInputError) {
  const auto& kin = *Cell().kin;
  EXPECT_THROW(SolvePoseIk(kin, nullptr, testing::ReadyQ(), kin.TcpPose(testing::ReadyQ()), DiffIkOptions{}, 1e-4,
                           1e-3, 200, -1),
               twinpick::InputError);
}

TEST(SolveStep, JointLimitsAndStepBoundHoldAtEveryStep) {
  // A frame task toward a pose 0.3 m away plus a strong posture pull toward a configuration
  // outside the range on every joint: each step must stay inside [q_min, q_max] and within the
  // per-step bound, and the limits must actually be reached.
  const auto& kin = *Cell().kin;
  DiffIkOptions o;
  o.max_joint_step_rad = 0.08;
  o.posture_weight = 1.0;
  FrameTask task;
  task.X_W_target = kin.TcpPose(testing::ReadyQ());
  task.X_W_target.translation() += Eigen::Vector3d(0.2, 0.2, -0.1);
  Vector7d q_out;
  for (int j = 0; j < 7; ++j) q_out[j] = j % 2 == 0 ? kin.q_max_rad()[j] + 0.5 : kin.q_min_rad()[j] - 0.5;
  qp::DenseQpSolver solver;
  Vector7d q = testing::ReadyQ();
  int at_limit_steps = 0;
  for (int step = 0; step < 120; ++step) {
    const StepResult s = SolveStep(kin, nullptr, q, task, q_out, o, solver);
    ASSERT_EQ(s.status, qp::QpStatus::kOptimal) << "step " << step;
    EXPECT_LE(s.dq_rad.cwiseAbs().maxCoeff(), o.max_joint_step_rad + 1e-9);
    q += s.dq_rad;
    EXPECT_TRUE((q.array() >= kin.q_min_rad().array() - 1e-9).all()) << "step " << step << " q " << q.transpose();
    EXPECT_TRUE((q.array() <= kin.q_max_rad().array() + 1e-9).all()) << "step " << step << " q " << q.transpose();
    const bool at_limit = ((q - kin.q_max_rad()).cwiseAbs().minCoeff() < 1e-6) ||
                          ((q - kin.q_min_rad()).cwiseAbs().minCoeff() < 1e-6);
    if (at_limit) ++at_limit_steps;
  }
  // The limits were actually reached (the test guards them, not a slack configuration).
  EXPECT_GT(at_limit_steps, 10) << "final q " << q.transpose();
}

TEST(SolveStep, ErrorsReportedBeforeTheStepAndDecrease) {
  const auto& kin = *Cell().kin;
  FrameTask task;
  task.X_W_target = kin.TcpPose(testing::ReadyQ());
  task.X_W_target.translation() += Eigen::Vector3d(0.05, -0.03, 0.02);
  qp::DenseQpSolver solver;
  DiffIkOptions o;
  o.task_gain = 0.5;
  const StepResult s1 = SolveStep(kin, nullptr, testing::ReadyQ(), task, testing::ReadyQ(), o, solver);
  ASSERT_EQ(s1.status, qp::QpStatus::kOptimal);
  EXPECT_NEAR(s1.position_error_m, std::sqrt(0.05 * 0.05 + 0.03 * 0.03 + 0.02 * 0.02), 1e-9);
  EXPECT_EQ(s1.collision_rows, 0);
  const StepResult s2 = SolveStep(kin, nullptr, testing::ReadyQ() + s1.dq_rad, task, testing::ReadyQ(), o, solver);
  // Gain 0.5: about half the error is left after one step.
  EXPECT_NEAR(s2.position_error_m / s1.position_error_m, 0.5, 0.05);
}

TEST(SolveStep, InvalidOptionsThrowInputError) {
  const auto& kin = *Cell().kin;
  DiffIkOptions o;
  o.damping = -1.0;
  qp::DenseQpSolver solver;
  EXPECT_THROW(SolveStep(kin, nullptr, testing::ReadyQ(), FrameTask{}, testing::ReadyQ(), o, solver), twinpick::InputError);
  EXPECT_THROW(SolvePoseIk(kin, nullptr, testing::ReadyQ(), Eigen::Isometry3d::Identity(), o), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::diffik
