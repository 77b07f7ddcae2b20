// The executor: trajectory sampling, tracking through the PD servos with inverse-dynamics
// feed-forward, contact events and what the judge makes of a plan that drives the hand into the table.
#include <cstdio>

#include <gtest/gtest.h>

#include "planner/scripted/scripted_pick_place.h"
#include "planner/scripted/tcp_ik.h"
#include "tests/twin/cell_fixture.h"
#include "twin/executor.h"
#include "common/input_error.h"
#include "twin/judge.h"
#include "twin/trajectory_reference.h"

namespace twinpick::twin {
namespace {

TrajectoryPoint Knot(double t, const std::array<double, 7>& q, double gripper) {
  TrajectoryPoint p;
  p.t_s = t;
  p.q_rad = q;
  p.gripper = gripper;
  return p;
}

TEST(Executor, SamplesLinearlyAndHoldsTheGripperCommand) {
  std::array<double, 7> a{}, b{};
  b.fill(1.0);
  const JointTrajectory plan = {Knot(0.0, a, 0.0), Knot(2.0, b, 1.0), Knot(3.0, b, 0.0)};
  EXPECT_DOUBLE_EQ(SampleTrajectory(plan, 0.5).q_rad[3], 0.25);
  EXPECT_DOUBLE_EQ(SampleTrajectory(plan, 0.5).gripper, 0.0);   // latest knot reached is t=0
  EXPECT_DOUBLE_EQ(SampleTrajectory(plan, 2.5).gripper, 1.0);   // latest knot reached is t=2
  EXPECT_DOUBLE_EQ(SampleTrajectory(plan, -1.0).q_rad[0], 0.0); // held before the start
  EXPECT_DOUBLE_EQ(SampleTrajectory(plan, 9.0).q_rad[0], 1.0);  // held after the end
  EXPECT_DOUBLE_EQ(SampleTrajectory(plan, 9.0).gripper, 0.0);
}

TEST(Executor, TracksAJointMoveAndLogsAtTheLogRate) {
  auto m = testing::CellWith("");
  auto d = MakeData(*m);
  const CellIndex idx = CellIndex::Resolve(*m);
  auto q0 = planner::ReadyConfiguration();
  auto q1 = q0;
  q1[0] += 0.5;
  q1[3] += 0.3;
  const JointTrajectory plan = {Knot(0.0, q0, 0.0), Knot(2.0, q1, 0.0)};
  ExecutorOptions options;
  options.hold_after_s = 1.0;
  const ExecutionResult r = ExecuteTrajectory(*m, *d, idx, plan, options);
  // 3 s at 50 Hz, plus the final sample.
  EXPECT_NEAR(static_cast<double>(r.samples.size()), 151.0, 2.0);
  EXPECT_NEAR(r.sim_time_s, 3.0, 0.003);
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(r.samples.back().q_rad[j], q1[j], 2e-3) << "joint " << j + 1;
  EXPECT_EQ(r.joint_limit_violations, 0);
  EXPECT_FALSE(r.diverged);
  EXPECT_EQ(r.contact_buffer_overflows, 0);
}

TEST(Executor, HandDrivenIntoTheTableIsReportedAsArmContact) {
  auto m = testing::CellWith(testing::CylinderObjectXml(0, 0.03, 0.10, 0.4, "0.40 -0.40 0.0605"));
  auto d = MakeData(*m);
  const CellIndex idx = CellIndex::Resolve(*m);
  mj_forward(m.get(), d.get());
  // IK for a top-down TCP 3 cm below the table surface.
  DataPtr scratch = MakeData(*m);
  Eigen::Matrix3d R;
  R << 0, 1, 0, 1, 0, 0, 0, 0, -1;
  const auto ik = planner::SolveTcpIk(*m, *scratch, idx, Eigen::Vector3d(0.5, 0.1, -0.03), R,
                                      planner::ReadyConfiguration());
  ASSERT_TRUE(ik.converged);
  const JointTrajectory plan = {Knot(0.0, planner::ReadyConfiguration(), 0.0), Knot(3.0, ik.q_rad, 0.0)};
  const ExecutionResult r = ExecuteTrajectory(*m, *d, idx, plan, ExecutorOptions{});
  JudgeTask task;
  task.place_target_W_m = Eigen::Vector3d(0.40, -0.40, 0.06);
  const Verdict v = JudgeOutcome(*m, *d, idx, task, r);
  EXPECT_FALSE(v.success);
  EXPECT_GT(v.arm_contacts, 0);
  bool table_named = false, first_in_failure = false;
  for (const auto& f : v.findings) {
    table_named |= f.find("touched table") != std::string::npos;
    // The failure line names the first contact itself, not only the count.
    first_in_failure |= f.find("forbidden robot contact(s), the first at t=") != std::string::npos &&
                        f.find("touched table") != std::string::npos;
  }
  EXPECT_TRUE(table_named) << v.reason;
  EXPECT_TRUE(first_in_failure) << v.reason;
}

// A minimum-jerk move of joints 1, 2, 4 and 6 from ready, sampled at the planners' 20 ms knots.
JointTrajectory MinimumJerkMove(double duration_s) {
  const auto q0 = planner::ReadyConfiguration();
  const std::array<double, 7> delta_rad{0.8, 0.5, 0.0, 0.6, 0.0, -0.5, 0.0};
  JointTrajectory plan;
  for (double t = 0.0; t <= duration_s + 1e-9; t += 0.02) {
    const double x = t / duration_s;
    const double s = x * x * x * (10.0 - 15.0 * x + 6.0 * x * x);
    auto q = q0;
    for (int j = 0; j < 7; ++j) q[j] += s * delta_rad[j];
    plan.push_back(Knot(t, q, 0.0));
  }
  return plan;
}

TEST(TrajectoryReference, VelocityAndAccelerationOfTheKnots) {
  // q = t^2 on joint 1 at 0.1 s knots: 3-point velocities are exact (2 t), acceleration 2.
  JointTrajectory plan;
  for (int i = 0; i <= 10; ++i) {
    std::array<double, 7> q{};
    q[0] = 0.01 * i * i;
    plan.push_back(Knot(0.1 * i, q, i >= 5 ? 1.0 : 0.0));
  }
  const TrajectoryReference ref(plan);
  const ReferenceState mid = ref.At(0.35);
  EXPECT_NEAR(mid.q_rad[0], 0.5 * (0.09 + 0.16), 1e-12);  // linear between knots, as the plan defines
  EXPECT_NEAR(mid.qd_rad_s[0], 0.7, 1e-9);
  EXPECT_NEAR(mid.qdd_rad_s2[0], 2.0, 1e-9);
  EXPECT_DOUBLE_EQ(ref.At(0.55).gripper, 1.0);
  // At rest outside the plan's span.
  EXPECT_DOUBLE_EQ(ref.At(5.0).qd_rad_s[0], 0.0);
  EXPECT_DOUBLE_EQ(ref.At(5.0).q_rad[0], 1.0);
  // Knot times must increase.
  plan[3].t_s = plan[2].t_s;
  EXPECT_THROW(TrajectoryReference{plan}, InputError);
}

TEST(Executor, FeedForwardTracksAFeasibleMoveWithinFiveMilliradians) {
  auto m = testing::CellWith("");
  const CellIndex idx = CellIndex::Resolve(*m);
  const JointTrajectory plan = MinimumJerkMove(1.5);  // peak 1.0 rad/s, 3.9 rad/s^2 on joint 1
  ExecutorOptions options;
  options.hold_after_s = 0.2;
  auto d = MakeData(*m);
  const TrackingError with = SummariseTracking(ExecuteTrajectory(*m, *d, idx, plan, options));
  options.feed_forward = false;
  auto d_pd = MakeData(*m);
  const TrackingError without = SummariseTracking(ExecuteTrajectory(*m, *d_pd, idx, plan, options));
  ASSERT_TRUE(with.measured);
  std::printf("tracking max: feed-forward %.3f mrad (median %.3f), PD + gravity only %.1f mrad\n", with.max_rad * 1e3,
              with.median_rad * 1e3, without.max_rad * 1e3);
  EXPECT_LE(with.max_rad, 0.005) << "joint " << with.worst_joint << " at t=" << with.t_at_max_s;
  // PD + gravity alone lags by about kv / kp = 0.1 s: ~0.1 rad at 1 rad/s.
  EXPECT_GT(without.max_rad, 0.05);
  EXPECT_LT(with.max_rad, 0.1 * without.max_rad);
}

TEST(Executor, RejectsTooShortPlansAndBadOptions) {
  auto m = testing::CellWith("");
  auto d = MakeData(*m);
  const CellIndex idx = CellIndex::Resolve(*m);
  const JointTrajectory one = {Knot(0.0, planner::ReadyConfiguration(), 0.0)};
  EXPECT_THROW(ExecuteTrajectory(*m, *d, idx, one, ExecutorOptions{}), InputError);
  ExecutorOptions bad;
  bad.log_rate_hz = 0.0;
  EXPECT_THROW(bad.Validate(), InputError);
}

}  // namespace
}  // namespace twinpick::twin
