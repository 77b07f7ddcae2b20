#include "workflows/validation/perceived_twin.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <map>
#include <set>
#include <tuple>

#include "common/input_error.h"
#include "planner/kinematics/convex_hull.h"
#include "twin/atomic_file.h"
#include "twin/data_paths.h"
#include "twin/given_scene_settle.h"
#include "twin/mesh_build.h"
#include "twin/mesh_io.h"
#include "twin/render/camera_model.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;

// One point per voxel (the first seen), in input order.
std::vector<Eigen::Vector3d> Thin(const std::vector<Eigen::Vector3d>& points, double voxel_m) {
  std::set<std::tuple<long, long, long>> seen;
  std::vector<Eigen::Vector3d> out;
  for (const auto& p : points) {
    const auto key = std::make_tuple(std::lround(std::floor(p.x() / voxel_m)), std::lround(std::floor(p.y() / voxel_m)),
                                     std::lround(std::floor(p.z() / voxel_m)));
    if (seen.insert(key).second) out.push_back(p);
  }
  return out;
}

// The hull of the surface points and their shadows on the table, as a triangle mesh in the
// frame X_WO (vertices X_OW * p).
twin::TriangleMesh CompletedHull(const std::vector<Eigen::Vector3d>& surface_W, double table_z_m,
                                 const Eigen::Isometry3d& X_WO, const std::string& name) {
  std::vector<Eigen::Vector3d> points = surface_W;
  for (const auto& p : surface_W) points.emplace_back(p.x(), p.y(), table_z_m);
  const std::vector<int> faces = planner::kinematics::HullFaces(points, name);  // (3, i, j, k) ...
  // Keep only the hull's vertices, renumbered.
  std::map<int, int> renumber;
  twin::TriangleMesh mesh;
  const Eigen::Isometry3d X_OW = X_WO.inverse();
  for (size_t f = 0; f + 3 < faces.size(); f += 4) {
    Eigen::Vector3i tri;
    for (int k = 0; k < 3; ++k) {
      const int v = faces[f + 1 + k];
      auto it = renumber.find(v);
      if (it == renumber.end()) {
        it = renumber.emplace(v, static_cast<int>(mesh.vertices_m.size())).first;
        mesh.vertices_m.push_back(X_OW * points[static_cast<size_t>(v)]);
      }
      tri[k] = it->second;
    }
    mesh.faces.push_back(tri);
  }
  // Outward winding: each face's normal points away from the hull's centre.
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();
  for (const auto& v : mesh.vertices_m) centre += v / static_cast<double>(mesh.vertices_m.size());
  for (auto& tri : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices_m[tri[0]];
    const Eigen::Vector3d n = (mesh.vertices_m[tri[1]] - a).cross(mesh.vertices_m[tri[2]] - a);
    if (n.dot(a - centre) < 0) std::swap(tri[1], tri[2]);
  }
  return mesh;
}

}  // namespace

void PerceivedTwinOptions::Validate() const {
  if (!(density_kg_m3 >= 50.0 && density_kg_m3 <= 3000.0))
    throw InputError("perceived twin", "density_kg_m3", "must be in [50, 3000] kg/m^3");
  if (!(friction > 0.0 && friction <= 2.0)) throw InputError("perceived twin", "friction", "must be in (0, 2]");
  if (!(voxel_m >= 0.001 && voxel_m <= 0.02)) throw InputError("perceived twin", "voxel_m", "must be in [0.001, 0.02] m");
  if (!(table_band_m >= 0.0 && table_band_m <= 0.02))
    throw InputError("perceived twin", "table_band_m", "must be in [0, 0.02] m");
  if (min_points < 4 || min_points > 10000) throw InputError("perceived twin", "min_points", "must be in [4, 10000]");
}

PerceivedTwin BuildPerceivedTwin(const std::string& frames_dir, int scenario, const std::string& mesh_dir,
                                 const PerceivedTwinOptions& options) {
  options.Validate();
  // What the camera gave: the frame, the target's label and pose estimate; the fixed cell.
  const render::TargetSpec target = render::ReadTargetSpec(frames_dir);
  const render::SensorFrame frame = render::ReadSensorFrameFiles(frames_dir, target.camera);
  render::CheckTargetVisible(frame, target, frames_dir);
  const twin::StaticCell cell = twin::MakeStaticCell(scenario, twin::MjcfDir());
  return BuildPerceivedTwinFromFrame(frame, target, cell, mesh_dir, frames_dir, options);
}

PerceivedTwin BuildPerceivedTwinFromFrame(const render::SensorFrame& frame, const render::TargetSpec& target,
                                          const twin::StaticCell& cell, const std::string& mesh_dir,
                                          const std::string& frames_dir, const PerceivedTwinOptions& options) {
  options.Validate();
  const int scenario = cell.scenario;
  fs::create_directories(mesh_dir);

  PerceivedTwin out;
  out.mesh_dir = mesh_dir;
  twin::Scene& scene = out.scene;
  scene.scenario = scenario;
  scene.pick_area_centre_W_m = cell.pick_area_centre_W_m;
  scene.pick_area_side_m = cell.pick_area_side_m;
  scene.obstacles = cell.obstacles;
  scene.place_target_W_m = cell.place_target_W_m;

  // Every label of the mask, in increasing order.
  std::set<int> labels;
  for (int r = 0; r < frame.mask.rows; ++r)
    for (int c = 0; c < frame.mask.cols; ++c)
      if (const int l = frame.mask.at<unsigned short>(r, c); l != 0) labels.insert(l);
  for (const int label : labels) {
    const bool is_target = label == target.mask_label;
    const std::string name = "perceived_" + std::to_string(label);
    // Surface points above the table band, thinned.
    std::vector<Eigen::Vector3d> surface;
    for (const auto& p : frame.ObjectPointsWorld(label - 1))
      if (p.allFinite() && p.z() > cell.table_top_z_m + options.table_band_m) surface.push_back(p);
    surface = Thin(surface, options.voxel_m);
    if (static_cast<int>(surface.size()) < options.min_points) {
      if (is_target)
        throw InputError(frames_dir, "target.json",
                         "the target (mask label " + std::to_string(label) + ") has " + std::to_string(surface.size()) +
                             " surface points above the table; the perceived twin needs " + std::to_string(options.min_points));
      out.notes.push_back("label " + std::to_string(label) + " left out: " + std::to_string(surface.size()) + " surface points");
      continue;
    }
    // Body frame: the pose estimate for the target; the base centre (on the table) otherwise.
    Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
    if (is_target) {
      X_WO = target.X_WO;
    } else {
      Eigen::Vector3d centre = Eigen::Vector3d::Zero();
      for (const auto& p : surface) centre += p / static_cast<double>(surface.size());
      X_WO.translation() = Eigen::Vector3d(centre.x(), centre.y(), cell.table_top_z_m);
    }
    twin::TriangleMesh mesh;
    try {
      mesh = CompletedHull(surface, cell.table_top_z_m, X_WO, name);
    } catch (const InputError& e) {
      if (is_target) throw InputError(frames_dir, "target.json", std::string("the target's hull: ") + e.what());
      out.notes.push_back("label " + std::to_string(label) + " left out: degenerate hull");
      continue;
    }
    // The body: the hull mesh, mass from its volume, nominal friction.
    const std::string mesh_path = (fs::path(mesh_dir) / (name + ".obj")).string();
    twin::WriteFileAtomic(mesh_path, twin::MeshToObjText(mesh, "perceived twin: " + name + " from " + frames_dir));
    twin::SceneObject o;
    o.descriptor.name = name;
    o.descriptor.category = "perceived";
    o.descriptor.mesh_path = mesh_path;
    o.descriptor.mass_kg = std::clamp(twin::MeshVolume(mesh) * options.density_kg_m3, 0.01, 5.0);
    o.descriptor.friction = options.friction;
    o.descriptor.upright_axis_O = is_target ? target.upright_axis_O : Eigen::Vector3d::UnitZ();
    o.p_WO_m = X_WO.translation();
    o.R_WO = Eigen::Quaterniond(X_WO.rotation());
    if (is_target) scene.target_object = static_cast<int>(scene.objects.size());
    scene.objects.push_back(o);
    out.labels.push_back(label);
  }
  // Rest: the hulls overlap where shadows meet; physics separates and settles them.
  twin::GivenSceneSettleOptions settle;
  settle.max_shift_m = 0.05;
  settle.max_turn_deg = 45.0;
  const twin::GivenSceneSettleReport report = twin::SettleGivenScene(&scene, twin::MjcfDir(), frames_dir, settle);
  for (size_t i = 0; i < report.shift_m.size(); ++i)
    if (report.shift_m[i] > 0.005)
      out.notes.push_back(scene.objects[i].descriptor.name + " moved " + std::to_string(static_cast<int>(1e3 * report.shift_m[i])) +
                          " mm while settling");
  return out;
}

PlanInput ForPerceivedTwin(const PlanInput& input, const PerceivedTwin& twin) {
  PlanInput out = input;
  out.plan.meta.model_hash.clear();
  out.plan.meta.target_object = twin.scene.target_object;
  return out;
}

}  // namespace twinpick::workflows
