// Scene JSON: exact round trip, mesh paths relative to the assets folder, and bad files
// rejected with the file, the field and the allowed range.
#include <cmath>
#include <filesystem>
#include <limits>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "scene_test_support.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

using testing::CachedScene;
using testing::ReadText;
using testing::TempDir;
using testing::WriteText;

void ExpectSameScene(const Scene& a, const Scene& b) {
  EXPECT_EQ(a.scenario, b.scenario);
  EXPECT_EQ(a.seed, b.seed);
  EXPECT_EQ(a.pick_area_centre_W_m, b.pick_area_centre_W_m);
  EXPECT_EQ(a.pick_area_side_m, b.pick_area_side_m);
  EXPECT_EQ(a.target_object, b.target_object);
  EXPECT_EQ(a.place_target_W_m, b.place_target_W_m);
  ASSERT_EQ(a.objects.size(), b.objects.size());
  for (size_t i = 0; i < a.objects.size(); ++i) {
    const auto& x = a.objects[i];
    const auto& y = b.objects[i];
    EXPECT_EQ(x.descriptor.name, y.descriptor.name);
    EXPECT_EQ(x.descriptor.category, y.descriptor.category);
    EXPECT_EQ(x.descriptor.mesh_path, y.descriptor.mesh_path);
    EXPECT_EQ(x.descriptor.scale, y.descriptor.scale);
    EXPECT_EQ(x.descriptor.mass_kg, y.descriptor.mass_kg);
    EXPECT_EQ(x.descriptor.friction, y.descriptor.friction);
    EXPECT_EQ(x.descriptor.upright_axis_O, y.descriptor.upright_axis_O);
    ASSERT_EQ(x.descriptor.collision_boxes.size(), y.descriptor.collision_boxes.size());
    for (size_t k = 0; k < x.descriptor.collision_boxes.size(); ++k) {
      EXPECT_EQ(x.descriptor.collision_boxes[k].centre_O_m, y.descriptor.collision_boxes[k].centre_O_m);
      EXPECT_EQ(x.descriptor.collision_boxes[k].half_size_m, y.descriptor.collision_boxes[k].half_size_m);
    }
    EXPECT_EQ(x.descriptor.collide_as_hull, y.descriptor.collide_as_hull);
    EXPECT_EQ(x.p_WO_m, y.p_WO_m);
    EXPECT_EQ(x.R_WO.coeffs(), y.R_WO.coeffs());
  }
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].p_W_m, b.obstacles[i].p_W_m);
    EXPECT_EQ(a.obstacles[i].half_size_m, b.obstacles[i].half_size_m);
  }
}

TEST(SceneJson, RoundTripIsExact) {
  TempDir dir;
  const Scene& s = CachedScene(3, 7);
  SaveSceneJson(s, dir.Path("scene.json"));
  const Scene back = LoadSceneJson(dir.Path("scene.json"));
  ExpectSameScene(s, back);
  // Saving the loaded scene writes the same bytes.
  SaveSceneJson(back, dir.Path("again.json"));
  EXPECT_EQ(ReadText(dir.Path("scene.json")), ReadText(dir.Path("again.json")));
  // No temporary file is left behind.
  int files = 0;
  for (const auto& e : std::filesystem::directory_iterator(dir.str())) files += e.is_regular_file();
  EXPECT_EQ(files, 2);
}

TEST(SceneJson, CollisionBoxesRoundTrip) {
  TempDir dir;
  Scene s = CachedScene(1, 7);
  CollisionBox b;
  b.centre_O_m = Eigen::Vector3d(0.0125, -0.003, 0.02);
  b.half_size_m = Eigen::Vector3d(0.01, 0.015, 0.02);
  s.objects[0].descriptor.collision_boxes = {b, b};
  s.objects[0].descriptor.collide_as_hull = true;  // (no pieces with boxes anyway; the flag round-trips)
  s.objects[0].descriptor.collision_boxes[1].centre_O_m.x() = -0.0125;
  SaveSceneJson(s, dir.Path("scene.json"));
  const Scene back = LoadSceneJson(dir.Path("scene.json"));
  ASSERT_EQ(back.objects[0].descriptor.collision_boxes.size(), 2u);
  ExpectSameScene(s, back);
  // Objects without boxes write no field.
  const nlohmann::json j = nlohmann::json::parse(ReadText(dir.Path("scene.json")));
  EXPECT_TRUE(j["objects"][0].contains("collision_boxes"));
  EXPECT_FALSE(j["objects"][1].contains("collision_boxes"));
}

TEST(SceneJson, MeshPathsAreRelativeToAssetsInsideAndAbsoluteOutside) {
  TempDir dir;
  Scene s = CachedScene(1, 7);
  // Move one object's mesh outside the assets folder.
  const std::string outside = dir.Path("outside.obj");
  std::filesystem::copy_file(s.objects[0].descriptor.mesh_path, outside);
  s.objects[0].descriptor.mesh_path = std::filesystem::absolute(outside).lexically_normal().string();
  SaveSceneJson(s, dir.Path("scene.json"));
  const nlohmann::json j = nlohmann::json::parse(ReadText(dir.Path("scene.json")));
  EXPECT_EQ(j["schema"], "twinpick.scene");
  EXPECT_EQ(j["version"], 1);
  EXPECT_EQ(j["objects"][0]["mesh"], s.objects[0].descriptor.mesh_path);
  if (s.objects.size() > 1) {
    EXPECT_EQ(j["objects"][1]["mesh"].get<std::string>().rfind("objects/eval/", 0), 0u);
  }
  ExpectSameScene(s, LoadSceneJson(dir.Path("scene.json")));
}

class BadSceneJson : public ::testing::Test {
 protected:
  void SetUp() override {
    SaveSceneJson(CachedScene(1, 7), dir_.Path("good.json"));
    good_ = nlohmann::json::parse(ReadText(dir_.Path("good.json")));
  }
  // Save j, expect LoadSceneJson to name the file, the field and (when given) a range text.
  void ExpectError(const nlohmann::json& j, const std::string& field, const std::string& range = "") {
    const std::string p = dir_.Path("bad.json");
    WriteText(p, j.dump(2));
    try {
      LoadSceneJson(p);
      FAIL() << "no error for " << field;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p), std::string::npos) << what;
      EXPECT_NE(what.find("'" + field + "'"), std::string::npos) << what;
      if (!range.empty()) {
        EXPECT_NE(what.find(range), std::string::npos) << what;
      }
    }
  }
  TempDir dir_;
  nlohmann::json good_;
};

TEST_F(BadSceneJson, UnknownVersionOrSchema) {
  nlohmann::json j = good_;
  j["version"] = 2;
  ExpectError(j, "version", "allowed: 1");
  j = good_;
  j["schema"] = "other";
  ExpectError(j, "schema");
}

TEST_F(BadSceneJson, MissingMeshFileOrField) {
  nlohmann::json j = good_;
  j["objects"][0]["mesh"] = "objects/eval/no_such_mesh.obj";
  ExpectError(j, "objects[0].mesh", "not found");
  j = good_;
  j["objects"][0].erase("mesh");
  ExpectError(j, "objects[0].mesh", "missing");
  j = good_;
  j.erase("place_target_W_m");
  ExpectError(j, "place_target_W_m", "missing");
}

TEST_F(BadSceneJson, NaNPose) {
  // SaveSceneJson writes NaN as null; loading names the component.
  Scene s = CachedScene(1, 7);
  s.objects[0].p_WO_m.y() = std::numeric_limits<double>::quiet_NaN();
  SaveSceneJson(s, dir_.Path("nan.json"));
  try {
    LoadSceneJson(dir_.Path("nan.json"));
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("'objects[0].p_WO_m[1]'"), std::string::npos) << e.what();
  }
  nlohmann::json j = good_;
  j["objects"][0]["quat_WO_wxyz"][2] = nullptr;
  ExpectError(j, "objects[0].quat_WO_wxyz[2]", "finite");
}

TEST_F(BadSceneJson, OutOfRangeValues) {
  nlohmann::json j = good_;
  j["objects"][0]["mass_kg"] = 12.0;
  ExpectError(j, "objects[0].mass_kg", "(0, 5]");
  j = good_;
  j["objects"][0]["friction"] = -0.1;
  ExpectError(j, "objects[0].friction", "(0, 2]");
  j = good_;
  j["objects"][0]["quat_WO_wxyz"] = {1.0, 1.0, 0.0, 0.0};
  ExpectError(j, "objects[0].quat_WO_wxyz", "unit");
  j = good_;
  j["objects"][0]["p_WO_m"][0] = 5.0;
  ExpectError(j, "objects[0].p_WO_m[0]", "range");
  j = good_;
  j["scenario"] = 4;
  ExpectError(j, "scenario", "[1, 3]");
  j = good_;
  j["target_object"] = static_cast<int>(good_["objects"].size());
  ExpectError(j, "target_object");
  j = good_;
  j["pick_area"]["side_m"] = 0.0;
  ExpectError(j, "pick_area.side_m", "(0, 1]");
}

TEST(SceneJsonFile, MissingOrMalformedFile) {
  TempDir dir;
  EXPECT_THROW(LoadSceneJson(dir.Path("none.json")), InputError);
  WriteText(dir.Path("broken.json"), "{\"schema\": ");
  EXPECT_THROW(LoadSceneJson(dir.Path("broken.json")), InputError);
}

}  // namespace
}  // namespace twinpick::twin
