// Joint-space paths with OMPL LazyPRM on the full cell plus a box obstacle: a path around the
// box whose densely sampled states are all collision-free, invalid start/goal reported with the
// colliding pair, the direct motion when free, roadmap reuse, the TCP floor, the timeout.
#include <gtest/gtest.h>

#include "tests/motion/motion_fixture.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

using testing::ReadyQ;

// A 16 x 10 x 45 cm wall on the table right in front of the robot, around the ready TCP.
const testing::Cell& WallCell() {
  static const testing::Cell cell = testing::MakeCell(
      "<worldbody><body name=\"obstacle_0\" pos=\"0.35 0 0.225\">"
      "<geom name=\"obstacle_0_box\" type=\"box\" size=\"0.08 0.05 0.225\" rgba=\"0.5 0.5 0.5 1\"/>"
      "</body></worldbody>");
  return cell;
}

// Ready with joint 1 turned: the hand on either side of the wall.
Vector7d Side(double q1_rad) {
  Vector7d q = ReadyQ();
  q[0] = q1_rad;
  return q;
}

TEST(JointPathPlanner, GoesAroundTheWallWithEveryDenseStateFree) {
  const auto& c = WallCell();
  const Vector7d a = Side(0.6), b = Side(-0.6);
  const PrmOptions o;
  ASSERT_TRUE(ConfigurationFree(*c.kin, *c.collision, a, o.collision_margin_m, o.self_margin_m));
  ASSERT_TRUE(ConfigurationFree(*c.kin, *c.collision, b, o.collision_margin_m, o.self_margin_m));
  // The direct joint-space motion goes through the wall (else the test proves nothing).
  ASSERT_GE(testing::FirstInvalidState(c, {a, b}, 0.01, 0.0), 0);

  const PrmResult r = PlanJointPath(*c.kin, *c.collision, a, b);
  ASSERT_TRUE(r.ok) << r.message;
  ASSERT_GE(r.q_path.size(), 3u);
  EXPECT_EQ(r.q_path.front(), a);
  EXPECT_EQ(r.q_path.back(), b);
  EXPECT_EQ(testing::FirstInvalidState(c, r.q_path, 0.002, 0.0), -1);
  EXPECT_GT(r.planning_time_s, 0.0);
  EXPECT_GT(r.roadmap_vertices, 0);
}

TEST(JointPathPlanner, DirectMotionWhenItIsFree) {
  const auto& c = WallCell();
  const PrmResult r = PlanJointPath(*c.kin, *c.collision, Side(0.6), Side(0.9));
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.q_path.size(), 2u);
  EXPECT_EQ(r.roadmap_vertices, 0);  // no roadmap was needed
}

TEST(JointPathPlanner, InvalidStartOrGoalNamesTheCollidingPair) {
  const auto& c = WallCell();
  const Vector7d inside = ReadyQ();  // the ready TCP is inside the wall
  ASSERT_TRUE(testing::InCollision(c, inside, 0.0));
  const PrmResult start = PlanJointPath(*c.kin, *c.collision, inside, Side(-0.6));
  EXPECT_FALSE(start.ok);
  EXPECT_NE(start.message.find("start configuration invalid"), std::string::npos) << start.message;
  EXPECT_NE(start.message.find("obstacle_0"), std::string::npos) << start.message;
  EXPECT_TRUE(start.q_path.empty());
  const PrmResult goal = PlanJointPath(*c.kin, *c.collision, Side(0.6), inside);
  EXPECT_FALSE(goal.ok);
  EXPECT_NE(goal.message.find("goal configuration invalid"), std::string::npos) << goal.message;
  // Outside the joint limits.
  Vector7d beyond = Side(0.6);
  beyond[3] = 0.0;  // joint 4 range ends at -0.0698
  const PrmResult limits = PlanJointPath(*c.kin, *c.collision, beyond, Side(-0.6));
  EXPECT_FALSE(limits.ok);
  EXPECT_NE(limits.message.find("joint 4 outside its range"), std::string::npos) << limits.message;
}

TEST(JointPathPlanner, RoadmapIsReusedAcrossQueries) {
  const auto& c = WallCell();
  JointPathPlanner planner(*c.kin, *c.collision);
  const int vertices = planner.GrowRoadmap(0.2);
  EXPECT_GT(vertices, 20);
  const PrmResult there = planner.Plan(Side(0.6), Side(-0.6));
  ASSERT_TRUE(there.ok) << there.message;
  const PrmResult back = planner.Plan(Side(-0.7), Side(0.7));
  ASSERT_TRUE(back.ok) << back.message;
  EXPECT_GE(back.roadmap_vertices, vertices);  // the same roadmap, grown only when needed
  EXPECT_EQ(testing::FirstInvalidState(c, there.q_path, 0.002, 0.0), -1);
  EXPECT_EQ(testing::FirstInvalidState(c, back.q_path, 0.002, 0.0), -1);
}

TEST(JointPathPlanner, TcpFloorMakesLowStatesInvalid) {
  const auto& c = WallCell();
  PrmOptions o;
  o.tcp_floor_z_m = 0.6;  // the ready TCP is at 0.43 m
  const PrmResult r = PlanJointPath(*c.kin, *c.collision, Side(0.6), Side(0.9), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("TCP below the floor"), std::string::npos) << r.message;
}

TEST(JointPathPlanner, TimeoutIsAResultWithAMessage) {
  const auto& c = WallCell();
  PrmOptions o;
  o.roadmap_milestones = 0;  // no roadmap ahead of the query
  o.solve_time_s = 1e-6;     // far too little to find a way around the wall
  const PrmResult r = PlanJointPath(*c.kin, *c.collision, Side(0.6), Side(-0.6), o);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("no joint path within"), std::string::npos) << r.message;
  EXPECT_TRUE(r.q_path.empty());
}

TEST(JointPathPlanner, RejectsBadOptions) {
  const auto& c = WallCell();
  PrmOptions o;
  o.edge_resolution_rad = 0.0;
  EXPECT_THROW(PlanJointPath(*c.kin, *c.collision, Side(0.6), Side(0.9), o), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::motion
