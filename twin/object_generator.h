#pragma once
// Procedural household objects (bottles, cans, boxes, jars, mugs, cups, bowls, cartons):
// closed triangle meshes with real sizes and masses, deterministic from fixed seeds.
// Object frame: origin at the centre of the base, +Z up in the natural resting pose.
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "twin/object_catalog.h"

namespace twinpick::twin {

// One generated object: its descriptor (mesh_path relative to the catalog folder), its
// mesh in metres, and its bounding-box size [m].
struct GeneratedObject {
  ObjectDescriptor descriptor;
  TriangleMesh mesh;
  Eigen::Vector3d size_m = Eigen::Vector3d::Zero();
  std::string split;  // "train" or "eval"
};

// The object families, in generation order.
const std::vector<std::string>& ObjectCategories();

// How many shapes per family each split gets (6 train, 2 eval: 48 + 16 shapes).
inline constexpr int kTrainShapesPerCategory = 6;
inline constexpr int kEvalShapesPerCategory = 2;

// Generate one shape of a family from a seed (same seed, same mesh, bit for bit).
// `index` (1-based) only numbers the name; eval shapes get the "eval_" prefix.
GeneratedObject GenerateObject(const std::string& category, int index, bool eval,
                               std::uint64_t seed);

// All shipped shapes: every family, train then eval, from the fixed seed table.
std::vector<GeneratedObject> GenerateObjectSet();

// Write <out_dir>/train/*.obj, <out_dir>/eval/*.obj and <out_dir>/catalog.json, each file
// atomically (temporary name, then rename); the catalog goes last. `progress` gets one line
// per file. Throws InputError(out_dir, ...) when the folder cannot be created or written.
void WriteObjectAssets(const std::string& out_dir,
                       const std::function<void(const std::string&)>& progress = {});

}  // namespace twinpick::twin
