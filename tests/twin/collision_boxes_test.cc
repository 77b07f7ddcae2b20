// An object's collision boxes (ObjectDescriptor::collision_boxes): the twin collides with the
// boxes instead of the mesh's convex hull, the mesh keeps the mass and the look, and a T-part
// held across one wing of its bar is held with its boxes but not as its hull.
#include <cstdio>

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/mujoco_handles.h"
#include "twin/grasp_simulation.h"
#include "twin/scene_mjcf.h"
#include "twin/wide_object_set.h"
#include "tests/twin/object_collision_helpers.h"

namespace twinpick::twin {
namespace {

// The wide set's T-part with the longest wing (bar half-length beyond the stem).
GeneratedObject LongWingTPart() {
  GeneratedObject best;
  double best_wing_m = 0.0;
  for (const GeneratedObject& o : GenerateWideObjectSet()) {
    if (o.descriptor.category != "tpart") continue;
    const auto& boxes = o.descriptor.collision_boxes;
    const double wing_m = boxes.at(1).half_size_m.x() - boxes.at(0).half_size_m.x();
    if (wing_m > best_wing_m) best_wing_m = wing_m, best = o;
  }
  return best;
}

// Top grasp across the bar at the middle of its +x wing: approach -z_O, closing along y_O.
Eigen::Isometry3d AcrossTheWing(const GeneratedObject& t) {
  const CollisionBox &stem = t.descriptor.collision_boxes.at(0), &bar = t.descriptor.collision_boxes.at(1);
  return testing::TopDownClosingAlongY(
      Eigen::Vector3d(0.5 * (stem.half_size_m.x() + bar.half_size_m.x()), bar.centre_O_m.y(), bar.centre_O_m.z()));
}

TEST(CollisionBoxes, TheMeshKeepsMassAndLookTheBoxesCollide) {
  const GeneratedObject t = LongWingTPart();
  const ModelPtr model = testing::OneObjectModel(t);
  const mjModel& m = *model;
  const int body = mj_name2id(&m, mjOBJ_BODY, "obj_0");
  ASSERT_GE(body, 0);
  ASSERT_EQ(m.body_geomnum[body], 3);
  const int mesh = m.body_geomadr[body];
  // The mesh: drawn, the whole mass, its hull compiled (the oracle's world), no geom it can touch.
  EXPECT_EQ(m.geom_type[mesh], mjGEOM_MESH);
  EXPECT_LT(m.geom_group[mesh], names::kCollisionOnlyGroup);
  EXPECT_NEAR(m.body_mass[body], t.descriptor.mass_kg, 1e-9);
  EXPECT_GE(m.mesh_graphadr[m.geom_dataid[mesh]], 0);
  EXPECT_EQ(m.geom_contype[mesh], 0);
  for (int g = 0; g < m.ngeom; ++g) EXPECT_EQ(m.geom_contype[g] & m.geom_conaffinity[mesh], 0) << "geom " << g;
  // The boxes: collide like the mesh did, hidden, the descriptor's sizes.
  for (int k = 0; k < 2; ++k) {
    const int g = mesh + 1 + k;
    EXPECT_EQ(m.geom_type[g], mjGEOM_BOX);
    EXPECT_EQ(m.geom_contype[g], 1);
    EXPECT_EQ(m.geom_conaffinity[g], 1);
    EXPECT_EQ(m.geom_group[g], names::kCollisionOnlyGroup);
    EXPECT_DOUBLE_EQ(m.geom_friction[3 * g], t.descriptor.friction);
    for (int i = 0; i < 3; ++i) EXPECT_NEAR(m.geom_size[3 * g + i], t.descriptor.collision_boxes[k].half_size_m[i], 1e-12);
  }
  // Resting on the table, the part touches it with its boxes only.
  const DataPtr data(mj_makeData(&m));
  for (int step = 0; step < 250; ++step) mj_step(&m, data.get());
  int box_contacts = 0;
  for (int i = 0; i < data->ncon; ++i) {
    const mjContact& c = data->contact[i];
    EXPECT_NE(c.geom1, mesh);
    EXPECT_NE(c.geom2, mesh);
    box_contacts += m.geom_bodyid[c.geom1] == body || m.geom_bodyid[c.geom2] == body;
  }
  EXPECT_GE(box_contacts, 3);
  EXPECT_NEAR(data->xpos[3 * body + 2], 0.0, 0.002);
  // Without boxes the mesh collides, as before.
  GeneratedObject bare = t;
  bare.descriptor.collision_boxes.clear();
  const ModelPtr hull = testing::OneObjectModel(bare);
  const int hull_body = mj_name2id(hull.get(), mjOBJ_BODY, "obj_0");
  EXPECT_EQ(hull->body_geomnum[hull_body], 1);
  EXPECT_EQ(hull->geom_contype[hull->body_geomadr[hull_body]], 1);
}

TEST(CollisionBoxes, ATPartIsHeldAcrossItsWingOnlyWithItsBoxes) {
  const GeneratedObject t = LongWingTPart();
  const Eigen::Isometry3d X_OH = AcrossTheWing(t);
  std::printf("[ tpart ] %s, wing grasp at x %.1f mm, bar %.1f mm thick\n", t.descriptor.name.c_str(),
              X_OH.translation().x() * 1e3, 2e3 * t.descriptor.collision_boxes[1].half_size_m.y());
  // With its boxes: the pads meet the bar's two long faces and hold it.
  ObjectGraspSimulator boxes(t.descriptor, t.mesh, MjcfDir());
  const GraspSimulationResult held = boxes.Simulate(X_OH);
  std::printf("[ boxes ] %s: %s, opening %.1f mm\n", ToString(held.status), held.message.c_str(), held.opening_m * 1e3);
  EXPECT_EQ(held.status, GraspSimStatus::kHeld) << held.message;
  EXPECT_NEAR(held.opening_m, 2.0 * t.descriptor.collision_boxes[1].half_size_m.y(), 0.004);
  // As its convex hull the inner pad meets the slanted face from the bar's end to the stem's foot.
  ObjectDescriptor hull_descriptor = t.descriptor;
  hull_descriptor.collision_boxes.clear();
  ObjectGraspSimulator hull(hull_descriptor, t.mesh, MjcfDir());
  const GraspSimulationResult not_held = hull.Simulate(X_OH);
  std::printf("[ hull  ] %s: %s, opening %.1f mm\n", ToString(not_held.status), not_held.message.c_str(),
              not_held.opening_m * 1e3);
  EXPECT_NE(not_held.status, GraspSimStatus::kHeld);
}

}  // namespace
}  // namespace twinpick::twin
