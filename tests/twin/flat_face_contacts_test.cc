// The table's top-face contacts (twin/flat_face_contacts.h): the cell marks the table top only; a
// resting scene touches the same face at the same depth as with MuJoCo's box-mesh MPR; an object
// over the edge still falls off; a scripted pick-and-place ends the same either way.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>

#include "tests/twin/scripted_runs.h"
#include "planner/scripted/tcp_ik.h"
#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "twin/flat_face_contacts.h"
#include "twin/judge.h"
#include "twin/object_catalog.h"
#include "twin/scene.h"

namespace twinpick::twin {
namespace {

Scene ThreeObjectScene(unsigned long long seed) {
  const auto catalog = LoadObjectCatalog(AssetsDir() + "/objects/catalog.json");
  SceneOptions so;
  so.min_objects = so.max_objects = 3;
  return GenerateScene(1, seed, catalog, MjcfDir(), so);
}

// Per object: the deepest penetration of its contacts with geom `with` (0 when none) and their count.
struct Support {
  double depth_m = 0.0;
  int contacts = 0;
  double max_abs_z_m = 0.0;   // contact points' distance from the table plane z = 0
  double min_normal_z = 1.0;  // the contact normals' vertical component
};
std::vector<Support> SupportOf(const mjModel& m, const mjData& d, const CellIndex& idx, int with) {
  std::vector<Support> out(idx.object_bodies.size());
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    const int other = c.geom1 == with ? c.geom2 : c.geom2 == with ? c.geom1 : -1;
    if (other < 0) continue;
    const auto it = std::find(idx.object_bodies.begin(), idx.object_bodies.end(), m.geom_bodyid[other]);
    if (it == idx.object_bodies.end()) continue;
    Support& s = out[static_cast<size_t>(it - idx.object_bodies.begin())];
    s.depth_m = std::max(s.depth_m, -c.dist);
    ++s.contacts;
    s.max_abs_z_m = std::max(s.max_abs_z_m, std::abs(c.pos[2]));
    s.min_normal_z = std::min(s.min_normal_z, std::abs(c.frame[2]));
  }
  return out;
}

TEST(FlatFaceContacts, TheCellMarksTheTableTopOnly) {
  auto m = LoadSceneModel(ThreeObjectScene(1), MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  EXPECT_TRUE(HasFlatFaceCompanion(*m, idx.table_geom));
  const int face = idx.table_geom + 1;
  EXPECT_STREQ(mj_id2name(m.get(), mjOBJ_GEOM, face), "table_top_face");
  EXPECT_EQ(m->geom_contype[face], 0);
  EXPECT_EQ(m->geom_conaffinity[face], 0);
  // No other geom qualifies (the rack's top is a box without a face; the floor is a plane).
  for (int g = 0; g < m->ngeom; ++g) {
    if (g != idx.table_geom) {
      EXPECT_FALSE(HasFlatFaceCompanion(*m, g)) << mj_id2name(m.get(), mjOBJ_GEOM, g);
    }
  }
}

TEST(FlatFaceContacts, RestingObjectsTouchTheSameFaceAtTheSameDepth) {
  const Scene scene = ThreeObjectScene(3);
  auto m = LoadSceneModel(scene, MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  auto d = MakeData(*m);
  mj_forward(m.get(), d.get());
  const std::vector<Support> mpr = SupportOf(*m, *d, idx, idx.table_geom);
  std::vector<Support> face;
  {
    FlatFaceContactScope scope;
    mj_forward(m.get(), d.get());
    face = SupportOf(*m, *d, idx, idx.table_geom);
  }
  int resting = 0;
  for (size_t i = 0; i < face.size(); ++i) {
    if (mpr[i].contacts == 0) continue;
    ++resting;
    EXPECT_GT(face[i].contacts, 0) << "object " << i;
    EXPECT_NEAR(face[i].depth_m, mpr[i].depth_m, 5e-4) << "object " << i;
    EXPECT_LT(face[i].max_abs_z_m, 2e-3) << "object " << i << ": contacts on the top face";
    EXPECT_GT(face[i].min_normal_z, 0.999) << "object " << i << ": normals vertical";
  }
  EXPECT_GE(resting, 2);
  // Outside the scope the contacts are MuJoCo's own again.
  mj_forward(m.get(), d.get());
  const std::vector<Support> again = SupportOf(*m, *d, idx, idx.table_geom);
  for (size_t i = 0; i < again.size(); ++i) {
    EXPECT_EQ(again[i].contacts, mpr[i].contacts);
    EXPECT_EQ(again[i].depth_m, mpr[i].depth_m);
  }
}

TEST(FlatFaceContacts, AnObjectOverTheEdgeStillFallsOff) {
  // An object whose centre is 3 cm beyond the table's edge (x = 1.05 m): on an endless plane it
  // would rest there; with the edge check it touches the box and tips off onto the floor.
  Scene scene = ThreeObjectScene(5);
  scene.objects.resize(1);
  scene.target_object = 0;
  scene.objects[0].p_WO_m = Eigen::Vector3d(1.08, 0.0, scene.objects[0].p_WO_m.z() + 0.002);
  auto m = LoadSceneModel(scene, MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  auto d = MakeData(*m);
  const int body = idx.object_bodies[0];
  EXPECT_FALSE(OnlyTopFaceReachable(*m, *d, idx.table_geom, m->body_geomadr[body], 0.0));
  FlatFaceContactScope scope;
  for (int s = 0; s < 1000; ++s) mj_step(m.get(), d.get());
  EXPECT_LT(d->xpos[3 * body + 2], -0.05) << "the object should have fallen off the table";
}

// How far the objects of `scene` move while the arm holds still for 4 s (an idle plan at the ready
// pose), with the table's top-face contacts or MuJoCo's box-mesh contacts.
std::vector<double> DriftWhileIdle(const Scene& scene, bool flat_faces) {
  auto m = LoadSceneModel(scene, MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  auto d = MakeData(*m);
  mj_forward(m.get(), d.get());
  std::vector<Eigen::Vector3d> p0;
  for (int b : idx.object_bodies) p0.emplace_back(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]);
  JointTrajectory idle(2);
  for (int j = 0; j < 7; ++j) idle[0].q_rad[j] = idle[1].q_rad[j] = planner::ReadyConfiguration()[j];
  idle[1].t_s = 4.0;
  ExecutorOptions options;
  options.flat_face_contacts = flat_faces;
  options.hold_after_s = 0.0;
  const ExecutionResult r = ExecuteTrajectory(*m, *d, idx, idle, options);
  EXPECT_FALSE(r.diverged);
  std::vector<double> drift_m;
  for (size_t i = 0; i < p0.size(); ++i) {
    const int b = idx.object_bodies[i];
    drift_m.push_back((Eigen::Vector3d(d->xpos[3 * b], d->xpos[3 * b + 1], d->xpos[3 * b + 2]) - p0[i]).norm());
  }
  return drift_m;
}

void ExpectObjectsStayAtRest(const std::string& catalog_path, unsigned long long seed) {
  const auto catalog = LoadObjectCatalog(catalog_path);
  SceneOptions so;
  so.min_objects = so.max_objects = 5;
  const Scene scene = GenerateScene(1, seed, catalog, MjcfDir(), so);
  const std::vector<double> face = DriftWhileIdle(scene, true);
  const std::vector<double> mpr = DriftWhileIdle(scene, false);
  for (size_t i = 0; i < face.size(); ++i) {
    // Settled by MuJoCo's own contacts, a resting object stays put on the top face too.
    EXPECT_LT(face[i], 1e-3) << scene.objects[i].descriptor.name << " crept on the table top (MuJoCo's contacts: " << mpr[i] << " m)";
  }
}

TEST(FlatFaceContacts, ShippedObjectsStayAtRestWhileTheArmHoldsStill) {
  for (unsigned long long seed : {1ull, 2ull, 3ull}) ExpectObjectsStayAtRest(AssetsDir() + "/objects/catalog.json", seed);
}

TEST(FlatFaceContacts, ScannedYcbObjectsStayAtRestWhileTheArmHoldsStill) {
  // The scans' convex hulls have many vertices on their flat bottoms (a can's rim), where a
  // one-point plane contact would rock.
  const std::string ycb = std::string(TWINPICK_SOURCE_DIR) + "/../shared/objects/ycb/005_tomato_soup_can.stl";
  if (!std::filesystem::exists(ycb)) GTEST_SKIP() << "YCB meshes not present at " << ycb;
  for (unsigned long long seed : {1ull, 2ull}) ExpectObjectsStayAtRest(AssetsDir() + "/objects/ycb_shared.json", seed);
}

TEST(FlatFaceContacts, ScriptedPickAndPlaceEndsTheSameWithBothContactModels) {
  ExecutorOptions faces, boxes;
  boxes.flat_face_contacts = false;
  const testing::TwoScriptedRuns r = testing::RunScriptedPickPlaceTwice(faces, boxes);
  ASSERT_TRUE(r.planned);
  EXPECT_TRUE(r.success[0]);
  EXPECT_EQ(r.success[0], r.success[1]);
  EXPECT_LT((r.p_final_m[0] - r.p_final_m[1]).norm(), 2e-3) << r.p_final_m[0].transpose() << " vs " << r.p_final_m[1].transpose();
}

}  // namespace
}  // namespace twinpick::twin
