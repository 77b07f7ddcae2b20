// The floating-hand grasp trial (gravity on, table, scene objects): an easy top grasp of a
// catalog box lifts it; a pregrasp inside the table is a collision; closing in thin air is no grasp.
#include "twin/floating_hand.h"

#include <algorithm>

#include <gtest/gtest.h>

#include "twin/data_paths.h"
#include "twin/floating_hand_model.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "tests/twin/object_collision_helpers.h"

namespace twinpick::twin {
namespace {

// One catalog box (69 x 66 x 142 mm) standing upright at (0.5, 0.1) on the table.
struct BoxScene {
  Scene scene;
  double top_z_m = 0.0;
};

BoxScene MakeBoxScene() {
  const ObjectCatalog catalog = LoadObjectCatalog(AssetsDir() + "/objects/catalog.json");
  BoxScene out;
  for (const ObjectDescriptor& o : catalog.train)
    if (o.name == "box_std_06") {
      SceneObject so;
      so.descriptor = o;
      const TriangleMesh mesh = LoadObjectMesh(o);
      double z_min = 1e9, z_max = -1e9;
      for (const auto& v : mesh.vertices_m) {
        z_min = std::min(z_min, v.z());
        z_max = std::max(z_max, v.z());
      }
      so.p_WO_m = Eigen::Vector3d(0.5, 0.1, -z_min);
      out.top_z_m = z_max - z_min;
      out.scene.objects.push_back(so);
    }
  return out;
}

// Straight down, closing along y_W, TCP at (x, y, z).
Eigen::Isometry3d DownGrasp(double x, double y, double z) {
  return testing::TopDownClosingAlongY(Eigen::Vector3d(x, y, z));
}

TEST(FloatingHand, ModelTcpMatchesTheGripperFile) {
  FloatingHandModelOptions options;
  const FloatingHandModel hand(MjcfDir(), options);
  // gripper_base sits 0.107 m along z of the hand body, the tcp site 0.160 m further.
  EXPECT_NEAR(hand.X_BH().translation().z(), 0.267, 1e-9);
  EXPECT_NEAR(hand.X_BH().translation().head<2>().norm(), 0.0, 1e-9);
  DataPtr d = MakeData(hand.model());
  hand.PlaceHand(*d, DownGrasp(0.4, 0.0, 0.3));
  mj_forward(&hand.model(), d.get());
  EXPECT_LT((hand.X_WH(*d).translation() - Eigen::Vector3d(0.4, 0.0, 0.3)).norm(), 1e-9);
  EXPECT_NEAR(hand.OpeningM(*d), 0.085, 0.003);  // open
}

TEST(FloatingHand, EasyTopGraspLiftsTheBox) {
  const BoxScene box = MakeBoxScene();
  ASSERT_EQ(box.scene.objects.size(), 1u);
  const FloatingTrialResult r =
      RunFloatingGraspTrial(box.scene, 0, DownGrasp(0.5, 0.1, box.top_z_m - 0.025), MjcfDir());
  EXPECT_EQ(r.outcome, FloatingTrialOutcome::kSuccess) << r.message;
  EXPECT_GT(r.target_lift_m, 0.08);
}

TEST(FloatingHand, PregraspInsideTheTableIsACollision) {
  const BoxScene box = MakeBoxScene();
  // Approach straight up from under the table: the pregrasp pose lies inside the table top.
  Eigen::Isometry3d X = DownGrasp(0.3, -0.2, 0.02);
  X.linear().col(2) *= -1.0;
  X.linear().col(0) *= -1.0;
  const FloatingTrialResult r = RunFloatingGraspTrial(box.scene, 0, X, MjcfDir());
  EXPECT_EQ(r.outcome, FloatingTrialOutcome::kCollision) << r.message;
  EXPECT_NE(r.message.find("table_top"), std::string::npos) << r.message;
}

TEST(FloatingHand, ApproachThroughTheTableIsACollision) {
  const BoxScene box = MakeBoxScene();
  // Pregrasp 5 cm above the table, grasp pose 1 cm below the top: the fingers hit the table.
  const FloatingTrialResult r = RunFloatingGraspTrial(box.scene, 0, DownGrasp(0.3, -0.2, 0.0), MjcfDir());
  EXPECT_EQ(r.outcome, FloatingTrialOutcome::kCollision) << r.message;
}

TEST(FloatingHand, ThinAirIsNoGrasp) {
  const BoxScene box = MakeBoxScene();
  const FloatingTrialResult r = RunFloatingGraspTrial(box.scene, 0, DownGrasp(0.3, -0.2, 0.15), MjcfDir());
  EXPECT_EQ(r.outcome, FloatingTrialOutcome::kNoGrasp) << r.message;
  EXPECT_NEAR(r.target_lift_m, 0.0, 0.005);
}

TEST(FloatingHand, RejectsBadInput) {
  const BoxScene box = MakeBoxScene();
  EXPECT_THROW(RunFloatingGraspTrial(box.scene, 1, DownGrasp(0.5, 0.1, 0.1), MjcfDir()), InputError);
  FloatingTrialOptions o;
  o.min_lift_m = 0.5;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(RunFloatingGraspTrial(box.scene, 0, DownGrasp(0.5, 0.1, 0.1), MjcfDir(), o), InputError);
  EXPECT_STREQ(ToString(FloatingTrialOutcome::kSlipped), "slipped");
}

}  // namespace
}  // namespace twinpick::twin
