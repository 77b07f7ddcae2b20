#include "twin/object_catalog.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/mesh_io.h"
#include "twin/object_json.h"

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

std::string Range(double lo, double hi, bool lo_open, bool hi_open) {
  std::ostringstream s;
  s << (lo_open ? "(" : "[") << lo << ", " << hi << (hi_open ? ")" : "]");
  return s.str();
}

bool ValidName(const std::string& name) {
  if (name.empty() || name.size() > 64) return false;
  for (char c : name) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') ||
                    c == '_' || c == '-';
    if (!ok) return false;
  }
  return true;
}

// An absolute, lexically normal path (relative ones taken against base_dir).
std::string ResolvePath(const std::string& path, const std::string& base_dir) {
  fs::path p(path);
  if (p.is_relative()) p = fs::path(base_dir) / p;
  return fs::absolute(p).lexically_normal().string();
}

// Read one list of the catalog ("train" or "eval").
std::vector<ObjectDescriptor> ReadCatalogList(const json& root, const std::string& key,
                                              const std::string& source, const std::string& base_dir) {
  const json& list = JsonRequired(root, key, source, "");
  if (!list.is_array()) throw InputError(source, key, "must be an array of object descriptors");
  std::vector<ObjectDescriptor> out;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string prefix = key + "[" + std::to_string(i) + "].";
    out.push_back(ParseObjectDescriptor(list[i], source, prefix, base_dir, ""));
  }
  return out;
}

// "collision_boxes": [{centre_m, half_size_m}, ...] (object frame, metres).
std::vector<CollisionBox> ParseCollisionBoxes(const json& list, const std::string& source,
                                              const std::string& field_prefix) {
  const std::string key = field_prefix + "collision_boxes";
  if (!list.is_array() || list.empty() || list.size() > static_cast<size_t>(kMaxCollisionBoxes))
    throw InputError(source, key, "must be an array of 1.." + std::to_string(kMaxCollisionBoxes) +
                                      " boxes {\"centre_m\": [x, y, z], \"half_size_m\": [hx, hy, hz]}");
  std::vector<CollisionBox> boxes;
  for (size_t i = 0; i < list.size(); ++i) {
    const std::string prefix = key + "[" + std::to_string(i) + "].";
    if (!list[i].is_object()) throw InputError(source, key + "[" + std::to_string(i) + "]", "must be a JSON object");
    const auto c = JsonNumberArray(list[i], "centre_m", 3, source, prefix);
    const auto h = JsonNumberArray(list[i], "half_size_m", 3, source, prefix);
    CollisionBox b;
    for (int k = 0; k < 3; ++k) {
      if (std::abs(c[k]) > 1.0)
        throw InputError(source, prefix + "centre_m[" + std::to_string(k) + "]", "outside the allowed range [-1, 1] m");
      if (!(h[k] > 0.0 && h[k] <= 0.5))
        throw InputError(source, prefix + "half_size_m[" + std::to_string(k) + "]", "outside the allowed range (0, 0.5] m");
      b.centre_O_m[k] = c[k];
      b.half_size_m[k] = h[k];
    }
    boxes.push_back(b);
  }
  return boxes;
}

}  // namespace

const json& JsonRequired(const json& j, const std::string& key, const std::string& source,
                         const std::string& field_prefix) {
  if (!j.is_object()) throw InputError(source, field_prefix + key, "parent is not a JSON object");
  const auto it = j.find(key);
  if (it == j.end()) throw InputError(source, field_prefix + key, "missing field");
  return *it;
}

double JsonNumberInRange(const json& j, const std::string& key, double lo, double hi, bool lo_open,
                         bool hi_open, const std::string& source, const std::string& field_prefix) {
  const json& v = JsonRequired(j, key, source, field_prefix);
  const std::string range = Range(lo, hi, lo_open, hi_open);
  if (!v.is_number())
    throw InputError(source, field_prefix + key, "must be a finite number in " + range +
                                                     " (NaN is stored as null)");
  const double x = v.get<double>();
  const bool in = std::isfinite(x) && (lo_open ? x > lo : x >= lo) && (hi_open ? x < hi : x <= hi);
  if (!in) {
    std::ostringstream s;
    s << "value " << x << " outside the allowed range " << range;
    throw InputError(source, field_prefix + key, s.str());
  }
  return x;
}

std::vector<double> JsonNumberArray(const json& j, const std::string& key, size_t n,
                                    const std::string& source, const std::string& field_prefix) {
  const json& v = JsonRequired(j, key, source, field_prefix);
  const std::string what = "must be an array of " + std::to_string(n) + " finite numbers";
  if (!v.is_array() || v.size() != n) throw InputError(source, field_prefix + key, what);
  std::vector<double> out;
  for (size_t i = 0; i < n; ++i) {
    if (!v[i].is_number() || !std::isfinite(v[i].get<double>()))
      throw InputError(source, field_prefix + key + "[" + std::to_string(i) + "]",
                       what + " (NaN is stored as null)");
    out.push_back(v[i].get<double>());
  }
  return out;
}

json ReadJsonFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "file not found or unreadable");
  try {
    return json::parse(in);
  } catch (const json::parse_error& e) {
    throw InputError(path, "", std::string("malformed JSON: ") + e.what());
  }
}

ObjectDescriptor ParseObjectDescriptor(const json& j, const std::string& source,
                                       const std::string& field_prefix, const std::string& base_dir,
                                       const std::string& default_name) {
  if (!j.is_object()) throw InputError(source, field_prefix, "must be a JSON object");
  ObjectDescriptor d;
  // Name and category: optional strings.
  d.name = default_name;
  if (j.contains("name")) {
    if (!j["name"].is_string()) throw InputError(source, field_prefix + "name", "must be a string");
    d.name = j["name"].get<std::string>();
  }
  if (!ValidName(d.name))
    throw InputError(source, field_prefix + "name", "must be 1..64 characters of [A-Za-z0-9_-], got '" +
                                                        d.name + "'");
  d.category = "user";
  if (j.contains("category")) {
    if (!j["category"].is_string() || j["category"].get<std::string>().empty())
      throw InputError(source, field_prefix + "category", "must be a non-empty string");
    d.category = j["category"].get<std::string>();
  }
  // Mesh: required, must exist.
  const json& mesh = JsonRequired(j, "mesh", source, field_prefix);
  if (!mesh.is_string() || mesh.get<std::string>().empty())
    throw InputError(source, field_prefix + "mesh", "must be a path to an OBJ, STL or PLY file");
  d.mesh_path = ResolvePath(mesh.get<std::string>(), base_dir);
  if (!fs::is_regular_file(d.mesh_path))
    throw InputError(source, field_prefix + "mesh", "mesh file not found: " + d.mesh_path);
  // Numbers with their ranges.
  d.scale = j.contains("scale") ? JsonNumberInRange(j, "scale", 1e-5, 100.0, false, false, source, field_prefix) : 1.0;
  d.mass_kg = JsonNumberInRange(j, "mass_kg", 0.0, 5.0, true, false, source, field_prefix);
  d.friction = j.contains("friction") ? JsonNumberInRange(j, "friction", 0.0, 2.0, true, false, source, field_prefix) : 0.8;
  if (j.contains("upright_axis")) {
    const auto a = JsonNumberArray(j, "upright_axis", 3, source, field_prefix);
    d.upright_axis_O = Eigen::Vector3d(a[0], a[1], a[2]);
    if (std::abs(d.upright_axis_O.norm() - 1.0) > 1e-3)
      throw InputError(source, field_prefix + "upright_axis", "must be a unit vector (norm in [0.999, 1.001])");
  }
  if (j.contains("collision_boxes")) d.collision_boxes = ParseCollisionBoxes(j["collision_boxes"], source, field_prefix);
  if (j.contains("collide_as_hull")) {
    if (!j["collide_as_hull"].is_boolean())
      throw InputError(source, field_prefix + "collide_as_hull", "must be true or false");
    d.collide_as_hull = j["collide_as_hull"].get<bool>();
  }
  return d;
}

nlohmann::ordered_json CollisionBoxesJson(const std::vector<CollisionBox>& boxes) {
  nlohmann::ordered_json out = nlohmann::ordered_json::array();
  for (const CollisionBox& b : boxes)
    out.push_back({{"centre_m", {b.centre_O_m.x(), b.centre_O_m.y(), b.centre_O_m.z()}},
                   {"half_size_m", {b.half_size_m.x(), b.half_size_m.y(), b.half_size_m.z()}}});
  return out;
}

ObjectCatalog LoadObjectCatalog(const std::string& catalog_path) {
  const json root = ReadJsonFile(catalog_path);
  // Header check, then both lists with paths resolved against the catalog's folder.
  const json& schema = JsonRequired(root, "schema", catalog_path, "");
  if (schema != "twinpick.object_catalog")
    throw InputError(catalog_path, "schema", "must be \"twinpick.object_catalog\"");
  const json& version = JsonRequired(root, "version", catalog_path, "");
  if (version != 1) throw InputError(catalog_path, "version", "unsupported version (allowed: 1)");
  const std::string base = fs::path(catalog_path).parent_path().string();
  ObjectCatalog catalog;
  catalog.train = ReadCatalogList(root, "train", catalog_path, base.empty() ? "." : base);
  catalog.eval = ReadCatalogList(root, "eval", catalog_path, base.empty() ? "." : base);
  return catalog;
}

TriangleMesh LoadObjectMesh(const ObjectDescriptor& descriptor) {
  return ReadMeshFile(descriptor.mesh_path, descriptor.scale);
}

ObjectDescriptor LoadObjectDescriptor(const std::string& path) {
  const json root = ReadJsonFile(path);
  const fs::path p(path);
  const std::string base = p.parent_path().empty() ? "." : p.parent_path().string();
  return ParseObjectDescriptor(root, path, "", base, p.stem().string());
}

ObjectCatalog LoadObjectsArgument(const std::string& path, const std::string& flag) {
  if (path.empty()) return LoadObjectCatalog(AssetsDir() + "/objects/catalog.json");
  std::error_code ec;
  if (!fs::exists(path, ec)) throw InputError(path, flag, "no such catalog file or mesh folder");
  if (!fs::is_directory(path, ec)) return LoadObjectCatalog(path);
  // A folder of meshes: sorted by name, each with its descriptor beside it.
  std::vector<fs::path> meshes;
  for (const auto& e : fs::directory_iterator(path, ec)) {
    std::string ext = e.path().extension().string();
    for (char& c : ext) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
    if (e.is_regular_file() && (ext == ".obj" || ext == ".stl" || ext == ".ply")) meshes.push_back(e.path());
  }
  if (ec) throw InputError(path, flag, "cannot read folder: " + ec.message());
  std::sort(meshes.begin(), meshes.end());
  if (meshes.empty()) throw InputError(path, flag, "folder holds no .obj, .stl or .ply mesh");
  ObjectCatalog catalog;
  for (const fs::path& mesh : meshes) {
    const fs::path descriptor = fs::path(mesh).replace_extension(".json");
    if (!fs::is_regular_file(descriptor))
      throw InputError(descriptor.string(), "mass_kg",
                       "missing descriptor for " + mesh.filename().string() +
                           ": write {\"mass_kg\": <kg in (0, 5]>} (optional: friction, scale, upright_axis)");
    json j = ReadJsonFile(descriptor.string());
    if (j.is_object() && !j.contains("mesh")) j["mesh"] = mesh.filename().string();
    catalog.train.push_back(ParseObjectDescriptor(j, descriptor.string(), "", mesh.parent_path().string(),
                                                  mesh.stem().string()));
  }
  catalog.eval = catalog.train;
  return catalog;
}

}  // namespace twinpick::twin
