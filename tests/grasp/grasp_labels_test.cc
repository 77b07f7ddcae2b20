// Grasp labels: the GRS projection, per-object labels from the grasp simulation (and their
// cache), and the scene projection with collisions and negative points.
#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "planner/grasp/object_grasp_labels.h"
#include "planner/grasp/scene_grasp_labels.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"

namespace twinpick::planner::grasp {
namespace {

namespace fs = std::filesystem;

Eigen::Matrix3d Frame(const Eigen::Vector3d& y, const Eigen::Vector3d& z) {
  Eigen::Matrix3d R;
  R.col(1) = y.normalized();
  R.col(2) = z.normalized();
  R.col(0) = R.col(1).cross(R.col(2));
  return R;
}

TEST(GravityRejectionScore, ProjectsTheForcesOntoGravity) {
  const std::array<double, 6> F = {1, 2, 3, 4, 5, 6};  // +x -x +y -y +z -z
  // Top-down hand: gravity along +z_H.
  EXPECT_NEAR(GravityRejectionScore(F, Frame(Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ())), 5.0, 1e-12);
  // Approach up: gravity along -z_H.
  EXPECT_NEAR(GravityRejectionScore(F, Frame(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitZ())), 6.0, 1e-12);
  // Side grasp with the closing axis vertical: gravity along -y_H.
  EXPECT_NEAR(GravityRejectionScore(F, Frame(Eigen::Vector3d::UnitZ(), Eigen::Vector3d::UnitX())), 4.0, 1e-12);
  // Weights sum to 1: equal forces give that force in any orientation.
  const std::array<double, 6> same = {20, 20, 20, 20, 20, 20};
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.7, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  EXPECT_NEAR(GravityRejectionScore(same, R), 20.0, 1e-9);
  // 45 degrees between +z_H and gravity, in the x-z plane: half of +z and half of +x (or -x).
  const Eigen::Matrix3d tilted = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitY()).toRotationMatrix() *
                                 Frame(Eigen::Vector3d::UnitY(), -Eigen::Vector3d::UnitZ());
  const double g = GravityRejectionScore(F, tilted);
  EXPECT_TRUE(std::abs(g - 3.0) < 1e-9 || std::abs(g - 3.5) < 1e-9) << g;
}

twin::ObjectDescriptor CatalogObject(const std::string& name) {
  const twin::ObjectCatalog catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  for (const auto& o : catalog.train)
    if (o.name == name) return o;
  ADD_FAILURE() << name << " not in the catalog";
  return {};
}

TEST(ObjectGraspLabels, SimulatedLabelsCachedAndDeterministic) {
  const twin::ObjectDescriptor can = CatalogObject("can_std_05");  // 60 mm x 105 mm
  ObjectGraspLabelOptions options;
  options.num_candidates = 3;
  const fs::path dir = fs::temp_directory_path() / "twinpick_object_labels_test";
  fs::remove_all(dir);
  bool computed = false;
  const ObjectGraspLabels a = CachedObjectGraspLabels(can, dir.string(), twin::MjcfDir(), 7, options, &computed);
  EXPECT_TRUE(computed);
  ASSERT_TRUE(fs::exists(dir / "can_std_05.json"));
  ASSERT_GE(a.grasps.size(), 3u);
  int held = 0, power = 0;
  for (const ObjectGrasp& g : a.grasps) {
    held += g.held;
    power += g.mode == GraspMode::kPower;
    EXPECT_NEAR(g.width_m, 0.060, 0.006);
    for (double f : g.rejection_force_N) {
      EXPECT_GE(f, 0.0);
      EXPECT_LE(f, options.simulation.force_max_N);
      if (!g.held) {
        EXPECT_EQ(f, 0.0);
      }
    }
  }
  EXPECT_GE(held, 2) << "a 60 mm can is easy to hold";
  EXPECT_GE(power, 1);
  std::printf("[ labels ] can_std_05: %zu grasps, %d held, %d power, %.2f s\n", a.grasps.size(), held, power, a.compute_s);
  // Second call: read from the cache, same content.
  const ObjectGraspLabels b = CachedObjectGraspLabels(can, dir.string(), twin::MjcfDir(), 7, options, &computed);
  EXPECT_FALSE(computed);
  ASSERT_EQ(b.grasps.size(), a.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) {
    EXPECT_LT((a.grasps[i].X_OH.matrix() - b.grasps[i].X_OH.matrix()).norm(), 1e-12);
    EXPECT_EQ(a.grasps[i].rejection_force_N, b.grasps[i].rejection_force_N);
    EXPECT_EQ(a.grasps[i].held, b.grasps[i].held);
    EXPECT_EQ(a.grasps[i].mode, b.grasps[i].mode);
  }
  // Recomputed from scratch with the same seed: the same labels (deterministic).
  const ObjectGraspLabels c = ComputeObjectGraspLabels(can, twin::MjcfDir(), 7, options);
  ASSERT_EQ(c.grasps.size(), a.grasps.size());
  for (size_t i = 0; i < a.grasps.size(); ++i) EXPECT_EQ(c.grasps[i].rejection_force_N, a.grasps[i].rejection_force_N);
  // A different seed in the cache key recomputes.
  CachedObjectGraspLabels(can, dir.string(), twin::MjcfDir(), 8, options, &computed);
  EXPECT_TRUE(computed);
  fs::remove_all(dir);
}

TEST(ObjectGraspLabels, LoadRejectsBadFiles) {
  const fs::path dir = fs::temp_directory_path() / "twinpick_object_labels_bad";
  fs::create_directories(dir);
  ObjectGraspLabels labels;
  labels.object_name = "x";
  ObjectGrasp g;
  g.held = true;
  labels.grasps.push_back(g);
  const std::string path = (dir / "x.json").string();
  SaveObjectGraspLabels(labels, path);
  EXPECT_EQ(LoadObjectGraspLabels(path).grasps.size(), 1u);
  std::ofstream(path) << "{\"schema\": \"twinpick.object_grasp_labels\", \"version\": 2}";
  EXPECT_THROW(LoadObjectGraspLabels(path), twinpick::InputError);
  std::ofstream(path) << "not json";
  EXPECT_THROW(LoadObjectGraspLabels(path), twinpick::InputError);
  fs::remove_all(dir);
}

// A 50 x 60 x 100 mm box mesh with its base at z = 0 (object frame).
twin::TriangleMesh BoxMesh() {
  twin::TriangleMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices_m.emplace_back((i & 1) ? 0.025 : -0.025, (i & 2) ? 0.03 : -0.03, (i & 4) ? 0.1 : 0.0);
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) mesh.faces.emplace_back(t[0], t[1], t[2]);
  return mesh;
}

struct LabelScene {
  twin::Scene scene;
  std::vector<twin::TriangleMesh> meshes;
  ObjectGraspLabels labels;
  perception::TsdfGrid grid;
};

// Target box at (0.5, 0.1); labels: a top grasp (held, 40 N up / 80 N down ...), a side grasp
// along x low on the box, and one not held.
LabelScene MakeLabelScene() {
  LabelScene s;
  twin::SceneObject target;
  target.descriptor.mass_kg = 0.5;  // weight 4.9 N
  target.p_WO_m = Eigen::Vector3d(0.5, 0.1, 0.0);
  s.scene.objects.push_back(target);
  s.meshes.push_back(BoxMesh());
  ObjectGrasp top;
  top.X_OH.linear() = Frame(Eigen::Vector3d::UnitX(), -Eigen::Vector3d::UnitZ());
  top.X_OH.translation() = Eigen::Vector3d(0, 0, 0.08);
  top.width_m = 0.05;
  top.held = true;
  top.rejection_force_N = {10, 11, 12, 13, 40, 80};
  ObjectGrasp side = top;
  side.X_OH.linear() = Frame(Eigen::Vector3d::UnitY(), Eigen::Vector3d::UnitX());
  side.X_OH.translation() = Eigen::Vector3d(0, 0, 0.012);  // fingers reach below the table
  side.width_m = 0.06;
  ObjectGrasp dropped = top;
  dropped.held = false;
  dropped.rejection_force_N = {};
  s.labels.grasps = {top, side, dropped};
  s.grid.side = 40;
  s.grid.voxel_m = 0.0075;
  s.grid.origin_W_m = Eigen::Vector3d(0.35, -0.05, 0.0);
  return s;
}

TEST(SceneGraspLabels, CollisionsValidityAndGrs) {
  LabelScene s = MakeLabelScene();
  SceneGraspLabels out = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid);
  ASSERT_EQ(out.grasps.size(), 3u);
  EXPECT_TRUE(out.grasps[0].valid);
  EXPECT_NEAR(out.grasps[0].grs_N, 40.0, 1e-9);  // gravity along +z_H for the top grasp
  EXPECT_LT((out.grasps[0].X_WH.translation() - Eigen::Vector3d(0.5, 0.1, 0.08)).norm(), 1e-12);
  EXPECT_FALSE(out.grasps[1].valid) << "the side grasp's fingers go into the table";
  EXPECT_FALSE(out.grasps[2].valid) << "not held";
  EXPECT_EQ(out.grasps[2].grs_N, 0.0);
  EXPECT_EQ(out.stats.colliding, 1);
  EXPECT_EQ(out.stats.not_held, 1);
  EXPECT_EQ(out.stats.valid, 1);
  EXPECT_EQ(out.stats.too_weak, 0);

  // A target heavier than the grasp's GRS (40 N) is not validly held.
  s.scene.objects[0].descriptor.mass_kg = 5.0;
  out = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid);
  EXPECT_FALSE(out.grasps[0].valid);
  EXPECT_EQ(out.stats.too_weak, 2);  // the top grasp (40 N) and the side grasp (10 N along gravity)
  s.scene.objects[0].descriptor.mass_kg = 0.5;

  // A neighbour standing right beside the box, in the open fingers' way (closing axis x).
  twin::SceneObject neighbour;
  neighbour.p_WO_m = Eigen::Vector3d(0.5 + 0.025 + 0.012 + 0.025, 0.1, 0.0);
  s.scene.objects.push_back(neighbour);
  s.meshes.push_back(BoxMesh());
  out = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid);
  EXPECT_FALSE(out.grasps[0].valid) << "the open finger hits the neighbour";
  // Far away, it does not matter.
  s.scene.objects[1].p_WO_m.x() = 0.7;
  out = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid);
  EXPECT_TRUE(out.grasps[0].valid);
  // The target turned over on its side, the top grasp now points sideways: GRS changes.
  s.scene.objects[0].R_WO = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX());
  s.scene.objects[0].p_WO_m.z() = 0.03;
  out = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid);
  // z_H is now +y_W, y_H stays x_W, so x_H = +z_W and gravity lies along -x_H.
  EXPECT_NEAR(out.grasps[0].grs_N, 11.0, 1e-9);
}

TEST(SceneGraspLabels, NegativesAwayFromValidGrasps) {
  const LabelScene s = MakeLabelScene();
  SceneGraspLabelOptions options;
  options.seed = 3;
  const SceneGraspLabels out = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid, options);
  EXPECT_EQ(out.negatives_W_m.size(), 16u);  // max(16, 2 x 3 grasps)
  const Eigen::Vector3d p_valid = out.grasps[0].X_WH.translation();
  for (const Eigen::Vector3d& n : out.negatives_W_m) {
    EXPECT_GT((n - p_valid).norm(), 2 * s.grid.voxel_m);
    const Eigen::Vector3d v = (n - s.grid.origin_W_m) / s.grid.voxel_m;
    for (int a = 0; a < 3; ++a) {
      EXPECT_GT(v[a], 0.0);
      EXPECT_LT(v[a], 40.0);
      EXPECT_NEAR(v[a] - std::floor(v[a]), 0.5, 1e-6) << "a voxel centre";
    }
  }
  // Deterministic from the seed, different for another seed.
  const SceneGraspLabels again = LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid, options);
  EXPECT_EQ(again.negatives_W_m, out.negatives_W_m);
  options.seed = 4;
  EXPECT_NE(LabelSceneGrasps(s.scene, s.meshes, 0, s.labels, s.grid, options).negatives_W_m, out.negatives_W_m);
}

}  // namespace
}  // namespace twinpick::planner::grasp
