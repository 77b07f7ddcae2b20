// The coupled six-configuration pick-and-place problem: convergence, the hand-object transform
// and the approach/entry offsets kept to 1e-6, the place modes (single pose, upright with any
// yaw, region), bad input.
#include "planner/diffik/pick_place.h"

#include <gtest/gtest.h>

#include "tests/diffik/diffik_fixture.h"
#include "common/input_error.h"

namespace twinpick::planner::diffik {
namespace {

using testing::Cell;

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X.translation() = p;
  return X;
}

// A 10 cm tall object standing at (0.5, 0.1) grasped from above at its centre (fingers along a
// 0.4 rad yawed axis); placed upright on the rack top (base at z = 0.06) with yaw 0.3.
PickPlaceSpec TypicalSpec(PlaceMode mode) {
  PickPlaceSpec s;
  s.X_WO_pick = Pose({0.50, 0.10, 0.05}, 0.0);
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  X_OH.translation() = Eigen::Vector3d(0.0, 0.0, 0.01);
  s.X_WH_pick = s.X_WO_pick * X_OH;
  s.X_WO_place = Pose({0.40, -0.40, 0.11}, 0.3);
  s.place_mode = mode;
  return s;
}

double Yaw(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }
double Tilt(const Eigen::Isometry3d& X) { return std::acos(std::clamp(X.linear()(2, 2), -1.0, 1.0)); }

// The checks every converged solution must pass.
void ExpectConsistent(const PickPlaceProblem& p, const PickPlaceSpec& spec, double tol) {
  const auto& kin = *Cell().kin;
  // Hand-object transform equal at pick and place.
  EXPECT_LE((p.X_OH_pick().matrix() - p.X_OH_place().matrix()).norm(), tol);
  // Approach: 10 cm back along the TCP z axis, same rotation; entry: approach + 20 cm in world z.
  for (int anchor : {0, 3}) {
    const Eigen::Isometry3d X_a = kin.TcpPose(p.q_rad()[anchor]);
    const Eigen::Isometry3d X_app = kin.TcpPose(p.q_rad()[anchor + 1]);
    const Eigen::Isometry3d X_ent = kin.TcpPose(p.q_rad()[anchor + 2]);
    const Eigen::Vector3d p_app = X_a.translation() - spec.approach_back_m * X_a.linear().col(2);
    EXPECT_LE((X_app.translation() - p_app).norm(), tol) << "anchor " << anchor;
    EXPECT_LE((X_app.linear() - X_a.linear()).norm(), tol) << "anchor " << anchor;
    EXPECT_LE((X_ent.translation() - p_app - Eigen::Vector3d(0, 0, spec.entry_up_m)).norm(), tol) << "anchor " << anchor;
    EXPECT_LE((X_ent.linear() - X_a.linear()).norm(), tol) << "anchor " << anchor;
  }
  for (const auto& q : p.q_rad()) {
    EXPECT_TRUE((q.array() >= kin.q_min_rad().array() - 1e-9).all());
    EXPECT_TRUE((q.array() <= kin.q_max_rad().array() + 1e-9).all());
  }
}

TEST(PickPlace, SinglePoseConvergesToTheExactPlacePose) {
  const auto& cell = Cell();
  const PickPlaceSpec spec = TypicalSpec(PlaceMode::kSinglePose);
  const PickPlaceConfigurations r = SolvePickPlace(*cell.kin, cell.collision.get(), spec, testing::ReadyQ(), DiffIkOptions{});
  ASSERT_TRUE(r.ok) << r.message;
  EXPECT_LE(r.max_position_error_m, 1e-4);
  EXPECT_LE(r.max_rotation_error_rad, 1e-3);
  EXPECT_LE(r.hand_object_mismatch, 1e-6);
  EXPECT_LE((r.X_WO_place.translation() - spec.X_WO_place.translation()).norm(), 1e-4);
  EXPECT_LE(Eigen::AngleAxisd(r.X_WO_place.linear().transpose() * spec.X_WO_place.linear()).angle(), 1e-3);
  // The pick TCP is at the grasp; the place hand carries the object with the pick's grasp.
  EXPECT_LE((cell.kin->TcpPose(r.q_rad[0]).translation() - spec.X_WH_pick.translation()).norm(), 1e-4);
  const Eigen::Isometry3d X_WH_place_expected = spec.X_WO_place * spec.X_WO_pick.inverse() * spec.X_WH_pick;
  EXPECT_LE((r.X_WH_place.translation() - X_WH_place_expected.translation()).norm(), 2e-4);
  EXPECT_GT(r.iterations, 5);
  ::testing::Test::RecordProperty("iterations", r.iterations);
}

TEST(PickPlace, HandObjectTransformAndOffsetsHeldTo1e6Over100Steps) {
  const auto& cell = Cell();
  const PickPlaceSpec spec = TypicalSpec(PlaceMode::kUprightAnyYaw);
  PickPlaceProblem p(*cell.kin, cell.collision.get(), spec, testing::ReadyQ(), DiffIkOptions{});
  int checked = 0;
  bool started = false;
  for (int step = 0; step < 100; ++step) {
    ASSERT_EQ(p.Step(), qp::QpStatus::kOptimal) << "step " << step;
    const PickPlaceErrors e = p.Errors();
    // From the iteration at which the convergence test first holds, every iteration keeps them.
    started = started || (e.max_position_m <= 1e-4 && e.max_rotation_rad <= 1e-3);
    if (!started) continue;
    ExpectConsistent(p, spec, 1e-6);
    EXPECT_LE(e.hand_object_mismatch, 1e-6) << "step " << step;
    EXPECT_LE(e.max_position_m, 1e-4) << "step " << step;
    ++checked;
  }
  EXPECT_GT(checked, 50);  // convergence started well within the 100 steps
}

TEST(PickPlace, UprightAnyYawLeavesTheYawFree) {
  const auto& cell = Cell();
  const PickPlaceSpec spec = TypicalSpec(PlaceMode::kUprightAnyYaw);
  Vector7d seed_b = testing::ReadyQ();
  seed_b[0] -= 0.7;
  seed_b[6] += 0.6;
  std::array<double, 2> yaw{};
  int i = 0;
  for (const Vector7d& seed : {testing::ReadyQ(), seed_b}) {
    const PickPlaceConfigurations r = SolvePickPlace(*cell.kin, cell.collision.get(), spec, seed, DiffIkOptions{});
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_LE(Tilt(r.X_WO_place), 1e-3);  // upright (the desired place pose is upright)
    EXPECT_LE((r.X_WO_place.translation() - spec.X_WO_place.translation()).norm(), 1e-4);
    EXPECT_LE(r.hand_object_mismatch, 1e-6);
    yaw[i++] = Yaw(r.X_WO_place);
  }
  // Different seeds, different yaws: nothing pulled the yaw to the nominal 0.3 rad.
  EXPECT_GT(std::abs(yaw[0] - yaw[1]), 0.05) << yaw[0] << " " << yaw[1];
  EXPECT_GT(std::max(std::abs(yaw[0] - 0.3), std::abs(yaw[1] - 0.3)), 0.05);
}

TEST(PickPlace, SinglePoseReachesTheExactYawFromBothSeeds) {
  const auto& cell = Cell();
  const PickPlaceSpec spec = TypicalSpec(PlaceMode::kSinglePose);
  Vector7d seed_b = testing::ReadyQ();
  seed_b[0] -= 0.7;
  seed_b[6] += 0.6;
  for (const Vector7d& seed : {testing::ReadyQ(), seed_b}) {
    const PickPlaceConfigurations r = SolvePickPlace(*cell.kin, cell.collision.get(), spec, seed, DiffIkOptions{});
    ASSERT_TRUE(r.ok) << r.message;
    EXPECT_NEAR(Yaw(r.X_WO_place), 0.3, 1e-3);
    EXPECT_LE(Tilt(r.X_WO_place), 1e-3);
  }
}

TEST(PickPlace, RegionModeStaysWithinItsBounds) {
  const auto& cell = Cell();
  PickPlaceSpec spec = TypicalSpec(PlaceMode::kRegion);
  spec.region_half_extent_m = Eigen::Vector2d(0.03, 0.02);
  PickPlaceProblem p(*cell.kin, cell.collision.get(), spec, testing::ReadyQ(), DiffIkOptions{});
  bool inside = false, converged = false;
  for (int step = 0; step < 300 && !converged; ++step) {
    ASSERT_EQ(p.Step(), qp::QpStatus::kOptimal) << "step " << step;
    const Eigen::Vector3d o = p.X_WO_beta().translation() - spec.X_WO_place.translation();
    const bool in_now = std::abs(o.x()) <= 0.03 + 1e-9 && std::abs(o.y()) <= 0.02 + 1e-9;
    // Once inside the region the object never leaves it.
    if (inside) {
      EXPECT_TRUE(in_now) << "step " << step << " offset " << o.transpose();
    }
    inside = inside || in_now;
    const PickPlaceErrors e = p.Errors();
    converged = e.max_position_m <= 1e-4 && e.max_rotation_rad <= 1e-3;
  }
  ASSERT_TRUE(converged);
  const Eigen::Isometry3d X = p.X_WO_beta();
  const Eigen::Vector3d o = X.translation() - spec.X_WO_place.translation();
  EXPECT_NEAR(o.z(), 0.0, 1e-4);
  EXPECT_LE(Eigen::AngleAxisd(X.linear().transpose() * spec.X_WO_place.linear()).angle(), 1e-3);
  // The region was used: the object did not go to the nominal point.
  EXPECT_GT(std::hypot(o.x(), o.y()), 1e-3);
  ExpectConsistent(p, spec, 1e-6);
}

TEST(PickPlace, BadSpecThrowsInputError) {
  const auto& cell = Cell();
  PickPlaceSpec spec = TypicalSpec(PlaceMode::kSinglePose);
  spec.approach_back_m = -0.1;
  EXPECT_THROW(SolvePickPlace(*cell.kin, nullptr, spec, testing::ReadyQ(), DiffIkOptions{}), twinpick::InputError);
  spec = TypicalSpec(PlaceMode::kRegion);
  spec.region_half_extent_m = Eigen::Vector2d(-0.01, 0.02);
  EXPECT_THROW(SolvePickPlace(*cell.kin, nullptr, spec, testing::ReadyQ(), DiffIkOptions{}), twinpick::InputError);
  spec = TypicalSpec(PlaceMode::kSinglePose);
  spec.X_WO_place.linear() *= 2.0;
  EXPECT_THROW(SolvePickPlace(*cell.kin, nullptr, spec, testing::ReadyQ(), DiffIkOptions{}), twinpick::InputError);
}

TEST(PickPlace, IterationLimitIsAResult) {
  const auto& cell = Cell();
  const PickPlaceConfigurations r =
      SolvePickPlace(*cell.kin, cell.collision.get(), TypicalSpec(PlaceMode::kSinglePose), testing::ReadyQ(), DiffIkOptions{}, 3);
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.iterations, 3);
  EXPECT_FALSE(r.message.empty());
}

}  // namespace
}  // namespace twinpick::planner::diffik
