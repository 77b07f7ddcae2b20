// Straight Cartesian segments on the full cell: spacing and tracking tolerances at every
// waypoint, rotation steps, failure for an unreachable target, and the collision limit.
#include <gtest/gtest.h>

#include <cmath>

#include "tests/motion/motion_fixture.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

using testing::ReadyQ;

const testing::Cell& PlainCell() {
  static const testing::Cell cell = testing::MakeCell();
  return cell;
}

double AngleBetween(const Eigen::Matrix3d& a, const Eigen::Matrix3d& b) { return Eigen::AngleAxisd(a.transpose() * b).angle(); }

// Every waypoint on the straight line (position within 2 mm of the line point at the same
// fraction; rotation within 1 deg of the slerp), consecutive waypoints <= 5 mm / 1 deg apart.
void ExpectOnTheLine(const kinematics::ArmKinematics& kin, const CartesianResult& r, const Eigen::Isometry3d& X_0,
                     const Eigen::Isometry3d& X_1) {
  const size_t n = r.q_path.size() - 1;
  ASSERT_GE(n, 1u);
  const Eigen::Quaterniond q0(X_0.linear()), q1(X_1.linear());
  for (size_t i = 0; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    const Eigen::Isometry3d X = kin.TcpPose(r.q_path[i]);
    const Eigen::Vector3d p_line = X_0.translation() + f * (X_1.translation() - X_0.translation());
    EXPECT_LE((X.translation() - p_line).norm(), 0.002) << "waypoint " << i;
    EXPECT_LE(AngleBetween(X.linear(), q0.slerp(f, q1).toRotationMatrix()), M_PI / 180) << "waypoint " << i;
    if (i == 0) continue;
    const Eigen::Isometry3d X_prev = kin.TcpPose(r.q_path[i - 1]);
    EXPECT_LE((X.translation() - X_prev.translation()).norm(), 0.005 + 0.001) << "waypoint " << i;
    EXPECT_LE(AngleBetween(X.linear(), X_prev.linear()), 1.2 * M_PI / 180) << "waypoint " << i;
    EXPECT_LT((r.q_path[i] - r.q_path[i - 1]).cwiseAbs().maxCoeff(), 0.1) << "waypoint " << i;
  }
  EXPECT_LE(r.max_position_error_m, 0.002);
  EXPECT_LE(r.max_rotation_error_rad, M_PI / 180);
}

TEST(CartesianSegment, ReadyPoseDown15cmStaysOnTheLine) {
  const auto& c = PlainCell();
  const Eigen::Isometry3d X_0 = c.kin->TcpPose(ReadyQ());
  Eigen::Isometry3d X_1 = X_0;
  X_1.translation().z() -= 0.15;
  const CartesianResult r = TrackStraightSegment(*c.kin, c.collision.get(), ReadyQ(), X_1);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_EQ(r.q_path.size(), 31u);  // 150 mm at 5 mm spacing
  EXPECT_EQ(r.q_path.front(), ReadyQ());
  ExpectOnTheLine(*c.kin, r, X_0, X_1);
  EXPECT_LE((c.kin->TcpPose(r.q_path.back()).translation() - X_1.translation()).norm(), 0.002);
}

TEST(CartesianSegment, RotationIsSlerpedInStepsOfAtMostOneDegree) {
  const auto& c = PlainCell();
  const Eigen::Isometry3d X_0 = c.kin->TcpPose(ReadyQ());
  Eigen::Isometry3d X_1 = X_0;
  X_1.translation() += Eigen::Vector3d(0.05, 0.03, -0.04);
  X_1.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_0.linear();
  const CartesianResult r = TrackStraightSegment(*c.kin, c.collision.get(), ReadyQ(), X_1);
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_GE(r.q_path.size(), static_cast<size_t>(std::ceil(0.5 / (M_PI / 180))) + 1);  // 29 rotation steps
  ExpectOnTheLine(*c.kin, r, X_0, X_1);
}

TEST(CartesianSegment, UnreachableTargetIsReportedWithTheWaypoint) {
  const auto& c = PlainCell();
  Eigen::Isometry3d X_1 = c.kin->TcpPose(ReadyQ());
  X_1.translation() = Eigen::Vector3d(1.5, 0.0, 0.3);
  const CartesianResult r = TrackStraightSegment(*c.kin, c.collision.get(), ReadyQ(), X_1);
  EXPECT_FALSE(r.ok);
  EXPECT_NE(r.message.find("waypoint"), std::string::npos) << r.message;
  // It stops where the arm runs out of reach (tracking error or the elbow whipping near the
  // stretched singularity); the configurations reached so far are returned.
  const bool stopped = r.max_position_error_m > 0.002 || r.message.find("IK branch jump") != std::string::npos;
  EXPECT_TRUE(stopped) << r.message;
  EXPECT_GT(r.q_path.size(), 10u);
  EXPECT_GT((c.kin->TcpPose(r.q_path.back()).translation() - X_1.translation()).norm(), 0.3);
}

TEST(CartesianSegment, CollisionLimitStopsTheHandAtTheTable) {
  const auto& c = PlainCell();
  Eigen::Isometry3d X_1 = c.kin->TcpPose(ReadyQ());
  X_1.translation().z() = -0.02;  // TCP 2 cm below the table top
  const CartesianResult with = TrackStraightSegment(*c.kin, c.collision.get(), ReadyQ(), X_1);
  EXPECT_FALSE(with.ok) << with.message;
  // Without the collision model the same line is tracked into the table.
  const CartesianResult without = TrackStraightSegment(*c.kin, nullptr, ReadyQ(), X_1);
  EXPECT_TRUE(without.ok) << without.message;
  EXPECT_TRUE(testing::InCollision(c, without.q_path.back(), 0.0));
}

TEST(CartesianSegment, RejectsBadOptions) {
  const auto& c = PlainCell();
  CartesianOptions o;
  o.max_spacing_m = 0.0;
  EXPECT_THROW(TrackStraightSegment(*c.kin, nullptr, ReadyQ(), c.kin->TcpPose(ReadyQ()), o), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::motion
