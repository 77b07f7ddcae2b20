// The hand-region tests of a grasp pose against a target cloud (planner/pickplace/hand_region.h).
#include "planner/pickplace/hand_region.h"

#include <gtest/gtest.h>

namespace twinpick::planner::pickplace {
namespace {

// A top grasp: approach z_H straight down, closing axis y_H along -y_W, TCP at p_W.
Eigen::Isometry3d TopGrasp(const Eigen::Vector3d& p_W) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
  X.translation() = p_W;
  return X;
}

// The observed top face of a box (z = 0), 2 mm grid, |x| <= 20 mm, |y| <= half_y_m.
std::vector<Eigen::Vector3d> TopFace(double half_y_m) {
  std::vector<Eigen::Vector3d> cloud;
  for (double x = -0.02; x <= 0.02 + 1e-9; x += 0.002)
    for (double y = -half_y_m; y <= half_y_m + 1e-9; y += 0.002) cloud.emplace_back(x, y, 0.0);
  return cloud;
}

TEST(HandRegion, CountsOnlyPointsBetweenThePads) {
  const grasp::GripperGeometry gripper;
  const Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  // Centre, y = 3 cm, y = 5 cm, x = 2 cm, past the fingertips, toward the palm, behind the palm.
  const std::vector<Eigen::Vector3d> cloud = {{0, 0, 0},     {0, 0.03, 0},   {0, 0.05, 0},  {0.02, 0, 0},
                                              {0, 0, 0.02},  {0, 0, -0.04},  {0, 0, -0.05}};
  EXPECT_EQ(HandRegionPoints(X_WH, 0.07, gripper, cloud), 3);  // centre, y = 3 cm (inside +-3.5 cm), z = -4 cm
  EXPECT_EQ(HandRegionPoints(X_WH, 0.04, gripper, cloud), 2);
}

TEST(HandRegion, ABoxBetweenTheOpenFingersPasses) {
  const grasp::GripperGeometry gripper;
  // TCP 10 mm below the top of a 40 mm wide box: the top face lies between the pads.
  const HandRegionCheck c = CheckHandRegion(TopGrasp({0, 0, -0.01}), gripper, 0.10, TopFace(0.02), HandRegionLimits{});
  EXPECT_GT(c.region_points, 100);
  EXPECT_EQ(c.sweep_points, 0);
  EXPECT_TRUE(c.passed);
}

TEST(HandRegion, ABoxWiderThanTheOpeningIsInTheFingersWay) {
  const grasp::GripperGeometry gripper;
  // 90 mm across the closing axis: the open fingers (80 mm apart) come down onto the top face.
  const HandRegionCheck c = CheckHandRegion(TopGrasp({0, 0, -0.01}), gripper, 0.10, TopFace(0.045), HandRegionLimits{});
  EXPECT_GT(c.sweep_points, 10);
  EXPECT_FALSE(c.passed);
  // The same face 2 cm under the fingertips: the fingers never reach it, the region is empty.
  const HandRegionCheck above = CheckHandRegion(TopGrasp({0, 0, 0.035}), gripper, 0.10, TopFace(0.045), HandRegionLimits{});
  EXPECT_EQ(above.sweep_points, 0);
  EXPECT_EQ(above.region_points, 0);
  EXPECT_FALSE(above.passed);
}

TEST(HandRegion, AHandBesideTheObjectClosesOnNothing) {
  const grasp::GripperGeometry gripper;
  // 5 cm beside the box along the pads' width: nothing between the pads, nothing in the fingers.
  const HandRegionCheck c = CheckHandRegion(TopGrasp({0.05, 0, -0.01}), gripper, 0.10, TopFace(0.02), HandRegionLimits{});
  EXPECT_EQ(c.region_points, 0);
  EXPECT_EQ(c.sweep_points, 0);
  EXPECT_FALSE(c.passed);
}

TEST(HandRegion, PointsWithinTheInsetOfAFingerFaceDoNotCount) {
  const grasp::GripperGeometry gripper;
  const Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  const double pad_plane_y = 0.5 * gripper.max_width_m;
  // 1 mm and 3 mm inside the +y finger's inner face, at the TCP height.
  const std::vector<Eigen::Vector3d> shallow = {{0, pad_plane_y + 0.001, 0}};
  const std::vector<Eigen::Vector3d> deep = {{0, pad_plane_y + 0.003, 0}};
  EXPECT_EQ(OpenHandSweepPoints(X_WH, gripper, 0.10, 0.002, shallow), 0);
  EXPECT_EQ(OpenHandSweepPoints(X_WH, gripper, 0.10, 0.002, deep), 1);
  // Swept: a point 8 cm behind the fingertip along the approach is met on the way in.
  const std::vector<Eigen::Vector3d> on_the_way = {{0, pad_plane_y + 0.005, -0.08}};
  EXPECT_EQ(OpenHandSweepPoints(X_WH, gripper, 0.10, 0.002, on_the_way), 1);
  EXPECT_EQ(OpenHandSweepPoints(X_WH, gripper, 0.0, 0.002, on_the_way), 0);
}

// The observed top face (z = 0) of a 60 mm square box turned by yaw_rad about z, 0.25 mm grid.
std::vector<Eigen::Vector3d> TurnedSquareTop(double yaw_rad) {
  std::vector<Eigen::Vector3d> cloud;
  const Eigen::Matrix2d R = Eigen::Rotation2Dd(yaw_rad).toRotationMatrix();
  for (double u = -0.03; u <= 0.03 + 1e-9; u += 0.00025)
    for (double v = -0.03; v <= 0.03 + 1e-9; v += 0.00025) {
      const Eigen::Vector2d p = R * Eigen::Vector2d(u, v);
      cloud.emplace_back(p.x(), p.y(), 0.0);
    }
  return cloud;
}

TEST(HandRegion, ThePadOverlapIsHowFarTheTargetReachesIntoThePads) {
  const grasp::GripperGeometry gripper;  // 30 mm pads centred on the TCP
  // TCP 10 mm below the top face: the face is 10 mm behind the TCP, 25 mm from the fingertips.
  EXPECT_NEAR(PadOverlapM(TopGrasp({0, 0, -0.01}), gripper, TopFace(0.02)), 0.025, 1e-9);
  // TCP 10 mm above it: only the fingertips' last 5 mm meet the target.
  EXPECT_NEAR(PadOverlapM(TopGrasp({0, 0, 0.01}), gripper, TopFace(0.02)), 0.005, 1e-9);
  // TCP 30 mm below it: the whole pad (the overlap is at most the pad length).
  EXPECT_NEAR(PadOverlapM(TopGrasp({0, 0, -0.03}), gripper, TopFace(0.02)), 0.030, 1e-9);
  // Nothing between the pads: unknown.
  EXPECT_EQ(PadOverlapM(TopGrasp({0.05, 0, -0.01}), gripper, TopFace(0.02)), -1.0);
  // Two stray points nearer the palm do not count.
  std::vector<Eigen::Vector3d> stray = TopFace(0.02);
  stray.emplace_back(0, 0, 0.03);
  stray.emplace_back(0.002, 0, 0.03);
  EXPECT_NEAR(PadOverlapM(TopGrasp({0, 0, 0.01}), gripper, stray), 0.005, 1e-9);
}

TEST(HandRegion, ADeepGraspRanksBeforeAShallowOne) {
  const grasp::GripperGeometry gripper;
  const HandRegionCheck deep = CheckHandRegion(TopGrasp({0, 0, -0.01}), gripper, 0.10, TopFace(0.02), HandRegionLimits{});
  const HandRegionCheck shallow = CheckHandRegion(TopGrasp({0, 0, 0.01}), gripper, 0.10, TopFace(0.02), HandRegionLimits{});
  EXPECT_TRUE(deep.passed && deep.deep);
  EXPECT_TRUE(shallow.passed);
  EXPECT_FALSE(shallow.deep);
  EXPECT_GT(deep.Rank(), shallow.Rank());
}

TEST(HandRegion, TheContactOutlineAngleIsThatOfTheFacesTheFingersMeet) {
  const grasp::GripperGeometry gripper;
  const Eigen::Isometry3d X_WH = TopGrasp({0, 0, -0.01});
  // Faces square to the closing axis, turned by 15 deg, and closed across the corners (45 deg):
  // the grid quantises the outline by 0.25 mm over the 4 mm between slices, so within 4 deg.
  EXPECT_NEAR(ContactOutlineAngleRad(X_WH, gripper, TurnedSquareTop(0.0)), 0.0, 0.07);
  EXPECT_NEAR(ContactOutlineAngleRad(X_WH, gripper, TurnedSquareTop(15.0 * M_PI / 180.0)), 15.0 * M_PI / 180.0, 0.07);
  EXPECT_NEAR(ContactOutlineAngleRad(X_WH, gripper, TurnedSquareTop(M_PI / 4.0)), M_PI / 4.0, 0.07);
  const HandRegionCheck square = CheckHandRegion(X_WH, gripper, 0.10, TurnedSquareTop(0.0), HandRegionLimits{});
  const HandRegionCheck corner = CheckHandRegion(X_WH, gripper, 0.10, TurnedSquareTop(M_PI / 4.0), HandRegionLimits{});
  EXPECT_TRUE(square.passed && square.outline_ok);
  EXPECT_FALSE(corner.outline_ok);
  EXPECT_GT(square.Rank(), corner.Rank());
  // Too few points: unknown.
  EXPECT_EQ(ContactOutlineAngleRad(X_WH, gripper, {{0, 0, 0}}), -1.0);
}

}  // namespace
}  // namespace twinpick::planner::pickplace
