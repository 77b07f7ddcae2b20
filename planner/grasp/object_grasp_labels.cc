#include "planner/grasp/object_grasp_labels.h"

#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "planner/grasp/antipodal_sampler.h"
#include "planner/grasp/grasp_feasibility.h"
#include "planner/grasp/gripper_boxes.h"
#include "planner/grasp/mesh_bvh.h"
#include "twin/atomic_file.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
constexpr char kSchema[] = "twinpick.object_grasp_labels";
constexpr int kVersion = 1;

// A per-object sampler seed: the run seed mixed with the object's name (FNV-1a).
std::uint64_t ObjectSeed(std::uint64_t seed, const std::string& name) {
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : name) h = (h ^ c) * 1099511628211ULL;
  return h ^ (seed * 0x9E3779B97F4A7C15ULL + 0x632BE59BD9B4E019ULL);
}

// Volume centroid of a closed mesh (signed tetrahedra); the vertex mean when the volume vanishes.
Eigen::Vector3d MeshCentroid(const MeshW& mesh) {
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices_W[f[0]];
    const Eigen::Vector3d& b = mesh.vertices_W[f[1]];
    const Eigen::Vector3d& c = mesh.vertices_W[f[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  if (std::abs(volume) > 1e-9) return moment / volume;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& p : mesh.vertices_W) mean += p;
  return mean / std::max<size_t>(1, mesh.vertices_W.size());
}

// How far the hand may go deeper along +z_H (power mode) without a gripper box hitting the
// object or reaching below the resting plane; 0 when not even min_depth_m fits.
double PowerDepth(const TriangleBvh& bvh, const Eigen::Isometry3d& X_UH, double width_m, double table_z_m,
                  const ObjectGraspLabelOptions& options, std::vector<int>* scratch) {
  const GripperGeometry gripper;
  const AntipodalOptions sampler;
  const auto boxes = GripperBoxes(gripper, width_m, sampler.contact_slack_m);
  for (double depth = options.power_depth_m; depth >= options.min_power_depth_m - 1e-12; depth -= 0.002) {
    Eigen::Isometry3d X = X_UH;
    X.translation() += X_UH.rotation().col(2) * depth;
    if (LowestCornerZ(boxes, X) < table_z_m + options.table_clearance_m) continue;
    if (!HandBoxesHitMesh(bvh, boxes, X, scratch)) return depth;
  }
  return 0.0;
}

ObjectGrasp Label(const Eigen::Isometry3d& X_OH, double width_m, GraspMode mode,
                  const twin::GraspSimulationResult& r) {
  ObjectGrasp g;
  g.X_OH = X_OH;
  g.width_m = width_m;
  g.mode = mode;
  g.held = r.status == twin::GraspSimStatus::kHeld;
  g.rejection_force_N = r.rejection_force_N;
  return g;
}

double Number(const json& j, const char* key, const std::string& path, const std::string& field) {
  if (!j.contains(key) || !j.at(key).is_number()) throw twinpick::InputError(path, field + key, "missing or not a number");
  const double v = j.at(key).get<double>();
  if (!std::isfinite(v)) throw twinpick::InputError(path, field + key, "non-finite");
  return v;
}

}  // namespace

bool ObjectGraspLabelOptions::IsValid(std::string* why) const {
  auto fail = [why](const char* text) {
    if (why) *why = text;
    return false;
  };
  if (num_candidates < 1 || num_candidates > 256) return fail("num_candidates must be in 1..256");
  if (!(power_depth_m >= 0.0 && power_depth_m <= 0.05)) return fail("power_depth_m must be in [0, 0.05] m");
  if (!(min_power_depth_m > 0.0 && min_power_depth_m <= 0.05)) return fail("min_power_depth_m must be in (0, 0.05] m");
  if (!(table_clearance_m >= 0.0 && table_clearance_m <= 0.05)) return fail("table_clearance_m must be in [0, 0.05] m");
  return simulation.IsValid(why);
}

ObjectGraspLabels ComputeObjectGraspLabels(const twin::ObjectDescriptor& object, const std::string& mjcf_dir,
                                           std::uint64_t seed, const ObjectGraspLabelOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError("object grasp label options", "", why);
  const auto t0 = std::chrono::steady_clock::now();
  const twin::TriangleMesh mesh_O = twin::LoadObjectMesh(object);
  // Upright frame U: the upright axis along z, the resting plane at the lowest vertex.
  const Eigen::Quaterniond R_UO =
      Eigen::Quaterniond::FromTwoVectors(object.upright_axis_O.normalized(), Eigen::Vector3d::UnitZ());
  MeshW mesh_U;
  mesh_U.faces = mesh_O.faces;
  double table_z_m = 1e300;
  for (const Eigen::Vector3d& v : mesh_O.vertices_m) {
    mesh_U.vertices_W.push_back(R_UO * v);
    table_z_m = std::min(table_z_m, mesh_U.vertices_W.back().z());
  }
  // Antipodal candidates, ranked; take num_candidates spread over the ranking (good and poor ones).
  AntipodalOptions sampler;
  sampler.table_z_m = table_z_m;
  sampler.seed = ObjectSeed(seed, object.name);
  sampler.max_candidates = std::max(96, options.num_candidates);
  sampler.max_pad_offset_m = 0.010;  // low objects: contacts toward the fingertips (issue 12)
  const std::vector<GraspCandidate> all = SampleAntipodalGrasps(mesh_U, MeshCentroid(mesh_U), GripperGeometry{}, sampler);
  std::vector<const GraspCandidate*> chosen;
  const int n = std::min<int>(options.num_candidates, static_cast<int>(all.size()));
  for (int k = 0; k < n; ++k) chosen.push_back(&all[static_cast<size_t>(k) * all.size() / n]);
  // Simulate both modes.
  ObjectGraspLabels labels;
  labels.object_name = object.name;
  labels.seed = seed;
  labels.num_candidates = options.num_candidates;
  if (!chosen.empty()) {
    twin::ObjectGraspSimulator sim(object, mesh_O, mjcf_dir, options.simulation);
    const TriangleBvh bvh(mesh_U);
    std::vector<int> scratch;
    const Eigen::Isometry3d X_OU(R_UO.inverse());
    for (const GraspCandidate* c : chosen) {
      const Eigen::Isometry3d X_OH = X_OU * c->X_WH;
      labels.grasps.push_back(Label(X_OH, c->width_m, GraspMode::kPrecision, sim.Simulate(X_OH, c->width_m)));
      const double depth = PowerDepth(bvh, c->X_WH, c->width_m, table_z_m, options, &scratch);
      if (depth <= 0.0) continue;
      Eigen::Isometry3d X_OH_power = X_OH;
      X_OH_power.translation() += X_OH.rotation().col(2) * depth;
      labels.grasps.push_back(
          Label(X_OH_power, c->width_m, GraspMode::kPower, sim.Simulate(X_OH_power, c->width_m)));
    }
  }
  labels.compute_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return labels;
}

void SaveObjectGraspLabels(const ObjectGraspLabels& labels, const std::string& path) {
  json j;
  j["schema"] = kSchema;
  j["version"] = kVersion;
  j["object"] = labels.object_name;
  j["seed"] = labels.seed;
  j["num_candidates"] = labels.num_candidates;
  j["compute_s"] = labels.compute_s;
  j["grasps"] = json::array();
  for (const ObjectGrasp& g : labels.grasps) {
    const Eigen::Quaterniond q(g.X_OH.rotation());
    const Eigen::Vector3d p = g.X_OH.translation();
    j["grasps"].push_back({{"p_OH_m", {p.x(), p.y(), p.z()}},
                           {"q_OH_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                           {"width_m", g.width_m},
                           {"mode", g.mode == GraspMode::kPower ? "power" : "precision"},
                           {"held", g.held},
                           {"rejection_force_N", g.rejection_force_N}});
  }
  twin::WriteFileAtomic(path, j.dump(1) + "\n");
}

ObjectGraspLabels LoadObjectGraspLabels(const std::string& path) {
  std::ifstream in(path);
  if (!in) throw twinpick::InputError(path, "", "cannot open the object grasp labels");
  json j;
  try {
    in >> j;
  } catch (const json::exception& e) {
    throw twinpick::InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object() || j.value("schema", "") != kSchema) throw twinpick::InputError(path, "schema", std::string("must be \"") + kSchema + "\"");
  if (!j.contains("version") || !j["version"].is_number_integer() || j["version"].get<int>() != kVersion)
    throw twinpick::InputError(path, "version", "must be 1");
  ObjectGraspLabels labels;
  if (!j.contains("object") || !j["object"].is_string()) throw twinpick::InputError(path, "object", "missing name");
  labels.object_name = j["object"].get<std::string>();
  if (!j.contains("seed") || !j["seed"].is_number_unsigned()) throw twinpick::InputError(path, "seed", "must be an unsigned integer");
  labels.seed = j["seed"].get<std::uint64_t>();
  labels.num_candidates = static_cast<int>(Number(j, "num_candidates", path, ""));
  labels.compute_s = Number(j, "compute_s", path, "");
  if (!j.contains("grasps") || !j["grasps"].is_array()) throw twinpick::InputError(path, "grasps", "must be an array");
  for (size_t i = 0; i < j["grasps"].size(); ++i) {
    const json& g = j["grasps"][i];
    const std::string field = "grasps[" + std::to_string(i) + "].";
    ObjectGrasp out;
    auto vec = [&](const char* key, size_t n) {
      if (!g.contains(key) || !g[key].is_array() || g[key].size() != n)
        throw twinpick::InputError(path, field + key, "must be an array of " + std::to_string(n) + " numbers");
      std::vector<double> v;
      for (const json& x : g[key]) {
        if (!x.is_number() || !std::isfinite(x.get<double>())) throw twinpick::InputError(path, field + key, "non-finite");
        v.push_back(x.get<double>());
      }
      return v;
    };
    const std::vector<double> p = vec("p_OH_m", 3), q = vec("q_OH_wxyz", 4), f = vec("rejection_force_N", 6);
    const Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
    if (std::abs(quat.norm() - 1.0) > 1e-6) throw twinpick::InputError(path, field + "q_OH_wxyz", "not a unit quaternion");
    out.X_OH.linear() = quat.toRotationMatrix();
    out.X_OH.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
    out.width_m = Number(g, "width_m", path, field);
    const std::string mode = g.value("mode", "");
    if (mode != "power" && mode != "precision") throw twinpick::InputError(path, field + "mode", "must be precision or power");
    out.mode = mode == "power" ? GraspMode::kPower : GraspMode::kPrecision;
    if (!g.contains("held") || !g["held"].is_boolean()) throw twinpick::InputError(path, field + "held", "must be true or false");
    out.held = g["held"].get<bool>();
    for (int k = 0; k < twin::kNumDisturbanceDirections; ++k) {
      if (f[k] < 0.0) throw twinpick::InputError(path, field + "rejection_force_N", "must be >= 0");
      out.rejection_force_N[k] = f[k];
    }
    labels.grasps.push_back(out);
  }
  return labels;
}

ObjectGraspLabels CachedObjectGraspLabels(const twin::ObjectDescriptor& object, const std::string& cache_dir,
                                          const std::string& mjcf_dir, std::uint64_t seed,
                                          const ObjectGraspLabelOptions& options, bool* computed) {
  const std::string path = (fs::path(cache_dir) / (object.name + ".json")).string();
  if (fs::exists(path)) {
    const ObjectGraspLabels cached = LoadObjectGraspLabels(path);
    if (cached.object_name == object.name && cached.seed == seed && cached.num_candidates == options.num_candidates) {
      if (computed) *computed = false;
      return cached;
    }
  }
  ObjectGraspLabels labels = ComputeObjectGraspLabels(object, mjcf_dir, seed, options);
  std::error_code ec;
  fs::create_directories(cache_dir, ec);
  SaveObjectGraspLabels(labels, path);
  if (computed) *computed = true;
  // Read back, so that a fresh computation and a cache hit give bit-identical labels.
  return LoadObjectGraspLabels(path);
}

}  // namespace twinpick::planner::grasp
