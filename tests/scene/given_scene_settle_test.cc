// A scene given as JSON is settled before planning: a generated (already resting) scene keeps its
// poses to well under a millimetre, an object given in the air or on its edge is an input error
// naming it, and nothing is changed when the scene is refused.
#include <gtest/gtest.h>

#include "scene_test_support.h"
#include "twin/given_scene_settle.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

using testing::CachedScene;

TEST(SettleGivenScene, ARestingGeneratedSceneKeepsItsPosesBitForBit) {
  Scene scene = CachedScene(1, 7);
  const GivenSceneSettleReport r = SettleGivenScene(&scene, MjcfDir(), "scene.json");
  ASSERT_EQ(r.shift_m.size(), scene.objects.size());
  EXPECT_TRUE(r.kept_as_given);
  for (size_t i = 0; i < r.shift_m.size(); ++i) {
    EXPECT_LT(r.shift_m[i], 0.001) << "object " << i;
    EXPECT_EQ(scene.objects[i].p_WO_m, CachedScene(1, 7).objects[i].p_WO_m) << "object " << i;
  }
}

TEST(SettleGivenScene, AnObjectInTheAirCannotStandAsGiven) {
  Scene scene = CachedScene(1, 7);
  scene.objects[0].p_WO_m.z() += 0.10;  // 10 cm above where it rests
  const Scene before = scene;
  try {
    SettleGivenScene(&scene, MjcfDir(), "my_scene.json");
    FAIL() << "expected an InputError";
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("my_scene.json"), std::string::npos) << what;
    EXPECT_NE(what.find("objects[0]"), std::string::npos) << what;
    EXPECT_NE(what.find("cannot stand as given"), std::string::npos) << what;
  }
  EXPECT_EQ(scene.objects[0].p_WO_m, before.objects[0].p_WO_m);  // refused: unchanged
}

TEST(SettleGivenScene, AnObjectGivenAFewMillimetresHighSettlesOntoTheTable) {
  Scene scene = CachedScene(1, 7);
  const Eigen::Vector3d rest = scene.objects[0].p_WO_m;
  scene.objects[0].p_WO_m.z() += 0.004;
  const GivenSceneSettleReport r = SettleGivenScene(&scene, MjcfDir(), "scene.json");
  EXPECT_FALSE(r.kept_as_given);
  EXPECT_NEAR(r.shift_m[0], 0.004, 0.002);
  EXPECT_LT((scene.objects[0].p_WO_m - rest).norm(), 0.002);  // the rest pose replaced the given one
}

}  // namespace
}  // namespace twinpick::twin
