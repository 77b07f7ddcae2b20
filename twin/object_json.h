#pragma once
// Object descriptors as JSON: the one place that reads and checks their fields, shared by
// the catalog, single-object descriptor files and scene files.
#include <string>

#include <nlohmann/json.hpp>

#include "twin/object_catalog.h"

namespace twinpick::twin {

// Read a descriptor from j. `source` names the file, `field_prefix` the path of j inside it
// (e.g. "objects[2]."). A relative mesh path is resolved against base_dir. Fields and ranges:
//   name      string [A-Za-z0-9_-], 1..64 chars (default: default_name)
//   category  string (default "user")
//   mesh      string, required; the file must exist
//   scale     number in [1e-5, 100] (default 1)
//   mass_kg   number in (0, 5], required
//   friction  number in (0, 2] (default 0.8)
//   upright_axis  3 finite numbers with norm in [0.999, 1.001] (default [0, 0, 1])
//   collision_boxes  optional array of at most kMaxCollisionBoxes {centre_m: 3 numbers in
//             [-1, 1], half_size_m: 3 numbers in (0, 0.5]} in the object frame [m]
//   collide_as_hull  optional boolean (default false): a hollow mesh collides as its convex
//             hull instead of its convex pieces (twin/hollow_pieces.h)
// Throws InputError(source, field, allowed range).
ObjectDescriptor ParseObjectDescriptor(const nlohmann::json& j, const std::string& source,
                                       const std::string& field_prefix, const std::string& base_dir,
                                       const std::string& default_name);

// The descriptor's collision boxes as the JSON array ParseObjectDescriptor reads.
nlohmann::ordered_json CollisionBoxesJson(const std::vector<CollisionBox>& boxes);

// A required finite number in [lo, hi] (open ends when lo_open / hi_open).
double JsonNumberInRange(const nlohmann::json& j, const std::string& key, double lo, double hi,
                         bool lo_open, bool hi_open, const std::string& source,
                         const std::string& field_prefix);

// A required array of n finite numbers.
std::vector<double> JsonNumberArray(const nlohmann::json& j, const std::string& key, size_t n,
                                    const std::string& source, const std::string& field_prefix);

// A required JSON member (throws "missing field" when absent).
const nlohmann::json& JsonRequired(const nlohmann::json& j, const std::string& key,
                                   const std::string& source, const std::string& field_prefix);

// Read a JSON file; throws InputError when missing or malformed.
nlohmann::json ReadJsonFile(const std::string& path);

}  // namespace twinpick::twin
