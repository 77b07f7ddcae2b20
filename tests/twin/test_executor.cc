// The executor: trajectory sampling, tracking through the PD servos with gravity feed-forward,
// contact events and what the judge makes of a plan that drives the hand into the table.
#include <gtest/gtest.h>

#include "planner/scripted/scripted_pick_place.h"
#include "planner/scripted/tcp_ik.h"
#include "tests/twin/cell_fixture.h"
#include "twin/executor.h"
#include "twin/input_error.h"
#include "twin/judge.h"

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
  bool table_named = false;
  for (const auto& f : v.findings) table_named |= f.find("touched table") != std::string::npos;
  EXPECT_TRUE(table_named) << v.reason;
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
