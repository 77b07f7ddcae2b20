// The wide procedural object set (issue 12): 14 families, split by shape parameter, closed real
// meshes, shipped files equal to the generator's output; and the `--objects` argument (catalog
// file or mesh folder) with its errors.
#include <cmath>
#include <filesystem>
#include <map>
#include <set>

#include <gtest/gtest.h>

#include "scene_test_support.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/mesh_build.h"
#include "twin/mesh_io.h"
#include "twin/object_catalog.h"
#include "twin/wide_object_set.h"

namespace twinpick::twin {
namespace {

using testing::ReadText;
using testing::TempDir;
using testing::WriteText;

TEST(WideObjectSet, FamiliesSplitByPrimaryParameter) {
  const std::vector<GeneratedObject> set = GenerateWideObjectSet();
  ASSERT_EQ(set.size(), WideFamilies().size() * (kWideTrainPerFamily + kWideEvalPerFamily));
  EXPECT_EQ(WideFamilies().size(), 14u);
  std::map<std::string, int> per_family;
  std::set<std::string> names;
  for (size_t f = 0; f < WideFamilies().size(); ++f) {
    for (bool eval : {false, true}) {
      for (int i = 1; i <= 3; ++i) {
        double u = -1.0;
        const std::string& family = WideFamilies()[f].category;
        GenerateWideObject(family, i, eval, 1000 * f + 10 * i + eval, &u);
        // Held-out shapes come from the middle band of the primary parameter, training ones never.
        const bool in_band = u >= kWideHeldOutLow && u < kWideHeldOutHigh;
        EXPECT_EQ(in_band, eval) << family << " u " << u;
      }
    }
  }
  for (const GeneratedObject& o : set) {
    SCOPED_TRACE(o.descriptor.name);
    ++per_family[o.descriptor.category];
    EXPECT_TRUE(names.insert(o.descriptor.name).second);
    EXPECT_TRUE(IsClosedOriented(o.mesh));
    EXPECT_GT(MeshVolume(o.mesh), 0.0);
    // Real sizes: 1.5-30 cm, base on z = 0, a horizontal side or the height within the stroke.
    EXPECT_GE(o.size_m.minCoeff(), 0.015);
    EXPECT_LE(o.size_m.maxCoeff(), 0.30);
    EXPECT_NEAR(MeshBounds(o.mesh).min().z(), 0.0, 1e-6);
    EXPECT_GE(o.descriptor.mass_kg, 0.03);
    EXPECT_LE(o.descriptor.mass_kg, 1.5);
  }
  for (const auto& [family, n] : per_family) EXPECT_EQ(n, kWideTrainPerFamily + kWideEvalPerFamily) << family;
  EXPECT_THROW(GenerateWideObject("teapot", 1, false, 1), std::invalid_argument);
}

TEST(WideObjectSet, LAndTPartsAreTheirCollisionBoxes) {
  int parts = 0;
  for (const GeneratedObject& o : GenerateWideObjectSet()) {
    SCOPED_TRACE(o.descriptor.name);
    const auto& boxes = o.descriptor.collision_boxes;
    const bool part = o.descriptor.category == "lpart" || o.descriptor.category == "tpart";
    // Only the non-convex plates stand in boxes for their hull.
    if (!part) {
      EXPECT_TRUE(boxes.empty());
      continue;
    }
    ++parts;
    ASSERT_EQ(boxes.size(), 2u);
    // Two boxes that fill the mesh: inside its bounds, their volumes add up to the mesh's.
    const Eigen::AlignedBox3d bounds = MeshBounds(o.mesh);
    double volume_m3 = 0.0;
    for (const CollisionBox& b : boxes) {
      EXPECT_TRUE(bounds.contains(b.centre_O_m - b.half_size_m + Eigen::Vector3d::Constant(1e-6)));
      EXPECT_TRUE(bounds.contains(b.centre_O_m + b.half_size_m - Eigen::Vector3d::Constant(1e-6)));
      volume_m3 += 8.0 * b.half_size_m.prod();
    }
    EXPECT_NEAR(volume_m3, MeshVolume(o.mesh), 1e-3 * MeshVolume(o.mesh));
    // They touch along a face and do not overlap.
    const Eigen::AlignedBox3d a(boxes[0].centre_O_m - boxes[0].half_size_m, boxes[0].centre_O_m + boxes[0].half_size_m);
    const Eigen::AlignedBox3d c(boxes[1].centre_O_m - boxes[1].half_size_m, boxes[1].centre_O_m + boxes[1].half_size_m);
    EXPECT_LT(a.intersection(c).volume(), 1e-9);
  }
  EXPECT_EQ(parts, 2 * (kWideTrainPerFamily + kWideEvalPerFamily));
}

TEST(WideObjectSet, ShippedAssetsMatchTheGenerator) {
  TempDir dir;
  WriteWideObjectAssets(dir.str());
  const std::string shipped = AssetsDir() + "/objects/wide";
  EXPECT_EQ(ReadText(dir.Path("catalog.json")), ReadText(shipped + "/catalog.json"));
  for (const auto& o : GenerateWideObjectSet())
    EXPECT_EQ(ReadText(dir.Path(o.descriptor.mesh_path)), ReadText(shipped + "/" + o.descriptor.mesh_path))
        << o.descriptor.mesh_path;
  const ObjectCatalog c = LoadObjectsArgument(shipped + "/catalog.json");
  EXPECT_EQ(c.train.size(), 224u);
  EXPECT_EQ(c.eval.size(), 56u);
}

TEST(ObjectsArgument, EmptyIsTheShippedCatalogAndAFolderOfMeshesWorks) {
  EXPECT_EQ(LoadObjectsArgument("").train.size(), LoadObjectCatalog(AssetsDir() + "/objects/catalog.json").train.size());
  TempDir dir;
  const TriangleMesh box = ExtrudePolygon({{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}}, 0, 0.08);
  WriteText(dir.Path("block.obj"), MeshToObjText(box, "m"));
  WriteText(dir.Path("block.json"), R"({"mass_kg": 0.3, "friction": 0.5})");
  WriteText(dir.Path("can.obj"), MeshToObjText(box, "m"));
  WriteText(dir.Path("can.json"), R"({"mass_kg": 0.2, "category": "can"})");
  WriteText(dir.Path("notes.txt"), "ignored");
  const ObjectCatalog c = LoadObjectsArgument(dir.str());
  ASSERT_EQ(c.train.size(), 2u);
  ASSERT_EQ(c.eval.size(), 2u);
  EXPECT_EQ(c.train[0].name, "block");
  EXPECT_DOUBLE_EQ(c.train[0].mass_kg, 0.3);
  EXPECT_DOUBLE_EQ(c.train[0].friction, 0.5);
  EXPECT_EQ(c.train[1].category, "can");
  EXPECT_EQ(LoadObjectMesh(c.eval[1]).faces.size(), box.faces.size());
}

// The error names the file (or argument) and the field.
void ExpectObjectsError(const std::string& path, const std::string& what_part, const std::string& field) {
  try {
    LoadObjectsArgument(path);
    FAIL() << "accepted " << path;
  } catch (const InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(what_part), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(ObjectsArgument, BadFoldersAndFilesAreNamed) {
  ExpectObjectsError("/nonexistent/objects", "/nonexistent/objects", "--objects");
  TempDir empty;
  ExpectObjectsError(empty.str(), empty.str(), "no .obj");
  TempDir no_mass;
  const TriangleMesh box = ExtrudePolygon({{-0.02, -0.02}, {0.02, -0.02}, {0.02, 0.02}, {-0.02, 0.02}}, 0, 0.08);
  WriteText(no_mass.Path("thing.stl.obj"), MeshToObjText(box, "m"));
  ExpectObjectsError(no_mass.str(), "thing.stl.json", "mass_kg");
  TempDir heavy;
  WriteText(heavy.Path("rock.obj"), MeshToObjText(box, "m"));
  WriteText(heavy.Path("rock.json"), R"({"mass_kg": 9.0})");
  ExpectObjectsError(heavy.str(), "rock.json", "mass_kg");
}

}  // namespace
}  // namespace twinpick::twin
