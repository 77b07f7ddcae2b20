// Hollow objects meet the gripper as convex pieces (twin/hollow_pieces.h): the wide set's mugs, cups,
// bowls and rings are pieced and its solid families are not; each piece lies on the solid; the
// floating hand pinches a mug's wall with one pad inside it, which its convex hull forbids; the
// pieces meet the gripper alone, the hull the rest of the world.
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <map>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/grasp_simulation.h"
#include "twin/hollow_pieces.h"
#include "twin/mesh_build.h"
#include "twin/mujoco_handles.h"
#include "twin/object_catalog.h"
#include "twin/wide_object_set.h"
#include "tests/twin/object_collision_helpers.h"

namespace twinpick::twin {
namespace {

// The wide set's first object of a family.
GeneratedObject FirstOf(const std::string& category) {
  for (const GeneratedObject& o : GenerateWideObjectSet())
    if (o.descriptor.category == category) return o;
  ADD_FAILURE() << "no " << category << " in the wide set";
  return {};
}

TEST(HollowPieces, TheWideSetsVesselsArePiecedItsSolidsAreNot) {
  std::map<std::string, std::pair<int, int>> pieced_of_family;  // family -> (pieced, shapes)
  for (const GeneratedObject& o : GenerateWideObjectSet()) {
    const auto t0 = std::chrono::steady_clock::now();
    const HollowPieces h = DecomposeHollowMesh(o.mesh);
    const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
    auto& [pieced, shapes] = pieced_of_family[o.descriptor.category];
    pieced += !h.pieces_O_m.empty();
    ++shapes;
    if (shapes == 1)
      std::printf("[ %-8s ] %s: cavity %.2f of the solid, %zu pieces, %.1f ms\n", o.descriptor.category.c_str(),
                  o.descriptor.name.c_str(), h.cavity_fraction, h.pieces_O_m.size(), ms);
    // Every piece point lies within a voxel of the mesh's bounds.
    Eigen::AlignedBox3d grown = MeshBounds(o.mesh);
    grown.extend(grown.min() - Eigen::Vector3d::Constant(0.0021));
    grown.extend(grown.max() + Eigen::Vector3d::Constant(0.0021));
    for (const auto& piece : h.pieces_O_m) {
      ASSERT_GE(piece.size(), 8u);
      for (const Eigen::Vector3d& p : piece) ASSERT_TRUE(grown.contains(p)) << o.descriptor.name << ": " << p.transpose();
    }
  }
  for (const auto& [family, counts] : pieced_of_family)
    std::printf("[ %-8s ] %d of %d pieced\n", family.c_str(), counts.first, counts.second);
  for (const char* vessel : {"mug", "cup", "bowl", "torus"}) {
    ASSERT_TRUE(pieced_of_family.count(vessel)) << vessel;
    EXPECT_EQ(pieced_of_family[vessel].first, pieced_of_family[vessel].second) << vessel;
  }
  for (const char* solid : {"box", "carton", "cylinder", "bottle", "jar", "fruit", "rock", "rock_nonconvex"}) {
    ASSERT_TRUE(pieced_of_family.count(solid)) << solid;
    EXPECT_EQ(pieced_of_family[solid].first, 0) << solid;
  }
}

TEST(HollowPieces, TheYcbMugAndCupsArePiecedTheOtherScansAreNot) {
  const std::filesystem::path catalog = std::filesystem::path(TWINPICK_SOURCE_DIR) / "assets" / "objects" / "ycb_shared.json";
  if (!std::filesystem::exists(std::filesystem::path(TWINPICK_SOURCE_DIR) / ".." / "shared" / "objects" / "ycb"))
    GTEST_SKIP() << "no YCB meshes at " TWINPICK_SOURCE_DIR "/../shared/objects/ycb";
  const ObjectCatalog ycb = LoadObjectsArgument(catalog.string());
  ASSERT_EQ(ycb.eval.size(), 7u);
  for (const ObjectDescriptor& d : ycb.eval) {
    const HollowPieces h = DecomposeHollowMesh(LoadObjectMesh(d));
    std::printf("[ %-26s ] cavity %.2f of the solid, %zu pieces\n", d.name.c_str(), h.cavity_fraction, h.pieces_O_m.size());
    const bool vessel = d.name.find("mug") != std::string::npos || d.name.find("cups") != std::string::npos;
    EXPECT_EQ(!h.pieces_O_m.empty(), vessel) << d.name;
  }
}

TEST(HollowPieces, AnOpenMeshIsNotPieced) {
  TriangleMesh open = FirstOf("mug").mesh;
  open.faces.resize(open.faces.size() / 2);  // no longer closed: its voxels are not trusted
  EXPECT_TRUE(DecomposeHollowMesh(open).pieces_O_m.empty());
}

// A top-down pinch of the mug's wall on its -y side, one pad inside, one outside: approach -z_O,
// closing along y_O, the TCP 20 mm below the rim in the middle of the wall.
Eigen::Isometry3d WallPinch(const TriangleMesh& mug) {
  const Eigen::AlignedBox3d bounds = MeshBounds(mug);
  const double r_out_m = -bounds.min().y(), rim_m = bounds.max().z();
  // The body's axis (the handle makes the bounds lopsided in x): where the wall is widest in y.
  double x_axis_m = 0.0;
  int n = 0;
  for (const Eigen::Vector3d& v : mug.vertices_m)
    if (v.z() > 0.6 * rim_m && -v.y() > 0.98 * r_out_m) x_axis_m += v.x(), ++n;
  x_axis_m /= std::max(n, 1);
  double r_in_m = r_out_m;  // the inner wall: the nearest vertex to the axis in the upper part
  for (const Eigen::Vector3d& v : mug.vertices_m)
    if (v.z() > 0.6 * rim_m && std::abs(v.x() - x_axis_m) < 0.3 * r_out_m)
      r_in_m = std::min(r_in_m, std::hypot(v.x() - x_axis_m, v.y()));
  std::printf("[ mug ] wall %.1f-%.1f mm from the axis, rim %.1f mm\n", r_in_m * 1e3, r_out_m * 1e3, rim_m * 1e3);
  return testing::TopDownClosingAlongY(Eigen::Vector3d(x_axis_m, -0.5 * (r_in_m + r_out_m), rim_m - 0.02));
}

TEST(HollowPieces, AMugIsPinchedByItsWallOnlyWithItsPieces) {
  const GeneratedObject mug = FirstOf("mug");
  const Eigen::Isometry3d X_OH = WallPinch(mug.mesh);
  // With its pieces: the inner pad goes into the cavity and the wall is held.
  ObjectGraspSimulator pieces(mug.descriptor, mug.mesh, MjcfDir());
  const GraspSimulationResult held = pieces.Simulate(X_OH);
  std::printf("[ pieces ] %s: %s, opening %.1f mm\n", ToString(held.status), held.message.c_str(), held.opening_m * 1e3);
  EXPECT_EQ(held.status, GraspSimStatus::kHeld) << held.message;
  EXPECT_LT(held.opening_m, 0.015);  // the wall's thickness, not the mug's width
  // As its convex hull the inner pad starts inside the hull's lid.
  ObjectDescriptor hull_descriptor = mug.descriptor;
  hull_descriptor.collide_as_hull = true;
  ObjectGraspSimulator hull(hull_descriptor, mug.mesh, MjcfDir());
  const GraspSimulationResult not_held = hull.Simulate(X_OH);
  std::printf("[ hull   ] %s: %s\n", ToString(not_held.status), not_held.message.c_str());
  EXPECT_NE(not_held.status, GraspSimStatus::kHeld);
}

TEST(HollowPieces, OnlyTheGripperMeetsThePiecesTheHullStillCarriesTheRest) {
  // A pieced mug at rest touches the table with its hull; its pieces collide with the gripper alone.
  const GeneratedObject mug = FirstOf("mug");
  const ModelPtr model = testing::OneObjectModel(mug);
  const mjModel& m = *model;
  const int body = mj_name2id(&m, mjOBJ_BODY, "obj_0");
  ASSERT_GT(m.body_geomnum[body], 1);
  const int mesh = m.body_geomadr[body];
  EXPECT_NEAR(m.body_mass[body], mug.descriptor.mass_kg, 1e-9);
  for (int g = mesh + 1; g < mesh + m.body_geomnum[body]; ++g) {
    EXPECT_EQ(m.geom_group[g], names::kCollisionOnlyGroup);
    EXPECT_EQ(m.geom_contype[g], 0);
    EXPECT_EQ(m.geom_conaffinity[g], 2);  // the gripper's contype
  }
  const DataPtr data(mj_makeData(&m));
  for (int step = 0; step < 250; ++step) mj_step(&m, data.get());
  int hull_contacts = 0;
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& c = data->contact[i];
    const bool mine = m.geom_bodyid[c.geom1] == body || m.geom_bodyid[c.geom2] == body;
    if (mine) {
      EXPECT_TRUE(c.geom1 == mesh || c.geom2 == mesh) << "a piece touched geom " << c.geom1 << "/" << c.geom2;
    }
    hull_contacts += mine;
  }
  EXPECT_GE(hull_contacts, 3);
  EXPECT_NEAR(data->xpos[3 * body + 2], 0.0, 0.002);
}

}  // namespace
}  // namespace twinpick::twin
