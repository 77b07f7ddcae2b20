// The shipped object catalog: enough shapes, real sizes and masses, loadable closed meshes,
// reproducible by the generator; descriptor files validated field by field.
#include <cmath>
#include <filesystem>
#include <set>

#include <gtest/gtest.h>

#include "scene_test_support.h"
#include "common/input_error.h"
#include "twin/mesh_build.h"
#include "twin/mesh_io.h"
#include "twin/object_generator.h"

namespace twinpick::twin {
namespace {

using testing::ReadText;
using testing::ShippedCatalog;
using testing::TempDir;
using testing::WriteText;

TEST(ObjectCatalog, HasEnoughUniquelyNamedShapes) {
  const ObjectCatalog& c = ShippedCatalog();
  EXPECT_GE(c.train.size(), 40u);
  EXPECT_GE(c.eval.size(), 14u);
  std::set<std::string> names;
  for (const auto* list : {&c.train, &c.eval})
    for (const auto& d : *list) EXPECT_TRUE(names.insert(d.name).second) << "repeated " << d.name;
  for (const auto& d : c.eval) EXPECT_EQ(d.name.rfind("eval_", 0), 0u) << d.name;
}

TEST(ObjectCatalog, MeshesAreClosedRealSizedAndBaseCentred) {
  const ObjectCatalog& c = ShippedCatalog();
  for (const auto* list : {&c.train, &c.eval}) {
    for (const auto& d : *list) {
      SCOPED_TRACE(d.name);
      EXPECT_GE(d.mass_kg, 0.05);
      EXPECT_LE(d.mass_kg, 1.0);
      EXPECT_GT(d.friction, 0.0);
      EXPECT_EQ(d.upright_axis_O, Eigen::Vector3d::UnitZ());
      const TriangleMesh m = LoadObjectMesh(d);
      EXPECT_TRUE(IsClosedOriented(m));
      EXPECT_GT(MeshVolume(m), 0.0);
      EXPECT_GE(m.faces.size(), 100u);
      EXPECT_LE(m.faces.size(), 2000u);
      // Width 3..10 cm, height 5..25 cm, base on z = 0.
      const Eigen::AlignedBox3d b = MeshBounds(m);
      const double width = std::max(b.sizes().x(), b.sizes().y());
      EXPECT_GE(width, 0.03);
      EXPECT_LE(width, 0.10);
      EXPECT_GE(b.sizes().z(), 0.05);
      EXPECT_LE(b.sizes().z(), 0.25);
      EXPECT_NEAR(b.min().z(), 0.0, 1e-9);
      // Origin at the centre of the base: the base vertices surround it.
      Eigen::Vector2d base_mean = Eigen::Vector2d::Zero();
      int n = 0;
      for (const auto& v : m.vertices_m)
        if (v.z() < 1e-4) base_mean += v.head<2>(), ++n;
      ASSERT_GT(n, 0);
      EXPECT_LT((base_mean / n).norm(), 1e-3);
    }
  }
}

TEST(ObjectCatalog, ShippedAssetsMatchTheGenerator) {
  // Regenerate into a temp folder: every file must equal the shipped one byte for byte.
  TempDir dir;
  int files = 0;
  WriteObjectAssets(dir.str(), [&](const std::string&) { ++files; });
  EXPECT_EQ(files, 8 * (kTrainShapesPerCategory + kEvalShapesPerCategory) + 1);
  const std::string shipped = AssetsDir() + "/objects";
  EXPECT_EQ(ReadText(dir.Path("catalog.json")), ReadText(shipped + "/catalog.json"));
  for (const auto& o : GenerateObjectSet()) {
    EXPECT_EQ(ReadText(dir.Path(o.descriptor.mesh_path)), ReadText(shipped + "/" + o.descriptor.mesh_path))
        << o.descriptor.mesh_path;
  }
}

TEST(ObjectGenerator, SameSeedSameMeshDifferentSeedDifferentMesh) {
  const GeneratedObject a = GenerateObject("bottle", 1, false, 42);
  const GeneratedObject b = GenerateObject("bottle", 1, false, 42);
  const GeneratedObject c = GenerateObject("bottle", 1, false, 43);
  EXPECT_EQ(MeshToObjText(a.mesh, ""), MeshToObjText(b.mesh, ""));
  EXPECT_NE(MeshToObjText(a.mesh, ""), MeshToObjText(c.mesh, ""));
  EXPECT_THROW(GenerateObject("teapot", 1, false, 1), std::invalid_argument);
}

// Descriptor files -------------------------------------------------------------------------

class Descriptor : public ::testing::Test {
 protected:
  void SetUp() override {
    mesh_ = dir_.Path("box.obj");
    WriteText(mesh_, MeshToObjText(ExtrudePolygon({{-20, -20}, {20, -20}, {20, 20}, {-20, 20}}, 0, 80), "mm"));
  }
  // Write a descriptor JSON and return its path.
  std::string Write(const std::string& body) {
    const std::string p = dir_.Path("d.json");
    WriteText(p, body);
    return p;
  }
  // Expect an InputError that names the file and the field.
  void ExpectError(const std::string& body, const std::string& field) {
    const std::string p = Write(body);
    try {
      LoadObjectDescriptor(p);
      FAIL() << "no error for field " << field;
    } catch (const InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find(p), std::string::npos) << what;
      EXPECT_NE(what.find("'" + field + "'"), std::string::npos) << what;
    }
  }
  TempDir dir_;
  std::string mesh_;
};

TEST_F(Descriptor, LoadsRelativeMeshWithScale) {
  const ObjectDescriptor d = LoadObjectDescriptor(
      Write(R"({"name": "my_box", "mesh": "box.obj", "scale": 0.001, "mass_kg": 0.3, "friction": 0.9,
                "upright_axis": [0, 0, 1]})"));
  EXPECT_EQ(d.name, "my_box");
  EXPECT_EQ(d.category, "user");
  EXPECT_EQ(std::filesystem::path(d.mesh_path), std::filesystem::absolute(mesh_).lexically_normal());
  EXPECT_DOUBLE_EQ(d.mass_kg, 0.3);
  EXPECT_DOUBLE_EQ(d.friction, 0.9);
  const TriangleMesh m = LoadObjectMesh(d);
  EXPECT_NEAR(MeshBounds(m).sizes().z(), 0.08, 1e-9);
}

TEST_F(Descriptor, DefaultsFillOptionalFields) {
  const ObjectDescriptor d = LoadObjectDescriptor(Write(R"({"mesh": "box.obj", "mass_kg": 0.3})"));
  EXPECT_EQ(d.name, "d");  // file stem
  EXPECT_DOUBLE_EQ(d.scale, 1.0);
  EXPECT_EQ(d.upright_axis_O, Eigen::Vector3d::UnitZ());
}

TEST_F(Descriptor, CollisionBoxesAreReadInMetres) {
  const ObjectDescriptor d = LoadObjectDescriptor(Write(
      R"({"mesh": "box.obj", "mass_kg": 0.3,
          "collision_boxes": [{"centre_m": [0, 0, 0.04], "half_size_m": [0.02, 0.02, 0.04]},
                              {"centre_m": [0.01, 0, 0.02], "half_size_m": [0.01, 0.02, 0.02]}]})"));
  ASSERT_EQ(d.collision_boxes.size(), 2u);
  EXPECT_EQ(d.collision_boxes[1].centre_O_m, Eigen::Vector3d(0.01, 0, 0.02));
  EXPECT_EQ(d.collision_boxes[0].half_size_m, Eigen::Vector3d(0.02, 0.02, 0.04));
  EXPECT_TRUE(LoadObjectDescriptor(Write(R"({"mesh": "box.obj", "mass_kg": 0.3})")).collision_boxes.empty());
}

TEST_F(Descriptor, CollideAsHullIsOptionalAndBoolean) {
  EXPECT_FALSE(LoadObjectDescriptor(Write(R"({"mesh": "box.obj", "mass_kg": 0.3})")).collide_as_hull);
  EXPECT_TRUE(LoadObjectDescriptor(Write(R"({"mesh": "box.obj", "mass_kg": 0.3, "collide_as_hull": true})")).collide_as_hull);
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.3, "collide_as_hull": 1})", "collide_as_hull");
}

TEST_F(Descriptor, BadFieldsNameFileFieldAndRange) {
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "collision_boxes": []})", "collision_boxes");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "collision_boxes": [{"centre_m": [0, 0, 0]}]})",
              "collision_boxes[0].half_size_m");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2,
                  "collision_boxes": [{"centre_m": [0, 0, 0], "half_size_m": [0.01, 0, 0.01]}]})",
              "collision_boxes[0].half_size_m[1]");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2,
                  "collision_boxes": [{"centre_m": [0, 3, 0], "half_size_m": [0.01, 0.01, 0.01]}]})",
              "collision_boxes[0].centre_m[1]");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 7.5})", "mass_kg");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0})", "mass_kg");
  ExpectError(R"({"mesh": "box.obj"})", "mass_kg");
  ExpectError(R"({"mesh": "missing.stl", "mass_kg": 0.2})", "mesh");
  ExpectError(R"({"mass_kg": 0.2})", "mesh");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "scale": -1})", "scale");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "friction": 3})", "friction");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "upright_axis": [0, 0, 2]})", "upright_axis");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "upright_axis": [0, null, 1]})", "upright_axis[1]");
  ExpectError(R"({"mesh": "box.obj", "mass_kg": 0.2, "name": "bad name!"})", "name");
  // The range appears in the message.
  try {
    LoadObjectDescriptor(Write(R"({"mesh": "box.obj", "mass_kg": 7.5})"));
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("(0, 5]"), std::string::npos) << e.what();
  }
}

TEST_F(Descriptor, MalformedJsonNamesTheFile) {
  const std::string p = Write("{ not json");
  try {
    LoadObjectDescriptor(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(p), std::string::npos);
  }
  EXPECT_THROW(LoadObjectDescriptor(dir_.Path("absent.json")), InputError);
}

TEST(ObjectCatalogFile, BadCatalogIsRejected) {
  TempDir dir;
  const std::string p = dir.Path("catalog.json");
  WriteText(p, R"({"schema": "twinpick.object_catalog", "version": 2, "train": [], "eval": []})");
  EXPECT_THROW(LoadObjectCatalog(p), InputError);
  WriteText(p, R"({"schema": "twinpick.object_catalog", "version": 1, "train": [{"name": "a", "mesh": "x.obj", "mass_kg": 1}], "eval": []})");
  try {
    LoadObjectCatalog(p);
    FAIL();
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("train[0].mesh"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace twinpick::twin
