#pragma once
// The wide procedural object set (issue 12): 14 families of household objects and parts, far
// more variation per family than the shipped set (twin/object_generator.h), and a train /
// held-out split by *shape parameter*: each family's primary parameter (its aspect ratio or
// size, named in `WideFamilyInfo`) is drawn from the outer 80 % of its range for training and
// from the middle band [0.4, 0.6) of the range for the held-out shapes, so no held-out shape has
// a training twin. Written to assets/objects/wide/ by `twinpick objects --set wide`.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "twin/object_generator.h"

namespace twinpick::twin {

// One family of the wide set.
struct WideFamilyInfo {
  std::string category;
  std::string primary_parameter;  // what the split is made on, e.g. "height / width"
};

const std::vector<WideFamilyInfo>& WideFamilies();

// Shapes per family in each split (16 train, 4 held out: 224 + 56 shapes).
inline constexpr int kWideTrainPerFamily = 16;
inline constexpr int kWideEvalPerFamily = 4;

// The held-out band of the primary parameter, as a fraction of its range.
inline constexpr double kWideHeldOutLow = 0.4;
inline constexpr double kWideHeldOutHigh = 0.6;

// One shape of a wide family from a seed (same seed, same mesh, bit for bit). `u_primary`
// receives the normalised primary parameter in [0, 1) (inside the held-out band exactly when
// `eval`). Throws std::invalid_argument for an unknown category.
GeneratedObject GenerateWideObject(const std::string& category, int index, bool eval,
                                   std::uint64_t seed, double* u_primary = nullptr);

// Every wide shape: all families, train then held out, from the fixed seed table.
std::vector<GeneratedObject> GenerateWideObjectSet();

// Write <out_dir>/train/*.obj, <out_dir>/eval/*.obj and <out_dir>/catalog.json (each entry also
// records "primary_parameter" and its normalised value "u_primary"), atomically, catalog last.
void WriteWideObjectAssets(const std::string& out_dir,
                           const std::function<void(const std::string&)>& progress = {});

}  // namespace twinpick::twin
