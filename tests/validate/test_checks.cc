// The offline checks as a library: every check fires on a crafted bad plan and names where
// (time, joint or link pair) and by how much; the oracle's plan passes them all.
#include <algorithm>
#include <random>

#include <gtest/gtest.h>

#include "planner/validation/collision_sweep.h"
#include "planner/validation/gripper_events.h"
#include "planner/validation/kinematic_limits.h"
#include "tests/validate/crafted_plans.h"
#include "tests/validate/validate_fixture.h"

namespace twinpick::testing {
namespace {

namespace val = planner::validation;

struct AllChecks {
  std::vector<val::CheckResult> checks;
  const val::CheckResult& Get(const std::string& id) const {
    for (const auto& c : checks)
      if (c.id == id) return c;
    throw std::runtime_error("no check " + id);
  }
  std::vector<std::string> Failed() const {
    std::vector<std::string> out;
    for (const auto& c : checks)
      if (!c.passed) out.push_back(c.id);
    return out;
  }
};

// The library checks as the pipeline runs them (no physics).
AllChecks RunChecks(const twinpick::JointTrajectory& plan) {
  ValidateWorld& w = ValidateWorld::Get();
  AllChecks out;
  const auto limits = val::KinematicLimits::Panda(w.joint_limits.q_min_rad, w.joint_limits.q_max_rad);
  out.checks = val::CheckKinematicLimits(plan, limits, val::ComputeDerivatives(plan));
  const auto events = val::FindGripperEvents(plan, w.geometry->kinematics());
  const val::GripperEvent* close = nullptr;
  for (const auto& e : events)
    if (e.close && !close) close = &e;
  const auto sweep = val::SweepCollisions(plan, *w.geometry, w.scene_a.target_object, close);
  out.checks.push_back(sweep.environment);
  out.checks.push_back(sweep.self);
  out.checks.push_back(val::CheckGripperEvents(plan, events, *w.geometry, w.scene_a.target_object,
                                               w.scene_a.place_target_W_m));
  return out;
}

// A plan that only moves one joint is not a pick-and-place: compare limit/collision checks only.
std::vector<std::string> FailedExceptGripper(const AllChecks& a) {
  auto f = a.Failed();
  f.erase(std::remove(f.begin(), f.end(), "gripper"), f.end());
  return f;
}

void OraclePlanPassesEveryCheck() {
  const AllChecks a = RunChecks(ValidateWorld::Get().plan_a.planned);
  for (const auto& c : a.checks) EXPECT_TRUE(c.passed) << c.id << ": " << c.summary;
}

void OverVelocityNamesJointTimeAndExcess() {
  // Joint 1 by 2 rad in 1.2 s: quintic peak 1.875 * 2 / 1.2 = 3.125 rad/s > 2.175; accel 8 < 15.
  auto q1 = Ready();
  q1[0] += 2.0;
  const AllChecks a = RunChecks(QuinticMove(Ready(), q1, 1.2, 0.01));
  EXPECT_EQ(FailedExceptGripper(a), std::vector<std::string>{"velocity"}) << a.Get("velocity").summary;
  const auto& v = a.Get("velocity").violations.at(0);
  EXPECT_EQ(v.where, "panda_joint1");
  EXPECT_NEAR(v.value, 3.125, 0.01);
  EXPECT_NEAR(v.excess, 3.125 - 2.175, 0.01);
  EXPECT_NEAR(v.t_peak_s, 0.2 + 0.6, 0.02);
  EXPECT_NE(v.message.find("panda_joint1"), std::string::npos);
  EXPECT_NE(v.message.find("at t = " + val::Num(v.t_peak_s) + " s"), std::string::npos) << v.message;
}

void OverAccelerationNamesJoint() {
  // Joint 2 by 0.3 rad in 0.4 s: peak accel 5.77 * 0.3 / 0.16 = 10.8 > 7.5 rad/s^2; velocity 1.4 < 2.175.
  auto q1 = Ready();
  q1[1] += 0.3;
  const AllChecks a = RunChecks(QuinticMove(Ready(), q1, 0.4, 0.005));
  EXPECT_EQ(FailedExceptGripper(a), std::vector<std::string>{"acceleration"}) << a.Get("acceleration").summary;
  const auto& v = a.Get("acceleration").violations.at(0);
  EXPECT_EQ(v.where, "panda_joint2");
  EXPECT_NEAR(v.value, 10.8, 0.3);
  EXPECT_NEAR(v.limit, 7.5, 1e-12);
  EXPECT_GT(v.excess, 3.0);
}

void JerkNamesJoint() {
  // Joint 2: +7 rad/s^2 for 0.1 s then -7 for 0.1 s, knots every 0.5 ms: acceleration 7 < 7.5,
  // jerk at the switches >= 3.5 / 0.0005 = 7000 > 3750 rad/s^3.
  twinpick::JointTrajectory plan;
  const auto q0 = Ready();
  const double dt = 0.0005, a = 7.0, t0 = 0.1, T = 0.1;
  for (int i = 0; i * dt <= t0 + 2 * T + 0.1 + 1e-12; ++i) {
    const double t = i * dt;
    const double u = std::clamp(t - t0, 0.0, 2 * T);
    const double s = u <= T ? 0.5 * a * u * u : 0.5 * a * T * T + a * T * (u - T) - 0.5 * a * (u - T) * (u - T);
    twinpick::TrajectoryPoint p;
    p.t_s = t;
    p.q_rad = q0;
    p.q_rad[1] += s;
    plan.push_back(p);
  }
  const AllChecks r = RunChecks(plan);
  EXPECT_EQ(FailedExceptGripper(r), std::vector<std::string>{"jerk"}) << r.Get("jerk").summary << " | "
                                                                        << r.Get("acceleration").summary;
  const auto& v = r.Get("jerk").violations.at(0);
  EXPECT_EQ(v.where, "panda_joint2");
  EXPECT_GT(v.value, 3750.0);
  EXPECT_NEAR(v.t_peak_s, t0 + T, 0.002);  // the +7 -> -7 switch is the worst
}

void JointPositionLimitNamesJointAndExcess() {
  // Joint 4 from ready to -0.03 rad: its upper bound is -0.0698 rad.
  auto q1 = Ready();
  q1[3] = -0.03;
  const AllChecks a = RunChecks(QuinticMove(Ready(), q1, 4.0, 0.02));
  const auto& pos = a.Get("position");
  ASSERT_FALSE(pos.passed);
  const auto& v = pos.violations.at(0);
  EXPECT_EQ(v.where, "panda_joint4");
  EXPECT_NEAR(v.value, -0.03, 1e-9);
  EXPECT_NEAR(v.excess, -0.03 - ValidateWorld::Get().joint_limits.q_max_rad[3], 1e-9);
  EXPECT_NEAR(v.t_peak_s, 4.2, 0.03);
}

void PathThroughTheTableNamesTheLinkAndTable() {
  ValidateWorld& w = ValidateWorld::Get();
  // Lean the shoulder forward until the TCP is 10 cm below the table top.
  auto q1 = Ready();
  for (double dq = 0.0; dq < 2.5; dq += 0.01) {
    q1[1] = Ready()[1] + dq;
    if (w.geometry->kinematics().TcpPose(Eigen::Map<const Eigen::Matrix<double, 7, 1>>(q1.data())).translation().z() < -0.10)
      break;
  }
  ASSERT_LT(q1[1], w.joint_limits.q_max_rad[1]);
  const AllChecks a = RunChecks(QuinticMove(Ready(), q1, 5.0, 0.02));
  const auto& env = a.Get("environment");
  ASSERT_FALSE(env.passed);
  bool table = false;
  for (const auto& v : env.violations) {
    if (v.where.find("table") != std::string::npos) table = true;
    EXPECT_GT(v.excess, 0.0);
  }
  EXPECT_TRUE(table) << env.summary;
  EXPECT_LT(env.violations.at(0).value, -0.05);  // deep penetration, reported in metres
  EXPECT_NE(env.violations.at(0).message.find("penetrates by"), std::string::npos) << env.violations.at(0).message;
}

void SelfCollisionNamesTheProxyPair() {
  ValidateWorld& w = ValidateWorld::Get();
  const auto& kin = w.geometry->kinematics();
  // A configuration inside the joint limits where two non-adjacent links overlap (seeded search).
  std::mt19937 rng(7);
  std::array<double, 7> q_bad{};
  bool found = false;
  planner::kinematics::ArmKinematics::Frames f;
  for (int it = 0; it < 200000 && !found; ++it) {
    for (int j = 0; j < 7; ++j)
      q_bad[j] = std::uniform_real_distribution<double>(w.joint_limits.q_min_rad[j], w.joint_limits.q_max_rad[j])(rng);
    kin.ComputeFrames(Eigen::Map<const Eigen::Matrix<double, 7, 1>>(q_bad.data()), &f);
    found = !w.geometry->collision().CloseSelfPairs(f, -0.01).empty();
  }
  ASSERT_TRUE(found);
  const AllChecks a = RunChecks(QuinticMove(Ready(), q_bad, 8.0, 0.02));
  const auto& self = a.Get("self");
  ASSERT_FALSE(self.passed);
  const auto& v = self.violations.at(0);
  EXPECT_NE(v.where.find(" vs "), std::string::npos);
  EXPECT_LT(v.value, -0.01);
  EXPECT_GE(v.t_peak_s, 0.2);
  EXPECT_NE(v.message.find("penetrates by"), std::string::npos) << v.message;
}

void GripperClosingInMidAirIsFound() {
  // The oracle's plan with the close moved 3 s earlier (the arm still far from the object).
  twinpick::JointTrajectory plan = ValidateWorld::Get().plan_a.planned;
  size_t close = 0;
  while (plan[close].gripper < 0.5) ++close;
  const double t_early = plan[close].t_s - 3.0;
  for (auto& p : plan)
    if (p.t_s >= t_early && p.t_s < plan[close].t_s) p.gripper = 1.0;
  const AllChecks a = RunChecks(plan);
  const auto& g = a.Get("gripper");
  ASSERT_FALSE(g.passed);
  const auto& v = g.violations.at(0);
  EXPECT_NE(v.message.find("mid-air"), std::string::npos) << v.message;
  EXPECT_NEAR(v.t_peak_s, t_early, 0.03);
  EXPECT_GT(v.value, 0.05);  // the TCP is centimetres away from the target
}

void GripperNeverOpeningIsFound() {
  twinpick::JointTrajectory plan = ValidateWorld::Get().plan_a.planned;
  size_t close = 0;
  while (plan[close].gripper < 0.5) ++close;
  for (size_t i = close; i < plan.size(); ++i) plan[i].gripper = 1.0;
  const AllChecks a = RunChecks(plan);
  const auto& g = a.Get("gripper");
  ASSERT_FALSE(g.passed);
  bool never = false;
  for (const auto& v : g.violations) never |= v.message.find("never opens") != std::string::npos;
  EXPECT_TRUE(never) << g.summary;
}

void GripperNeverClosingIsFound() {
  twinpick::JointTrajectory plan = ValidateWorld::Get().plan_a.planned;
  for (auto& p : plan) p.gripper = 0.0;
  const auto& g = RunChecks(plan).Get("gripper");
  ASSERT_FALSE(g.passed);
  EXPECT_NE(g.summary.find("never closes"), std::string::npos) << g.summary;
}

void DenseSweepStepsAtMostOneMillimetre() {
  ValidateWorld& w = ValidateWorld::Get();
  const auto sweep = val::SweepCollisions(w.plan_a.planned, *w.geometry, w.scene_a.target_object, nullptr);
  EXPECT_LE(sweep.max_sample_step_m, 0.001 + 1e-12);
  EXPECT_GT(sweep.samples, static_cast<long>(w.plan_a.planned.size()));
}

// One test per family (ctest runs each test in its own process; the fixture is built once per process).
TEST(ValidateChecks, OraclePlanPassesEveryCheckAtDenseSampling) {
  {
    SCOPED_TRACE("OraclePlanPassesEveryCheck");
    OraclePlanPassesEveryCheck();
  }
  {
    SCOPED_TRACE("DenseSweepStepsAtMostOneMillimetre");
    DenseSweepStepsAtMostOneMillimetre();
  }
}

TEST(ValidateChecks, LimitChecksNameJointTimeAndExcess) {
  {
    SCOPED_TRACE("OverVelocityNamesJointTimeAndExcess");
    OverVelocityNamesJointTimeAndExcess();
  }
  {
    SCOPED_TRACE("OverAccelerationNamesJoint");
    OverAccelerationNamesJoint();
  }
  {
    SCOPED_TRACE("JerkNamesJoint");
    JerkNamesJoint();
  }
  {
    SCOPED_TRACE("JointPositionLimitNamesJointAndExcess");
    JointPositionLimitNamesJointAndExcess();
  }
}

TEST(ValidateChecks, CollisionChecksNameThePairAndDepth) {
  {
    SCOPED_TRACE("PathThroughTheTableNamesTheLinkAndTable");
    PathThroughTheTableNamesTheLinkAndTable();
  }
  {
    SCOPED_TRACE("SelfCollisionNamesTheProxyPair");
    SelfCollisionNamesTheProxyPair();
  }
}

TEST(ValidateChecks, GripperChecksFindInconsistentEvents) {
  {
    SCOPED_TRACE("GripperClosingInMidAirIsFound");
    GripperClosingInMidAirIsFound();
  }
  {
    SCOPED_TRACE("GripperNeverOpeningIsFound");
    GripperNeverOpeningIsFound();
  }
  {
    SCOPED_TRACE("GripperNeverClosingIsFound");
    GripperNeverClosingIsFound();
  }
}

}  // namespace
}  // namespace twinpick::testing
