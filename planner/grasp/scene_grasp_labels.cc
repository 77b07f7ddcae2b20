#include "planner/grasp/scene_grasp_labels.h"

#include <algorithm>
#include <cmath>
#include <memory>
#include <random>

#include "planner/grasp/grasp_feasibility.h"
#include "planner/grasp/gripper_boxes.h"
#include "planner/grasp/mesh_bvh.h"
#include "planner/grasp/surface_sampler.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

// A box obstacle as 12 world triangles.
MeshW BoxMeshW(const twin::Obstacle& box) {
  MeshW mesh;
  for (int i = 0; i < 8; ++i) {
    const Eigen::Vector3d s((i & 1) ? 1 : -1, (i & 2) ? 1 : -1, (i & 4) ? 1 : -1);
    mesh.vertices_W.push_back(box.p_W_m + s.cwiseProduct(box.half_size_m));
  }
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) mesh.faces.emplace_back(t[0], t[1], t[2]);
  return mesh;
}

// The hand's swept volume while it closes from open_width to the contact width: each finger
// from the contact plane (plus the sampler's contact slack) out to its outer face when open,
// and the palm (planner/grasp/gripper_boxes.h gives the boxes at one opening).
std::array<HandBox, 3> SweptHandBoxes(double width_m, double open_width_m) {
  const GripperGeometry g;
  const AntipodalOptions sampler;
  std::array<HandBox, 3> boxes = GripperBoxes(g, width_m, sampler.contact_slack_m);
  const double y_in = 0.5 * width_m + sampler.contact_slack_m;
  const double y_out = 0.5 * std::max(open_width_m, width_m) + g.finger_thickness_m;
  for (int side = 0; side < 2; ++side) {
    const double sign = side == 0 ? 1.0 : -1.0;
    boxes[side].centre_H.y() = sign * 0.5 * (y_in + y_out);
    boxes[side].half_H.y() = 0.5 * std::max(0.0, y_out - y_in);
  }
  return boxes;
}

}  // namespace

double GravityRejectionScore(const std::array<double, twin::kNumDisturbanceDirections>& rejection_force_N,
                             const Eigen::Matrix3d& R_WH, const Eigen::Vector3d& gravity_dir_W) {
  // u: gravity in the hand frame; weight of direction d_i = max(0, u . d_i)^2 (sum 1).
  const Eigen::Vector3d u_H = R_WH.transpose() * gravity_dir_W.normalized();
  double grs_N = 0.0;
  for (int i = 0; i < twin::kNumDisturbanceDirections; ++i) {
    const double c = std::max(0.0, u_H.dot(twin::DisturbanceDirection_H(i)));
    grs_N += c * c * rejection_force_N[i];
  }
  return grs_N;
}

bool SceneGraspLabelOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (!std::isfinite(table_z_m)) return fail("table_z_m must be finite");
  if (!(gravity_mps2 >= 0.0 && gravity_mps2 <= 100.0)) return fail("gravity_mps2 must be in [0, 100] m/s^2");
  if (!(table_clearance_m >= 0.0 && table_clearance_m < 0.05)) return fail("table_clearance_m must be in [0, 0.05) m");
  if (!(open_width_m > 0.0 && open_width_m <= 0.2)) return fail("open_width_m must be in (0, 0.2] m");
  if (negatives_per_grasp < 0 || negatives_per_grasp > 100) return fail("negatives_per_grasp must be in 0..100");
  if (min_negatives < 0 || min_negatives > 100000) return fail("min_negatives must be in 0..100000");
  if (!(negative_clearance_voxels >= 0.0 && negative_clearance_voxels <= 20.0))
    return fail("negative_clearance_voxels must be in [0, 20]");
  return true;
}

SceneGraspLabels LabelSceneGrasps(const twin::Scene& scene, const std::vector<twin::TriangleMesh>& meshes_O,
                                  int target_index, const ObjectGraspLabels& target_labels,
                                  const perception::TsdfGrid& grid, const SceneGraspLabelOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError("scene grasp label options", "", why);
  if (meshes_O.size() != scene.objects.size())
    throw twinpick::InputError("scene grasp labels", "meshes_O", "one mesh per scene object expected");
  if (target_index < 0 || target_index >= static_cast<int>(scene.objects.size()))
    throw twinpick::InputError("scene grasp labels", "target_index", "out of range");
  // Every object (the target included) and obstacle as a world-frame BVH.
  std::vector<std::unique_ptr<TriangleBvh>> solids;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const twin::SceneObject& o = scene.objects[i];
    MeshW mesh;
    mesh.faces = meshes_O[i].faces;
    for (const Eigen::Vector3d& v : meshes_O[i].vertices_m) mesh.vertices_W.push_back(o.R_WO * v + o.p_WO_m);
    solids.push_back(std::make_unique<TriangleBvh>(mesh));
  }
  for (const twin::Obstacle& b : scene.obstacles) solids.push_back(std::make_unique<TriangleBvh>(BoxMeshW(b)));
  const twin::SceneObject& target = scene.objects[target_index];
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.linear() = target.R_WO.toRotationMatrix();
  X_WO.translation() = target.p_WO_m;

  // Project, test the swept hand, score.
  const double weight_N = target.descriptor.mass_kg * options.gravity_mps2;
  SceneGraspLabels out;
  std::vector<int> scratch;
  for (const ObjectGrasp& g : target_labels.grasps) {
    GraspLabel label;
    label.X_WH = X_WO * g.X_OH;
    label.width_m = g.width_m;
    label.mode = g.mode;
    const auto boxes = SweptHandBoxes(g.width_m, options.open_width_m);
    bool collides = LowestCornerZ(boxes, label.X_WH) < options.table_z_m + options.table_clearance_m;
    for (size_t s = 0; s < solids.size() && !collides; ++s) collides = HandBoxesHitMesh(*solids[s], boxes, label.X_WH, &scratch);
    label.grs_N = g.held ? GravityRejectionScore(g.rejection_force_N, label.X_WH.rotation()) : 0.0;
    const bool strong = label.grs_N >= weight_N;
    label.valid = g.held && strong && !collides;
    ++out.stats.projected;
    if (collides) ++out.stats.colliding;
    if (!g.held) ++out.stats.not_held;
    if (g.held && !strong) ++out.stats.too_weak;
    if (label.valid) ++out.stats.valid;
    out.grasps.push_back(label);
  }

  // Negatives: voxel centres with no valid grasp TCP within the clearance, sampled without repeats.
  std::vector<Eigen::Vector3d> valid_p;
  for (const GraspLabel& g : out.grasps)
    if (g.valid) valid_p.push_back(g.X_WH.translation());
  const double clear_m = options.negative_clearance_voxels * grid.voxel_m;
  std::vector<Eigen::Vector3d> pool;
  for (int i = 0; i < grid.side; ++i)
    for (int j = 0; j < grid.side; ++j)
      for (int k = 0; k < grid.side; ++k) {
        const Eigen::Vector3d c = grid.origin_W_m + (Eigen::Vector3d(i, j, k) + Eigen::Vector3d::Constant(0.5)) * grid.voxel_m;
        bool near = false;
        for (const Eigen::Vector3d& p : valid_p)
          if ((p - c).squaredNorm() <= clear_m * clear_m) {
            near = true;
            break;
          }
        if (!near) pool.push_back(c);
      }
  const size_t want = std::min(pool.size(), static_cast<size_t>(std::max<long>(
                                                options.min_negatives,
                                                static_cast<long>(options.negatives_per_grasp) * out.grasps.size())));
  std::mt19937_64 rng(options.seed * 0x9E3779B97F4A7C15ULL + 17);
  for (size_t n = 0; n < want; ++n) {
    const size_t pick = n + static_cast<size_t>(Uniform01(rng) * (pool.size() - n));
    std::swap(pool[n], pool[std::min(pick, pool.size() - 1)]);
    out.negatives_W_m.push_back(pool[n]);
  }
  return out;
}

}  // namespace twinpick::planner::grasp
