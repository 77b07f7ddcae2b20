// The DFS baseline on detector volumes made by hand around a known good grasp, the hand-region
// test, the place poses it tries, and the failure classes.
#include "planner/pickplace/baseline_planner.h"

#include <gtest/gtest.h>

#include "known_grasp.h"
#include "planner/pickplace/place_targets.h"

namespace twinpick::planner::pickplace {
namespace {

using testing::KnownGrasp;
using testing::SceneFixture;

class BaselinePlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixture_ = testing::MakeSceneFixture(1, 3).release();
    const auto g = testing::FindKnownGrasp(*fixture_);
    ASSERT_TRUE(g.has_value()) << "no known good grasp on the test scene";
    grasp_ = new KnownGrasp(*g);
  }
  static void TearDownTestSuite() {
    delete grasp_;
    delete fixture_;
  }
  PickPlaceRequest Request(const learning::DetectorVolumes* volumes) const {
    PickPlaceRequest r = testing::SceneRequest(*fixture_);
    r.volumes = volumes;
    r.options.ff_quality_threshold = 0.5;  // the hand-made peak is blurred by the detector's smoothing
    return r;
  }
  static SceneFixture* fixture_;
  static KnownGrasp* grasp_;
};
SceneFixture* BaselinePlannerTest::fixture_ = nullptr;
KnownGrasp* BaselinePlannerTest::grasp_ = nullptr;

TEST_F(BaselinePlannerTest, KnownGraspVolumesGiveAFeasiblePlanAndCountSolves) {
  const learning::DetectorVolumes v = testing::VolumesAround(fixture_->perception, *grasp_, 0.95, 25.0, 2.5);
  {
    const Eigen::Isometry3d X_HW = grasp_->X_WH.inverse();
    Eigen::AlignedBox3d box;
    for (const auto& p : fixture_->perception.target_cloud_W_m) box.extend(X_HW * p);
    std::cout << "cloud " << fixture_->perception.target_cloud_W_m.size() << " points, in H: " << box.min().transpose()
              << " .. " << box.max().transpose() << ", width " << grasp_->width_m << ", hand region "
              << HandRegionPoints(grasp_->X_WH, grasp_->width_m, grasp::GripperGeometry{}, fixture_->perception.target_cloud_W_m) << "\n";
  }
  const PickPlaceResult r = BaselinePlanner().Plan(Request(&v));
  ASSERT_TRUE(r.ok) << ToString(r.failure) << ": " << r.message;
  EXPECT_FALSE(r.plan.empty());
  EXPECT_GE(r.candidates, 1);
  EXPECT_GE(r.survivors, 1);
  EXPECT_GE(r.pick_trajectory_solves, 1);
  EXPECT_GE(r.place_trajectory_solves, 1);
  EXPECT_LE(r.place_trajectory_solves, r.pick_trajectory_solves * 12);
  EXPECT_GT(r.trajectory_ik_s, 0.0);
  EXPECT_LT((r.chosen.X_WH_pick.translation() - grasp_->X_WH.translation()).norm(), 0.01);
  EXPECT_NEAR(r.chosen.grs_N, 25.0, 1e-4);
  // The place: upright at the target.
  const Eigen::Vector3d up = r.chosen.configs.X_WO_place.linear() * fixture_->target.upright_axis_O.normalized();
  EXPECT_GT(up.z(), std::cos(0.02));
  for (const char* stage : {"world_model", "detect", "ff_detection", "hand_region", "pick_trajectory",
                            "place_trajectory", "motion", "total"})
    EXPECT_TRUE(r.timings_s.count(stage)) << stage;
  std::cout << r.message << "; pick solves " << r.pick_trajectory_solves << ", place solves "
            << r.place_trajectory_solves << ", total " << r.timings_s.at("total") << " s\n";
}

TEST_F(BaselinePlannerTest, EmptyVolumesAreNoCandidate) {
  KnownGrasp g = *grasp_;
  const learning::DetectorVolumes v = testing::VolumesAround(fixture_->perception, g, 0.0, 0.0, 0.0);
  const PickPlaceResult r = BaselinePlanner().Plan(Request(&v));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failure, FailureClass::kNoCandidate);
  EXPECT_EQ(r.pick_trajectory_solves, 0);
  EXPECT_FALSE(r.message.empty());
}

TEST_F(BaselinePlannerTest, GraspAwayFromTheTargetFailsTheHandRegionTest) {
  KnownGrasp g = *grasp_;
  g.X_WH.translation() += Eigen::Vector3d(0.0, 0.0, 0.12);  // in the air above the target
  const learning::DetectorVolumes v = testing::VolumesAround(fixture_->perception, g, 0.95, 25.0, 2.5);
  const PickPlaceResult r = BaselinePlanner().Plan(Request(&v));
  EXPECT_FALSE(r.ok);
  EXPECT_EQ(r.failure, FailureClass::kInvalidGrasp) << r.message;
  EXPECT_GE(r.candidates, 1);
  EXPECT_EQ(r.survivors, 0);
  EXPECT_EQ(r.pick_trajectory_solves, 0);
}

TEST(BaselinePlacePoses, TwelveYawsForAnyYawOnePoseForSingle) {
  PlaceTarget t;
  const Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  const Eigen::Vector3d p(0.5, -0.4, 0.1);
  const auto any = BaselinePlacePoses(t, X_WO, Eigen::Vector3d::UnitZ(), p, 12);
  ASSERT_EQ(any.size(), 12u);
  for (size_t i = 0; i < any.size(); ++i) {
    EXPECT_NEAR(any[i].linear().col(2).z(), 1.0, 1e-9);
    EXPECT_NEAR(std::atan2(any[i].linear()(1, 0), any[i].linear()(0, 0)),
                std::remainder(2.0 * 3.14159265358979 * i / 12.0, 2.0 * 3.14159265358979), 1e-9);
  }
  t.kind = PlaceTargetKind::kSinglePose;
  EXPECT_EQ(BaselinePlacePoses(t, X_WO, Eigen::Vector3d::UnitZ(), p, 12).size(), 1u);
  t.kind = PlaceTargetKind::kRegion;
  EXPECT_EQ(BaselinePlacePoses(t, X_WO, Eigen::Vector3d::UnitZ(), p, 12).size(), 5u);
}

}  // namespace
}  // namespace twinpick::planner::pickplace
