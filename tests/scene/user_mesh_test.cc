// Meshes from outside the catalog join a scene through a descriptor: a PLY and an STL written
// here, and a scanned YCB object when the shared data is present.
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>

#include "scene_check.h"
#include "scene_test_support.h"
#include "twin/mesh_build.h"

namespace twinpick::twin {
namespace {

using testing::TempDir;
using testing::WriteText;

// A 12-sided prism, radius 30 mm, height 90 mm, in millimetres (ASCII PLY).
std::string PrismPly() {
  const TriangleMesh m = RevolveProfile({{0, 0}, {30, 0}, {30, 90}, {0, 90}}, 12);
  std::ostringstream s;
  s << "ply\nformat ascii 1.0\nelement vertex " << m.vertices_m.size()
    << "\nproperty float x\nproperty float y\nproperty float z\nelement face " << m.faces.size()
    << "\nproperty list uchar int vertex_indices\nend_header\n";
  for (const auto& v : m.vertices_m) s << v.x() << " " << v.y() << " " << v.z() << "\n";
  for (const auto& f : m.faces) s << "3 " << f[0] << " " << f[1] << " " << f[2] << "\n";
  return s.str();
}

// A box 40 x 50 x 70 mm lying with its long side along +X (upright axis = +X), binary STL, metres.
void WriteBoxStl(const std::string& path) {
  const TriangleMesh box = ExtrudePolygon({{0, -0.025}, {0.07, -0.025}, {0.07, 0.025}, {0, 0.025}}, -0.02, 0.02);
  std::ofstream out(path, std::ios::binary);
  char header[80] = "twinpick test box";
  out.write(header, 80);
  const std::uint32_t n = static_cast<std::uint32_t>(box.faces.size());
  out.write(reinterpret_cast<const char*>(&n), 4);
  for (const auto& f : box.faces) {
    float data[12] = {0, 0, 0};
    for (int k = 0; k < 3; ++k)
      for (int c = 0; c < 3; ++c) data[3 + 3 * k + c] = static_cast<float>(box.vertices_m[f[k]][c]);
    out.write(reinterpret_cast<const char*>(data), sizeof(data));
    const std::uint16_t attr = 0;
    out.write(reinterpret_cast<const char*>(&attr), 2);
  }
}

// A one-object scene from a descriptor; returns the settled scene after checking it at rest.
Scene SceneWith(const ObjectDescriptor& d, std::uint64_t seed) {
  ObjectCatalog catalog;
  catalog.eval.push_back(d);
  SceneOptions o;
  o.min_objects = o.max_objects = 1;
  const Scene s = GenerateScene(1, seed, catalog, MjcfDir(), o);
  EXPECT_EQ(s.objects.size(), 1u);
  testing::ExpectSceneAtRest(s);
  return s;
}

// Cosine between the object's upright axis in the world and world +Z.
double Uprightness(const SceneObject& o) { return (o.R_WO * o.descriptor.upright_axis_O).normalized().z(); }

TEST(UserMesh, PlyInMillimetresJoinsAScene) {
  TempDir dir;
  WriteText(dir.Path("prism.ply"), PrismPly());
  WriteText(dir.Path("prism.json"), R"({"name": "prism", "mesh": "prism.ply", "scale": 0.001, "mass_kg": 0.25})");
  const ObjectDescriptor d = LoadObjectDescriptor(dir.Path("prism.json"));
  const TriangleMesh m = LoadObjectMesh(d);
  EXPECT_TRUE(IsClosedOriented(m));
  EXPECT_NEAR(MeshBounds(m).sizes().z(), 0.09, 1e-6);
  const Scene s = SceneWith(d, 5);
  EXPECT_GT(Uprightness(s.objects[0]), std::cos(5.0 * M_PI / 180.0));
}

TEST(UserMesh, StlWithSidewaysUprightAxisStandsUp) {
  TempDir dir;
  WriteBoxStl(dir.Path("box.stl"));
  WriteText(dir.Path("box.json"), R"({"name": "side_box", "mesh": "box.stl", "mass_kg": 0.2, "upright_axis": [1, 0, 0]})");
  const ObjectDescriptor d = LoadObjectDescriptor(dir.Path("box.json"));
  EXPECT_EQ(LoadObjectMesh(d).vertices_m.size(), 8u + 2u);  // corners + cap centres, joined
  const Scene s = SceneWith(d, 9);
  EXPECT_GT(Uprightness(s.objects[0]), std::cos(5.0 * M_PI / 180.0));
  // Standing on its 40 x 50 mm end: the top is 70 mm up.
  const Eigen::Vector3d top = s.objects[0].R_WO * Eigen::Vector3d(0.07, 0, 0) + s.objects[0].p_WO_m;
  EXPECT_NEAR(top.z(), 0.07, 0.002);
}

TEST(UserMesh, YcbScanJoinsASceneAndSettlesUpright) {
  const std::string ycb = std::string(TWINPICK_SOURCE_DIR) + "/../shared/objects/ycb/005_tomato_soup_can.stl";
  if (!std::filesystem::exists(ycb)) GTEST_SKIP() << "YCB meshes not present at " << ycb;
  TempDir dir;
  WriteText(dir.Path("soup.json"), "{\"name\": \"ycb_soup_can\", \"category\": \"can\", \"mesh\": \"" +
                                       std::filesystem::absolute(ycb).lexically_normal().string() +
                                       "\", \"mass_kg\": 0.349, \"friction\": 0.6}");
  const ObjectDescriptor d = LoadObjectDescriptor(dir.Path("soup.json"));
  const Scene s = SceneWith(d, 3);
  EXPECT_GT(Uprightness(s.objects[0]), std::cos(5.0 * M_PI / 180.0));
}

}  // namespace
}  // namespace twinpick::twin
