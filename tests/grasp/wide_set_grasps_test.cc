// Every object of the wide procedural set (assets/objects/wide) is graspable by the 2F-85:
// the antipodal sampler finds candidates on it standing upright on the table.
#include <gtest/gtest.h>

#include <iostream>
#include <string>

#include "grasp_test_meshes.h"
#include "planner/grasp/antipodal_sampler.h"
#include "twin/data_paths.h"
#include "twin/object_catalog.h"

namespace twinpick::planner::grasp {
namespace {

TEST(WideSetGrasps, EveryObjectGetsCandidates) {
  const twin::ObjectCatalog catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/wide/catalog.json");
  std::vector<twin::ObjectDescriptor> all = catalog.train;
  all.insert(all.end(), catalog.eval.begin(), catalog.eval.end());
  ASSERT_EQ(all.size(), 280u);
  const GripperGeometry g;
  AntipodalOptions o;
  o.max_pad_offset_m = 0.010;  // as the labels use it
  int without = 0;
  for (const auto& descriptor : all) {
    const twin::TriangleMesh mesh_O = twin::LoadObjectMesh(descriptor);
    MeshW mesh;
    mesh.faces = mesh_O.faces;
    for (const auto& v : mesh_O.vertices_m) mesh.vertices_W.push_back(v);
    o.table_z_m = 0.0;
    const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
    if (candidates.size() < 8) {
      ++without;
      std::cout << "[wide] " << descriptor.name << ": " << candidates.size() << " candidates\n";
    }
    EXPECT_GE(candidates.size(), 1u) << descriptor.name << " is not graspable";
  }
  std::cout << "[wide] " << all.size() - without << " / " << all.size() << " objects with >= 8 candidates\n";
  EXPECT_LE(without, 14) << "more than 5 % of the wide set has fewer than 8 candidates";
}

}  // namespace
}  // namespace twinpick::planner::grasp
