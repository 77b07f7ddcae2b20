// GenerateScene: deterministic from (scenario, seed), objects settled inside the square on the
// table without interpenetration, the scenario layout, the target and the place spot.
#include <cstring>

#include <gtest/gtest.h>

#include "scene_check.h"
#include "scene_test_support.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

using testing::CachedScene;
using testing::ShippedCatalog;

// Bit-for-bit equality of two doubles (also tells -0.0 from 0.0).
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

bool SamePoses(const Scene& a, const Scene& b) {
  if (a.objects.size() != b.objects.size()) return false;
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const auto& x = a.objects[i];
    const auto& y = b.objects[i];
    if (x.descriptor.name != y.descriptor.name) return false;
    for (int k = 0; k < 3; ++k)
      if (!SameBits(x.p_WO_m[k], y.p_WO_m[k])) return false;
    for (int k = 0; k < 4; ++k)
      if (!SameBits(x.R_WO.coeffs()[k], y.R_WO.coeffs()[k])) return false;
  }
  return a.target_object == b.target_object;
}

TEST(GenerateScene, SameSeedGivesBitIdenticalScene) {
  const Scene& a = CachedScene(1, 7);
  const Scene b = GenerateScene(1, 7, ShippedCatalog(), MjcfDir());
  EXPECT_TRUE(SamePoses(a, b));
}

TEST(GenerateScene, DifferentSeedsDiffer) {
  EXPECT_FALSE(SamePoses(CachedScene(1, 7), CachedScene(1, 8)));
  EXPECT_FALSE(SamePoses(CachedScene(1, 7), CachedScene(3, 7)));
}

TEST(GenerateScene, ObjectsRestInsideTheSquareWithoutInterpenetration) {
  for (const auto& [scenario, seed] : {std::pair<int, int>{1, 7}, {1, 8}, {2, 3}, {3, 7}}) {
    SCOPED_TRACE("scenario " + std::to_string(scenario) + " seed " + std::to_string(seed));
    const Scene& s = CachedScene(scenario, seed);
    EXPECT_GE(s.objects.size(), 1u);
    EXPECT_LE(s.objects.size(), 5u);
    testing::ExpectSceneAtRest(s);
  }
}

TEST(GenerateScene, ScenarioLayout) {
  const Scene& s1 = CachedScene(1, 7);
  const Scene& s2 = CachedScene(2, 3);
  const Scene& s3 = CachedScene(3, 7);
  EXPECT_EQ(s1.pick_area_centre_W_m, Eigen::Vector2d(0.50, 0.15));
  EXPECT_EQ(s2.pick_area_centre_W_m, Eigen::Vector2d(0.64, 0.24));
  EXPECT_EQ(s3.pick_area_centre_W_m, Eigen::Vector2d(0.50, 0.15));
  EXPECT_DOUBLE_EQ(s1.pick_area_side_m, 0.30);
  // Scenario 2 is farther from the base; its far corner is 0.88 m from the base axis (object
  // centres stay >= 1.5 cm inside the square: <= 0.86 m, the Panda's reach to the flange).
  EXPECT_GT(s2.pick_area_centre_W_m.norm(), s1.pick_area_centre_W_m.norm() + 0.1);
  EXPECT_LT((s2.pick_area_centre_W_m + Eigen::Vector2d(0.15, 0.15)).norm(), 0.89);
  EXPECT_TRUE(s1.obstacles.empty());
  EXPECT_TRUE(s2.obstacles.empty());
  // Scenario 3: two boxes on the table either side of the rack, clear of its 14 cm top.
  ASSERT_EQ(s3.obstacles.size(), 2u);
  for (const Obstacle& b : s3.obstacles) {
    const double dx = std::abs(b.p_W_m.x() - 0.40);
    EXPECT_GE(dx, 0.12);
    EXPECT_LE(dx, 0.15);
    EXPECT_GT(dx - b.half_size_m.x(), 0.07);  // inner face beyond the rack top's edge
    EXPECT_NEAR(b.p_W_m.y(), -0.40, 1e-12);
    EXPECT_NEAR(b.p_W_m.z() - b.half_size_m.z(), 0.0, 1e-12);  // stands on the table
    EXPECT_GE(2 * b.half_size_m.z(), 0.15);
    EXPECT_LE(2 * b.half_size_m.z(), 0.20);
  }
  EXPECT_LT(s3.obstacles[0].p_W_m.x(), 0.40);
  EXPECT_GT(s3.obstacles[1].p_W_m.x(), 0.40);
}

TEST(GenerateScene, TargetIsHighestCentroidAndPlaceSpotIsTheRack) {
  for (const auto& [scenario, seed] : {std::pair<int, int>{1, 7}, {1, 8}, {3, 7}}) {
    const Scene& s = CachedScene(scenario, seed);
    const ModelPtr m = LoadSceneModel(s, MjcfDir());
    const CellIndex idx = CellIndex::Resolve(*m);
    DataPtr d = MakeData(*m);
    mj_forward(m.get(), d.get());
    for (size_t i = 0; i < s.objects.size(); ++i)
      EXPECT_LE(d->xipos[3 * idx.object_bodies[i] + 2], d->xipos[3 * idx.object_bodies[s.target_object] + 2]);
    const Eigen::Vector3d site(d->site_xpos + 3 * idx.rack_place_site);
    EXPECT_NEAR((s.place_target_W_m - site).norm(), 0.0, 1e-12);
    EXPECT_NEAR((s.place_target_W_m - Eigen::Vector3d(0.40, -0.40, 0.06)).norm(), 0.0, 1e-9);
  }
}

TEST(GenerateScene, ObjectCountFollowsOptionsAndSet) {
  SceneOptions o;
  o.min_objects = o.max_objects = 5;
  o.object_set = "train";
  const Scene s = GenerateScene(1, 11, ShippedCatalog(), MjcfDir(), o);
  ASSERT_EQ(s.objects.size(), 5u);
  for (const auto& obj : s.objects) EXPECT_NE(obj.descriptor.name.rfind("eval_", 0), 0u);
  testing::ExpectSceneAtRest(s);
  for (const auto& obj : CachedScene(1, 7).objects) EXPECT_EQ(obj.descriptor.name.rfind("eval_", 0), 0u);
}

TEST(GenerateScene, BadScenarioOrOptionsAreInputErrors) {
  EXPECT_THROW(GenerateScene(0, 1, ShippedCatalog(), MjcfDir()), InputError);
  EXPECT_THROW(GenerateScene(4, 1, ShippedCatalog(), MjcfDir()), InputError);
  SceneOptions o;
  o.max_objects = 6;
  EXPECT_THROW(GenerateScene(1, 1, ShippedCatalog(), MjcfDir(), o), InputError);
  o = SceneOptions{};
  o.object_set = "test";
  EXPECT_THROW(GenerateScene(1, 1, ShippedCatalog(), MjcfDir(), o), InputError);
}

TEST(SceneMjcf, NamesBodiesMeshesAndObstacles) {
  const Scene& s = CachedScene(3, 7);
  const std::string xml = SceneToMjcf(s);
  for (size_t i = 0; i < s.objects.size(); ++i) {
    const std::string b = "obj_" + std::to_string(i);
    EXPECT_NE(xml.find("<body name=\"" + b + "\""), std::string::npos);
    EXPECT_NE(xml.find("<mesh name=\"" + b + "_mesh\" vertex=\""), std::string::npos);
  }
  EXPECT_NE(xml.find("<body name=\"obstacle_1\""), std::string::npos);
  EXPECT_NE(xml.find("<freejoint"), std::string::npos);
  // Masses and frictions come from the descriptors.
  const ModelPtr m = LoadSceneModel(s, MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  for (size_t i = 0; i < s.objects.size(); ++i) {
    EXPECT_NEAR(m->body_mass[idx.object_bodies[i]], s.objects[i].descriptor.mass_kg, 1e-9);
    EXPECT_DOUBLE_EQ(m->geom_friction[3 * m->body_geomadr[idx.object_bodies[i]]], s.objects[i].descriptor.friction);
  }
}

}  // namespace
}  // namespace twinpick::twin
