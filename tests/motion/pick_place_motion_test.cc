// The whole pick-and-place motion: configurations from diffik::SolvePickPlace for a cylinder on
// the table (top-down grasp), BuildPickPlaceMotion, then execution with physics in the twin and
// the judge's verdict (placed upright on the rack). Plus the stage reported on failure and the
// target's collision ignores restored afterwards.
#include <gtest/gtest.h>

#include <tuple>

#include <cmath>

#include "tests/motion/motion_fixture.h"
#include "tests/twin/cell_fixture.h"
#include "twin/executor.h"
#include "common/input_error.h"
#include "twin/judge.h"

namespace twinpick::planner::motion {
namespace {

using testing::ReadyQ;

constexpr double kRadius = 0.036, kHeight = 0.12;
const Eigen::Vector3d kObject_W(0.50, 0.15, 0.0);     // base centre on the table
const Eigen::Vector3d kPlace_W(0.40, -0.40, 0.06);    // rack top (site rack_place)

// The cell with one free cylinder obj_0 (72 mm: the open pads clear it by less than the 1 cm
// margin, so the approach needs the target ignored), the cylinder as a convex hull.
struct PickCell {
  testing::Cell cell;
  int target_shape = -1;
};

PickCell MakePickCell() {
  PickCell p;
  p.cell = testing::MakeCell(twinpick::testing::CylinderObjectXml(0, kRadius, kHeight, 0.3, "0.50 0.15 0.0"));
  std::vector<Eigen::Vector3d> hull;
  const double r = kRadius / std::cos(M_PI / 16);  // 16-gon around the circle
  for (int k = 0; k < 16; ++k)
    for (double z : {0.0, kHeight})
      hull.push_back(kObject_W + Eigen::Vector3d(r * std::cos(k * M_PI / 8), r * std::sin(k * M_PI / 8), z));
  p.target_shape = p.cell.collision->AddConvexHull(hull, "obj_0");
  return p;
}

// Top-down grasp 3.5 cm below the top, fingers closing along world y; upright place on the rack.
diffik::PickPlaceSpec TopDownSpec() {
  diffik::PickPlaceSpec s;
  Eigen::Matrix3d R;
  R.col(0) = Eigen::Vector3d::UnitX();
  R.col(1) = -Eigen::Vector3d::UnitY();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  s.X_WH_pick.linear() = R;
  s.X_WH_pick.translation() = kObject_W + Eigen::Vector3d(0, 0, kHeight - 0.035);
  s.X_WO_pick.translation() = kObject_W;
  s.X_WO_place.translation() = kPlace_W + Eigen::Vector3d(0, 0, 0.008);  // released 8 mm above
  s.place_mode = diffik::PlaceMode::kUprightAnyYaw;
  return s;
}

diffik::PickPlaceConfigurations SolveConfigurations(PickCell& p) {
  // The gripper may touch the target at the grasp: ignored for links 6-7 while solving.
  p.cell.collision->SetIgnored(p.target_shape, {6, 7}, true);
  const auto configs = diffik::SolvePickPlace(*p.cell.kin, p.cell.collision.get(), TopDownSpec(), ReadyQ(),
                                              diffik::DiffIkOptions{});
  p.cell.collision->SetIgnored(p.target_shape, {6, 7}, false);
  return configs;
}

// Motion options with the cell's target shape.
PickPlaceMotionOptions TargetOptions(const PickCell& p) {
  PickPlaceMotionOptions options;
  options.target_shape = p.target_shape;
  return options;
}

// Whether the cell's collision model sees the target within 5 cm of the arm at the grasp (its
// ignores for the gripper are not set).
bool TargetSeenAtGrasp(const PickCell& p, const diffik::PickPlaceConfigurations& configs) {
  kinematics::ArmKinematics::Frames frames;
  p.cell.kin->ComputeFrames(configs.q_rad[0], &frames);
  bool seen = false;
  for (const auto& pair : p.cell.collision->ClosePairs(frames, 0.05)) seen |= pair.shape == p.target_shape;
  return seen;
}

TEST(PickPlaceMotion, ExecutesInTheTwinAndPlacesTheCylinderUprightOnTheRack) {
  PickCell p = MakePickCell();
  const auto configs = SolveConfigurations(p);
  ASSERT_TRUE(configs.ok) << configs.message;

  const PickPlaceMotionOptions options = TargetOptions(p);
  const PickPlaceMotion motion = BuildPickPlaceMotion(*p.cell.kin, *p.cell.collision, configs, ReadyQ(), ReadyQ(), options);
  ASSERT_TRUE(motion.ok) << motion.failed_stage << ": " << motion.message;
  EXPECT_TRUE(motion.failed_stage.empty());
  for (const char* stage : {"from_start", "pick_approach", "lift", "transfer", "place_approach", "retreat", "to_end", "total"})
    EXPECT_EQ(motion.timings_s.count(stage), 1u) << stage;

  // The plan: starts and ends at ready, times increase, joint speeds within the limits, the
  // gripper open -> closed -> open exactly once.
  const auto& traj = motion.trajectory;
  ASSERT_GT(traj.size(), 100u);
  const TimingOptions timing;
  int switches = 0;
  for (size_t k = 1; k < traj.size(); ++k) {
    const double dt = traj[k].t_s - traj[k - 1].t_s;
    ASSERT_GT(dt, 0.0) << "knot " << k;
    for (int j = 0; j < 7; ++j)
      EXPECT_LE(std::abs(traj[k].q_rad[j] - traj[k - 1].q_rad[j]) / dt, timing.v_max_rad_s[j] * (1 + 1e-6)) << "knot " << k;
    if (traj[k].gripper != traj[k - 1].gripper) ++switches;
  }
  EXPECT_EQ(switches, 2);
  EXPECT_EQ(traj.front().gripper, 0.0);
  EXPECT_EQ(traj.back().gripper, 0.0);
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(traj.front().q_rad[j], ReadyQ()[j]);
    EXPECT_DOUBLE_EQ(traj.back().q_rad[j], ReadyQ()[j]);
  }

  // The target's ignores are restored: the gripper at the grasp is close to it again.
  EXPECT_TRUE(TargetSeenAtGrasp(p, configs));

  // Execute with physics and judge.
  auto d = twin::MakeData(*p.cell.model);
  const twin::ExecutionResult run = twin::ExecuteTrajectory(*p.cell.model, *d, p.cell.idx, traj, twin::ExecutorOptions{});
  twin::JudgeTask task;
  task.target_object = 0;
  task.place_target_W_m = kPlace_W;
  const twin::Verdict verdict = twin::JudgeOutcome(*p.cell.model, *d, p.cell.idx, task, run);
  std::string findings;
  for (const auto& f : verdict.findings) findings += "\n  " + f;
  EXPECT_TRUE(verdict.success) << verdict.reason << findings;
  EXPECT_LT(verdict.place_error_m, 0.02);
  EXPECT_LT(verdict.tilt_deg, 5.0);
  EXPECT_EQ(verdict.arm_contacts, 0) << findings;
  ::testing::Test::RecordProperty("plan_duration_s", std::to_string(traj.back().t_s));
  ::testing::Test::RecordProperty("planning_time_s", std::to_string(motion.timings_s.at("total")));
}

TEST(PickPlaceMotion, FailureNamesTheStage) {
  PickCell p = MakePickCell();
  const auto configs = SolveConfigurations(p);
  ASSERT_TRUE(configs.ok) << configs.message;
  const PickPlaceMotionOptions options = TargetOptions(p);
  Vector7d bad_start = ReadyQ();
  bad_start[3] = 0.0;  // beyond joint 4's range
  const PickPlaceMotion m1 = BuildPickPlaceMotion(*p.cell.kin, *p.cell.collision, configs, bad_start, ReadyQ(), options);
  EXPECT_FALSE(m1.ok);
  EXPECT_EQ(m1.failed_stage, "from_start");
  EXPECT_NE(m1.message.find("joint 4"), std::string::npos) << m1.message;
  // An end configuration with the hand in the table fails only at the last stage.
  Eigen::Isometry3d X_low = p.cell.kin->TcpPose(ReadyQ());
  X_low.translation() = Eigen::Vector3d(0.3, 0.0, -0.02);
  const diffik::IkResult low = diffik::SolvePoseIk(*p.cell.kin, nullptr, ReadyQ(), X_low, diffik::DiffIkOptions{});
  ASSERT_TRUE(low.converged) << low.message;
  const Vector7d bad_end = low.q_rad;
  const PickPlaceMotion m2 = BuildPickPlaceMotion(*p.cell.kin, *p.cell.collision, configs, ReadyQ(), bad_end, options);
  EXPECT_FALSE(m2.ok);
  EXPECT_EQ(m2.failed_stage, "to_end") << m2.message;
  EXPECT_NE(m2.message.find("goal configuration invalid"), std::string::npos) << m2.message;
  // Unsolved configurations are bad input.
  diffik::PickPlaceConfigurations unsolved = configs;
  unsolved.ok = false;
  EXPECT_THROW(BuildPickPlaceMotion(*p.cell.kin, *p.cell.collision, unsolved, ReadyQ(), ReadyQ(), options), twinpick::InputError);
}

TEST(PickPlaceMotion, TwoThreadsGiveTheSerialMotionAndFailures) {
  // The pick side beside the start and place side: the same knots, and the first failure in the
  // serial order whichever side fails first.
  PickCell p = MakePickCell();
  const auto configs = SolveConfigurations(p);
  ASSERT_TRUE(configs.ok) << configs.message;
  const PickPlaceMotionOptions serial = TargetOptions(p);
  PickPlaceMotionOptions two = serial;
  two.threads = 2;
  const auto build = [&](const diffik::PickPlaceConfigurations& c, const Vector7d& q_start, const PickPlaceMotionOptions& o) {
    return BuildPickPlaceMotion(*p.cell.kin, *p.cell.collision, c, q_start, ReadyQ(), o);
  };
  const PickPlaceMotion a = build(configs, ReadyQ(), serial), b = build(configs, ReadyQ(), two);
  ASSERT_TRUE(a.ok && b.ok) << a.message << " / " << b.message;
  ASSERT_EQ(a.trajectory.size(), b.trajectory.size());
  for (size_t k = 0; k < a.trajectory.size(); ++k) {
    EXPECT_EQ(a.trajectory[k].t_s, b.trajectory[k].t_s) << "knot " << k;
    EXPECT_EQ(a.trajectory[k].q_rad, b.trajectory[k].q_rad) << "knot " << k;
    EXPECT_EQ(a.trajectory[k].gripper, b.trajectory[k].gripper) << "knot " << k;
  }
  // The caller's model keeps the target (the pick side ignored it on its own copy).
  EXPECT_TRUE(TargetSeenAtGrasp(p, configs));
  // A bad start fails on the place side's first stage; a grasp in the table fails the pick side's
  // first stage while the roadmap from the (bad) start runs beside it: pick_approach is reported.
  Vector7d bad_start = ReadyQ();
  bad_start[3] = 0.0;
  Eigen::Isometry3d X_low = p.cell.kin->TcpPose(ReadyQ());
  X_low.translation() = Eigen::Vector3d(0.4, 0.0, -0.03);
  const diffik::IkResult low = diffik::SolvePoseIk(*p.cell.kin, nullptr, ReadyQ(), X_low, diffik::DiffIkOptions{});
  ASSERT_TRUE(low.converged) << low.message;
  diffik::PickPlaceConfigurations in_table = configs;
  in_table.q_rad[0] = low.q_rad;
  for (const auto& [c, q_start, stage] : {std::make_tuple(configs, bad_start, "from_start"),
                                          std::make_tuple(in_table, bad_start, "pick_approach"),
                                          std::make_tuple(in_table, ReadyQ(), "pick_approach")}) {
    const PickPlaceMotion f1 = build(c, q_start, serial), f2 = build(c, q_start, two);
    EXPECT_FALSE(f1.ok);
    EXPECT_EQ(f1.failed_stage, stage) << f1.message;
    EXPECT_EQ(f2.failed_stage, f1.failed_stage);
    EXPECT_EQ(f2.message, f1.message);
  }
  two.threads = -1;
  EXPECT_THROW(build(configs, ReadyQ(), two), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::motion
