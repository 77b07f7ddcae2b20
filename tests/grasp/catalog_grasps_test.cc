// The sampler on the shipped catalog objects and on real scanned YCB meshes (when present).
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <iostream>
#include <optional>
#include <string>

#include "grasp_test_meshes.h"
#include "planner/grasp/antipodal_sampler.h"
#include "twin/data_paths.h"
#include "twin/object_catalog.h"

namespace twinpick::planner::grasp {
namespace {

// The object's mesh standing upright on the table at the world origin (object frame = world).
MeshW OnTable(const twin::TriangleMesh& mesh_O, const Eigen::Vector3d& offset_W = Eigen::Vector3d::Zero()) {
  MeshW mesh;
  for (const auto& v : mesh_O.vertices_m) mesh.vertices_W.push_back(v + offset_W);
  mesh.faces = mesh_O.faces;
  return mesh;
}

// Smallest horizontal extent of the mesh [m].
double NarrowSide(const MeshW& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mesh.vertices_W) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return std::min(hi.x() - lo.x(), hi.y() - lo.y());
}

TEST(CatalogGrasps, MostGraspableObjectsGetCandidates) {
  const twin::ObjectCatalog catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  std::vector<twin::ObjectDescriptor> all = catalog.train;
  all.insert(all.end(), catalog.eval.begin(), catalog.eval.end());
  const GripperGeometry g;
  const AntipodalOptions o;
  int graspable = 0, with_candidates = 0, total_candidates = 0;
  for (const auto& descriptor : all) {
    const MeshW mesh = OnTable(twin::LoadObjectMesh(descriptor));
    if (NarrowSide(mesh) > 0.080) continue;  // bowls and the widest jars exceed the stroke
    ++graspable;
    const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
    with_candidates += !candidates.empty();
    total_candidates += static_cast<int>(candidates.size());
    std::cout << "[grasp] " << descriptor.name << " narrow " << NarrowSide(mesh) << " m: "
              << candidates.size() << " candidates";
    if (!candidates.empty()) std::cout << ", best width " << candidates.front().width_m << " m, score "
                                       << candidates.front().score;
    std::cout << "\n";
    for (const auto& c : candidates) {
      // Within the stroke, both contacts on the surface, no wider than the mesh along y.
      EXPECT_LE(c.width_m, g.max_width_m);
      EXPECT_FALSE(testing::TrianglesAt(mesh, c.p_contact1_W, 1e-7).empty()) << descriptor.name;
      EXPECT_FALSE(testing::TrianglesAt(mesh, c.p_contact2_W, 1e-7).empty()) << descriptor.name;
      const Eigen::Vector3d y_W = c.X_WH.linear().col(1);
      double lo = 1e9, hi = -1e9;
      for (const auto& v : mesh.vertices_W) {
        lo = std::min(lo, v.dot(y_W));
        hi = std::max(hi, v.dot(y_W));
      }
      EXPECT_LE(c.width_m, hi - lo + 1e-9) << descriptor.name;
    }
  }
  RecordProperty("graspable_objects", graspable);
  RecordProperty("objects_with_candidates", with_candidates);
  RecordProperty("total_candidates", total_candidates);
  std::cout << "[grasp] " << with_candidates << " / " << graspable << " graspable objects with candidates, "
            << total_candidates << " candidates\n";
  ASSERT_GT(graspable, 40);
  EXPECT_GE(with_candidates, graspable * 9 / 10);
}

// A YCB mesh from ../shared/objects/ycb, centred in x/y on the table; empty when absent.
std::optional<MeshW> LoadYcb(const std::string& file) {
  const std::filesystem::path path = std::filesystem::path(TWINPICK_SOURCE_DIR) / ".." / "shared" / "objects" / "ycb" / file;
  if (!std::filesystem::exists(path)) return std::nullopt;
  twin::ObjectDescriptor descriptor;
  descriptor.name = "ycb";
  descriptor.mesh_path = path.string();
  MeshW mesh = OnTable(twin::LoadObjectMesh(descriptor));
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mesh.vertices_W) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d shift(-0.5 * (lo.x() + hi.x()), -0.5 * (lo.y() + hi.y()), -lo.z());
  for (auto& v : mesh.vertices_W) v += shift;
  return mesh;
}

// Candidates exist; every width fits the stroke; the best ones lie near the expected width.
void ExpectYcbGrasps(const std::string& file, double expected_width_m, double tolerance_m) {
  const std::optional<MeshW> mesh = LoadYcb(file);
  if (!mesh) GTEST_SKIP() << "no YCB meshes at " TWINPICK_SOURCE_DIR "/../shared/objects/ycb";
  const GripperGeometry g;
  const auto candidates = SampleAntipodalGrasps(*mesh, testing::VolumeCentroid(*mesh), g, {});
  ASSERT_FALSE(candidates.empty()) << file;
  int near_expected = 0;
  for (const auto& c : candidates) {
    EXPECT_GE(c.width_m, g.min_width_m);
    EXPECT_LE(c.width_m, g.max_width_m);
    near_expected += std::abs(c.width_m - expected_width_m) < tolerance_m;
  }
  std::cout << "[grasp] " << file << " widths:";
  for (const auto& c : candidates) std::cout << " " << std::round(c.width_m * 1000);
  std::cout << "\n[grasp] " << file << ": " << candidates.size() << " candidates, best width "
            << candidates.front().width_m << " m, " << near_expected << " within " << tolerance_m
            << " m of " << expected_width_m << " m\n";
  EXPECT_GE(near_expected, static_cast<int>(candidates.size()) / 2) << file;
  EXPECT_LT(std::abs(candidates.front().width_m - expected_width_m), tolerance_m) << file;
}

TEST(YcbGrasps, SoupCanAcrossItsDiameter) { ExpectYcbGrasps("005_tomato_soup_can.stl", 0.067, 0.006); }

TEST(YcbGrasps, MustardBottleAcrossItsNarrowSide) { ExpectYcbGrasps("006_mustard_bottle.stl", 0.055, 0.012); }

}  // namespace
}  // namespace twinpick::planner::grasp
