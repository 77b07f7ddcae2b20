// TsdfGrid geometry (voxel centres, point lookup, trilinear sampling), the cube placement and the
// validation of the depth image and the options.
#include <algorithm>
#include <cmath>
#include <string>

#include "planner/perception/tsdf.h"

namespace twinpick::planner::perception {
namespace {

// Sets *why and returns false.
bool Fail(const std::string& message, std::string* why) {
  if (why) *why = message;
  return false;
}

}  // namespace

bool DepthImage::IsValid(std::string* why) const {
  if (width_px <= 0 || height_px <= 0 || width_px > 16384 || height_px > 16384) {
    return Fail("size " + std::to_string(width_px) + " x " + std::to_string(height_px) +
                    " outside [1, 16384] x [1, 16384]", why);
  }
  const std::size_t n = static_cast<std::size_t>(width_px) * static_cast<std::size_t>(height_px);
  if (depth_m.size() != n) {
    return Fail("depth_m has " + std::to_string(depth_m.size()) + " values, expected width x height = " +
                    std::to_string(n), why);
  }
  if (!mask.empty() && mask.size() != n) {
    return Fail("mask has " + std::to_string(mask.size()) + " values, expected 0 or width x height = " +
                    std::to_string(n), why);
  }
  if (!(std::isfinite(fx_px) && fx_px > 0.0 && std::isfinite(fy_px) && fy_px > 0.0)) {
    return Fail("focal lengths fx_px, fy_px must be finite and > 0", why);
  }
  if (!(std::isfinite(cx_px) && std::isfinite(cy_px))) return Fail("principal point cx_px, cy_px must be finite", why);
  if (!X_WC.matrix().allFinite()) return Fail("X_WC has non-finite entries", why);
  const Eigen::Matrix3d R = X_WC.linear();
  if ((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6) {
    return Fail("X_WC's rotation is not orthonormal (tolerance 1e-6)", why);
  }
  // One pass over the depths: finite and >= 0 (NaN fails every comparison).
  int bad = 0;
  for (const float d : depth_m) bad += !(d >= 0.0f && d <= 3.4e38f);
  if (bad > 0) return Fail("depth_m holds a negative or non-finite value (allowed: finite, >= 0, 0 = no return)", why);
  return true;
}

bool TsdfOptions::IsValid(std::string* why) const {
  if (side < 2 || side > 512) return Fail("side = " + std::to_string(side) + " outside [2, 512]", why);
  if (!(std::isfinite(voxel_m) && voxel_m > 0.0 && voxel_m <= 1.0)) {
    return Fail("voxel_m = " + std::to_string(voxel_m) + " outside (0, 1]", why);
  }
  if (truncation_voxels < 1 || truncation_voxels > side) {
    return Fail("truncation_voxels = " + std::to_string(truncation_voxels) + " outside [1, side]", why);
  }
  return true;
}

Eigen::Vector3d TsdfGrid::VoxelCentre_W(int i, int j, int k) const {
  return origin_W_m + voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
}

Eigen::Vector3d TsdfGrid::Centre_W() const { return origin_W_m + Eigen::Vector3d::Constant(0.5 * side * voxel_m); }

bool TsdfGrid::VoxelOf(const Eigen::Vector3d& p_W_m, int* i, int* j, int* k) const {
  const Eigen::Vector3d g = (p_W_m - origin_W_m) / voxel_m;
  if (!g.allFinite()) return false;
  const Eigen::Vector3d f = g.array().floor();
  if ((f.array() < 0.0).any() || (f.array() >= side).any()) return false;
  *i = static_cast<int>(f.x());
  *j = static_cast<int>(f.y());
  *k = static_cast<int>(f.z());
  return true;
}

float TsdfGrid::Sample(const Eigen::Vector3d& p_W_m) const {
  // Continuous coordinates of p in units of voxel centres, clamped to the outermost centres.
  int base[3];
  double frac[3];
  for (int a = 0; a < 3; ++a) {
    double g = (p_W_m[a] - origin_W_m[a]) / voxel_m - 0.5;
    if (!std::isfinite(g)) g = 0.0;
    g = std::clamp(g, 0.0, static_cast<double>(side - 1));
    base[a] = std::min(static_cast<int>(std::floor(g)), side - 2);
    frac[a] = g - base[a];
  }
  // Weighted sum of the 8 corner values.
  double value = 0.0;
  for (int c = 0; c < 8; ++c) {
    const int di = c >> 2 & 1, dj = c >> 1 & 1, dk = c & 1;
    const double w = (di ? frac[0] : 1.0 - frac[0]) * (dj ? frac[1] : 1.0 - frac[1]) * (dk ? frac[2] : 1.0 - frac[2]);
    value += w * At(base[0] + di, base[1] + dj, base[2] + dk);
  }
  return static_cast<float>(value);
}

Eigen::Vector3d CubeOriginForTarget(const Eigen::Vector3d& p_target_W_m, double table_z_m, const TsdfOptions& options) {
  const double half_m = 0.5 * options.side * options.voxel_m;
  return Eigen::Vector3d(p_target_W_m.x() - half_m, p_target_W_m.y() - half_m, table_z_m);
}

}  // namespace twinpick::planner::perception
