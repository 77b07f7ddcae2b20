#include <cmath>
#include <filesystem>
#include <string>

#include <nlohmann/json.hpp>

#include "twin/atomic_file.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/object_json.h"
#include "twin/scene.h"

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using nlohmann::ordered_json;

constexpr const char* kSchema = "twinpick.scene";
constexpr int kVersion = 1;
constexpr double kWorkspace_m = 2.0;  // |coordinate| bound for positions in the world frame
constexpr size_t kMaxObjects = 32;

std::string AssetsRoot() { return fs::absolute(AssetsDir()).lexically_normal().string(); }

// Mesh path as stored: relative to the assets folder when inside it, absolute otherwise.
std::string StoredMeshPath(const std::string& mesh_path) {
  const fs::path p = fs::absolute(mesh_path).lexically_normal();
  const fs::path rel = p.lexically_relative(AssetsRoot());
  if (!rel.empty() && *rel.begin() != "..") return rel.generic_string();
  return p.string();
}

ordered_json Array(std::initializer_list<double> xs) { return ordered_json(xs); }

Eigen::Vector3d ReadVec3(const json& j, const std::string& key, double bound, const std::string& source,
                         const std::string& prefix) {
  const auto a = JsonNumberArray(j, key, 3, source, prefix);
  for (size_t i = 0; i < 3; ++i) {
    if (std::abs(a[i]) > bound)
      throw InputError(source, prefix + key + "[" + std::to_string(i) + "]",
                       "outside the allowed range [" + std::to_string(-bound) + ", " + std::to_string(bound) + "]");
  }
  return {a[0], a[1], a[2]};
}

}  // namespace

void SaveSceneJson(const Scene& scene, const std::string& path) {
  ordered_json objects = ordered_json::array();
  for (const SceneObject& o : scene.objects) {
    const ObjectDescriptor& d = o.descriptor;
    objects.push_back({{"name", d.name},
                       {"category", d.category},
                       {"mesh", StoredMeshPath(d.mesh_path)},
                       {"scale", d.scale},
                       {"mass_kg", d.mass_kg},
                       {"friction", d.friction},
                       {"upright_axis", Array({d.upright_axis_O.x(), d.upright_axis_O.y(), d.upright_axis_O.z()})},
                       {"p_WO_m", Array({o.p_WO_m.x(), o.p_WO_m.y(), o.p_WO_m.z()})},
                       {"quat_WO_wxyz", Array({o.R_WO.w(), o.R_WO.x(), o.R_WO.y(), o.R_WO.z()})}});
    if (!d.collision_boxes.empty()) objects.back()["collision_boxes"] = CollisionBoxesJson(d.collision_boxes);
    if (d.collide_as_hull) objects.back()["collide_as_hull"] = true;
  }
  ordered_json obstacles = ordered_json::array();
  for (const Obstacle& b : scene.obstacles) {
    obstacles.push_back({{"p_W_m", Array({b.p_W_m.x(), b.p_W_m.y(), b.p_W_m.z()})},
                         {"half_size_m", Array({b.half_size_m.x(), b.half_size_m.y(), b.half_size_m.z()})}});
  }
  const ordered_json root = {
      {"schema", kSchema},
      {"version", kVersion},
      {"scenario", scene.scenario},
      {"seed", scene.seed},
      {"pick_area", {{"centre_W_m", Array({scene.pick_area_centre_W_m.x(), scene.pick_area_centre_W_m.y()})},
                     {"side_m", scene.pick_area_side_m}}},
      {"objects", objects},
      {"obstacles", obstacles},
      {"target_object", scene.target_object},
      {"place_target_W_m", Array({scene.place_target_W_m.x(), scene.place_target_W_m.y(), scene.place_target_W_m.z()})}};
  // NaN and infinity are written as null, which LoadSceneJson rejects.
  WriteFileAtomic(path, root.dump(2) + "\n");
}

Scene LoadSceneJson(const std::string& path) {
  const json root = ReadJsonFile(path);
  // Header.
  const json& schema = JsonRequired(root, "schema", path, "");
  if (schema != kSchema) throw InputError(path, "schema", std::string("must be \"") + kSchema + "\"");
  const json& version = JsonRequired(root, "version", path, "");
  if (!version.is_number_integer() || version.get<int>() != kVersion)
    throw InputError(path, "version", "unsupported version " + version.dump() + " (allowed: 1)");
  Scene scene;
  scene.scenario = static_cast<int>(JsonNumberInRange(root, "scenario", 1, 3, false, false, path, ""));
  const json& scenario = root["scenario"];
  if (!scenario.is_number_integer()) throw InputError(path, "scenario", "must be the integer 1, 2 or 3");
  const json& seed = JsonRequired(root, "seed", path, "");
  if (!seed.is_number_unsigned() && !(seed.is_number_integer() && seed.get<std::int64_t>() >= 0))
    throw InputError(path, "seed", "must be an integer in [0, 2^64 - 1]");
  scene.seed = seed.get<std::uint64_t>();
  // Pick area.
  const json& area = JsonRequired(root, "pick_area", path, "");
  const auto c = JsonNumberArray(area, "centre_W_m", 2, path, "pick_area.");
  for (int i = 0; i < 2; ++i)
    if (std::abs(c[i]) > kWorkspace_m)
      throw InputError(path, "pick_area.centre_W_m[" + std::to_string(i) + "]", "outside the allowed range [-2, 2]");
  scene.pick_area_centre_W_m = Eigen::Vector2d(c[0], c[1]);
  scene.pick_area_side_m = JsonNumberInRange(area, "side_m", 0.0, 1.0, true, false, path, "pick_area.");
  // Objects: descriptor fields plus the pose; relative mesh paths are inside the assets folder.
  const json& objects = JsonRequired(root, "objects", path, "");
  if (!objects.is_array() || objects.empty() || objects.size() > kMaxObjects)
    throw InputError(path, "objects", "must be an array of 1.." + std::to_string(kMaxObjects) + " objects");
  for (size_t i = 0; i < objects.size(); ++i) {
    const std::string prefix = "objects[" + std::to_string(i) + "].";
    SceneObject o;
    o.descriptor = ParseObjectDescriptor(objects[i], path, prefix, AssetsRoot(), "");
    o.p_WO_m = ReadVec3(objects[i], "p_WO_m", kWorkspace_m, path, prefix);
    const auto q = JsonNumberArray(objects[i], "quat_WO_wxyz", 4, path, prefix);
    o.R_WO = Eigen::Quaterniond(q[0], q[1], q[2], q[3]);
    if (std::abs(o.R_WO.norm() - 1.0) > 1e-6)
      throw InputError(path, prefix + "quat_WO_wxyz", "must be a unit quaternion (norm within 1e-6 of 1)");
    scene.objects.push_back(o);
  }
  // Obstacles.
  const json& obstacles = JsonRequired(root, "obstacles", path, "");
  if (!obstacles.is_array()) throw InputError(path, "obstacles", "must be an array");
  for (size_t i = 0; i < obstacles.size(); ++i) {
    const std::string prefix = "obstacles[" + std::to_string(i) + "].";
    Obstacle b;
    b.p_W_m = ReadVec3(obstacles[i], "p_W_m", kWorkspace_m, path, prefix);
    b.half_size_m = ReadVec3(obstacles[i], "half_size_m", 1.0, path, prefix);
    for (int k = 0; k < 3; ++k)
      if (!(b.half_size_m[k] > 0.0))
        throw InputError(path, prefix + "half_size_m[" + std::to_string(k) + "]", "must be in (0, 1] m");
    scene.obstacles.push_back(b);
  }
  // Target and place spot.
  const double n = static_cast<double>(scene.objects.size());
  scene.target_object = static_cast<int>(JsonNumberInRange(root, "target_object", 0, n, false, true, path, ""));
  if (!root["target_object"].is_number_integer())
    throw InputError(path, "target_object", "must be an integer object index");
  scene.place_target_W_m = ReadVec3(root, "place_target_W_m", kWorkspace_m, path, "");
  return scene;
}

}  // namespace twinpick::twin
