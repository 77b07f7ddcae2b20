// Mesh primitives are closed and outward-facing with the right volume; OBJ text reads back.
#include <cmath>

#include <gtest/gtest.h>

#include "scene_test_support.h"
#include "common/input_error.h"
#include "twin/mesh_build.h"
#include "twin/mesh_io.h"

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

TEST(MeshBuild, RevolvedCylinderIsClosedWithPolygonVolume) {
  const double r = 0.03, h = 0.1;
  const int n = 24;
  const TriangleMesh m = RevolveProfile({{0, 0}, {r, 0}, {r, h}, {0, h}}, n);
  EXPECT_TRUE(IsClosedOriented(m));
  // Volume of the inscribed n-gon prism.
  const double expected = 0.5 * n * r * r * std::sin(2 * kPi / n) * h;
  EXPECT_NEAR(MeshVolume(m), expected, 1e-12);
  EXPECT_EQ(m.faces.size(), static_cast<size_t>(4 * n));
}

TEST(MeshBuild, OpenVesselProfileEnclosesOnlyTheWall) {
  // Cup: outer radius 3 cm, inner 2.5 cm, height 8 cm, floor 5 mm.
  const int n = 64;
  const TriangleMesh m = RevolveProfile({{0, 0}, {0.03, 0}, {0.03, 0.08}, {0.025, 0.08}, {0.025, 0.005}, {0, 0.005}}, n);
  EXPECT_TRUE(IsClosedOriented(m));
  const double k = 0.5 * n * std::sin(2 * kPi / n);  // n-gon area factor (area = k r^2)
  const double expected = k * (0.03 * 0.03 * 0.08 - 0.025 * 0.025 * 0.075);
  EXPECT_NEAR(MeshVolume(m), expected, 1e-12);
}

TEST(MeshBuild, ExtrudedSquareHasBoxVolume) {
  const TriangleMesh m = ExtrudePolygon({{-0.02, -0.01}, {0.02, -0.01}, {0.02, 0.01}, {-0.02, 0.01}}, 0.0, 0.05, 3);
  EXPECT_TRUE(IsClosedOriented(m));
  EXPECT_NEAR(MeshVolume(m), 0.04 * 0.02 * 0.05, 1e-15);
  const Eigen::AlignedBox3d b = MeshBounds(m);
  EXPECT_NEAR(b.min().z(), 0.0, 1e-15);
  EXPECT_NEAR(b.max().z(), 0.05, 1e-15);
}

TEST(MeshBuild, TubeIsClosedAndPositive) {
  std::vector<Eigen::Vector3d> path;
  for (int k = 0; k <= 8; ++k) path.emplace_back(0.02 * std::cos(kPi * k / 8), 0, 0.02 * std::sin(kPi * k / 8));
  const TriangleMesh m = SweepTubeXZ(path, 0.004, 10);
  EXPECT_TRUE(IsClosedOriented(m));
  // Roughly a half torus: pi * R * pi r^2 (polygonal cross-section and chords make it smaller).
  const double torus_half = kPi * 0.02 * kPi * 0.004 * 0.004;
  EXPECT_GT(MeshVolume(m), 0.8 * torus_half);
  EXPECT_LT(MeshVolume(m), 1.05 * torus_half);
}

TEST(MeshBuild, ClosedCheckRejectsAHole) {
  TriangleMesh m = RevolveProfile({{0, 0}, {0.03, 0}, {0.03, 0.1}, {0, 0.1}}, 12);
  m.faces.pop_back();
  EXPECT_FALSE(IsClosedOriented(m));
  TriangleMesh flipped = RevolveProfile({{0, 0}, {0.03, 0}, {0.03, 0.1}, {0, 0.1}}, 12);
  std::swap(flipped.faces[0][1], flipped.faces[0][2]);
  EXPECT_FALSE(IsClosedOriented(flipped));
}

TEST(MeshBuild, WeldMergesDuplicatesAndDropsDegenerateFaces) {
  TriangleMesh m;
  m.vertices_m = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {1, 0, 0}, {0, 0, 0}};
  m.faces = {{0, 1, 2}, {4, 3, 2}, {0, 4, 1}};
  WeldIdenticalVertices(m);
  EXPECT_EQ(m.vertices_m.size(), 3u);
  ASSERT_EQ(m.faces.size(), 2u);
  EXPECT_EQ(m.faces[1], Eigen::Vector3i(0, 1, 2));
}

TEST(MeshIo, ObjTextReadsBackThroughAssimp) {
  testing::TempDir dir;
  const TriangleMesh m = RevolveProfile({{0, 0}, {0.03, 0}, {0.03, 0.1}, {0, 0.1}}, 16);
  const std::string path = dir.Path("cyl.obj");
  testing::WriteText(path, MeshToObjText(m, "test"));
  const TriangleMesh back = ReadMeshFile(path, 2.0);
  EXPECT_EQ(back.vertices_m.size(), m.vertices_m.size());
  EXPECT_EQ(back.faces.size(), m.faces.size());
  EXPECT_TRUE(IsClosedOriented(back));
  // Scale 2 -> volume x 8 (assimp stores floats: relative error ~1e-5).
  EXPECT_NEAR(MeshVolume(back), 8.0 * MeshVolume(m), 1e-4 * 8.0 * MeshVolume(m));
}

TEST(MeshIo, MissingOrBrokenFilesNameTheFile) {
  testing::TempDir dir;
  try {
    ReadMeshFile(dir.Path("nope.stl"));
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("nope.stl"), std::string::npos) << e.what();
  }
  const std::string garbage = dir.Path("garbage.ply");
  testing::WriteText(garbage, "this is not a mesh\n");
  try {
    ReadMeshFile(garbage);
    FAIL() << "no error";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("garbage.ply"), std::string::npos) << e.what();
  }
  const std::string empty = dir.Path("empty.obj");
  testing::WriteText(empty, "# nothing\nv 0 0 0\n");
  EXPECT_THROW(ReadMeshFile(empty), InputError);
}

}  // namespace
}  // namespace twinpick::twin
