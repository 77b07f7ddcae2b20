// Voxel-grid downsampling of a point cloud (centroid per occupied voxel).
#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <utility>

#include "planner/kinematics/collision_model.h"
#include "common/input_error.h"

namespace twinpick::planner::kinematics {

std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& points_W, double voxel_m) {
  if (!(voxel_m >= 0.0) || !std::isfinite(voxel_m)) {
    throw twinpick::InputError("VoxelDownsample", "voxel_m", "must be a finite value >= 0, got " + std::to_string(voxel_m));
  }
  for (const Eigen::Vector3d& p : points_W) {
    if (!p.allFinite()) throw twinpick::InputError("VoxelDownsample", "points_W", "must be finite");
  }
  if (voxel_m == 0.0) return points_W;
  // Sort the points by voxel (x, y, z cell indices), then average each run of one voxel.
  using Cell = std::array<std::int64_t, 3>;
  std::vector<std::pair<Cell, int>> keyed;
  keyed.reserve(points_W.size());
  for (int i = 0; i < static_cast<int>(points_W.size()); ++i) {
    const Eigen::Vector3d c = (points_W[i] / voxel_m).array().floor();
    keyed.push_back({Cell{static_cast<std::int64_t>(c.x()), static_cast<std::int64_t>(c.y()), static_cast<std::int64_t>(c.z())}, i});
  }
  std::sort(keyed.begin(), keyed.end());
  std::vector<Eigen::Vector3d> out;
  for (size_t k = 0; k < keyed.size();) {
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    size_t n = 0;
    const Cell cell = keyed[k].first;
    for (; k < keyed.size() && keyed[k].first == cell; ++k, ++n) sum += points_W[keyed[k].second];
    out.push_back(sum / static_cast<double>(n));
  }
  return out;
}

}  // namespace twinpick::planner::kinematics
