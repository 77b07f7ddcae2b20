// FF detection (VGN practice): Gaussian blur of the validness volume, threshold, non-maximum
// suppression, one grasp per surviving voxel (head rotation, width and GRS at that voxel), sorted.
#include "planner/grasp/ff_detection.h"

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

constexpr const char* kSource = "ff detection options";

// Sets *why and returns false.
bool Fail(const std::string& message, std::string* why) {
  if (why) *why = message;
  return false;
}

// Throws unless every volume has side^3 entries (4 per voxel for the quaternions).
void CheckVolumes(const learning::DetectorVolumes& v) {
  if (v.side < 1 || v.side > 512) throw twinpick::InputError(kSource, "volumes.side", std::to_string(v.side) + " outside [1, 512]");
  if (!(std::isfinite(v.voxel_m) && v.voxel_m > 0.0)) throw twinpick::InputError(kSource, "volumes.voxel_m", "must be finite and > 0");
  if (!v.origin_W_m.allFinite()) throw twinpick::InputError(kSource, "volumes.origin_W_m", "must be finite");
  const std::size_t n = static_cast<std::size_t>(v.side) * v.side * v.side;
  const auto check = [&](const std::vector<float>& values, std::size_t per_voxel, const char* field) {
    if (values.size() != n * per_voxel) {
      throw twinpick::InputError(kSource, std::string("volumes.") + field,
                             std::to_string(values.size()) + " values, expected " + std::to_string(n * per_voxel) +
                                 " (side^3" + (per_voxel > 1 ? " x 4" : "") + ", side = " + std::to_string(v.side) + ")");
    }
  };
  check(v.validness, 1, "validness");
  check(v.grs_N, 1, "grs_N");
  check(v.quat_wxyz, 4, "quat_wxyz");
  check(v.width_m, 1, "width_m");
}

// Separable Gaussian blur of a side^3 volume (edges: nearest value repeated), radius 3 sigma.
std::vector<float> GaussianBlur(const std::vector<float>& in, int side, double sigma) {
  if (sigma <= 0.0) return in;
  const int radius = std::max(1, static_cast<int>(std::ceil(3.0 * sigma)));
  std::vector<float> kernel(2 * radius + 1);
  double sum = 0.0;
  for (int t = -radius; t <= radius; ++t) sum += kernel[t + radius] = static_cast<float>(std::exp(-0.5 * t * t / (sigma * sigma)));
  for (float& w : kernel) w = static_cast<float>(w / sum);
  std::vector<float> a = in, b(in.size());
  const int stride[3] = {side * side, side, 1};
  for (int axis = 0; axis < 3; ++axis) {
    for (int i = 0; i < side; ++i) {
      for (int j = 0; j < side; ++j) {
        for (int k = 0; k < side; ++k) {
          const int idx = (i * side + j) * side + k;
          const int pos = axis == 0 ? i : (axis == 1 ? j : k);
          float acc = 0.0f;
          for (int t = -radius; t <= radius; ++t) {
            const int q = std::clamp(pos + t, 0, side - 1);
            acc += kernel[t + radius] * a[idx + (q - pos) * stride[axis]];
          }
          b[idx] = acc;
        }
      }
    }
    a.swap(b);
  }
  return a;
}

// True when voxel (i, j, k) holds the maximum of its (2r+1)^3 neighbourhood; among equal values
// the lowest storage index wins (one survivor per plateau).
bool IsLocalMaximum(const std::vector<float>& q, int side, int i, int j, int k, int r) {
  const int idx = (i * side + j) * side + k;
  const float value = q[idx];
  for (int a = std::max(0, i - r); a <= std::min(side - 1, i + r); ++a) {
    for (int b = std::max(0, j - r); b <= std::min(side - 1, j + r); ++b) {
      for (int c = std::max(0, k - r); c <= std::min(side - 1, k + r); ++c) {
        const int other = (a * side + b) * side + c;
        if (q[other] > value || (q[other] == value && other < idx)) return false;
      }
    }
  }
  return true;
}

}  // namespace

bool FfDetectionOptions::IsValid(std::string* why) const {
  if (!(quality_threshold >= 0.0 && quality_threshold <= 1.0)) {
    return Fail("quality_threshold = " + std::to_string(quality_threshold) + " outside [0, 1]", why);
  }
  if (!(blur_sigma_voxels >= 0.0 && blur_sigma_voxels <= 10.0)) {
    return Fail("blur_sigma_voxels = " + std::to_string(blur_sigma_voxels) + " outside [0, 10]", why);
  }
  if (nms_radius_voxels < 0 || nms_radius_voxels > 64) {
    return Fail("nms_radius_voxels = " + std::to_string(nms_radius_voxels) + " outside [0, 64]", why);
  }
  if (max_grasps < 1 || max_grasps > 1000000) return Fail("max_grasps = " + std::to_string(max_grasps) + " outside [1, 1e6]", why);
  if (order != FfOrder::kQuality && order != FfOrder::kGrs) return Fail("order is neither kQuality nor kGrs", why);
  return true;
}

std::vector<FfGrasp> DetectFfGrasps(const learning::DetectorVolumes& volumes, const FfDetectionOptions& options) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError(kSource, "options", why);
  CheckVolumes(volumes);
  const int side = volumes.side;

  // Smoothed quality; voxels below the threshold drop out before the suppression.
  std::vector<float> quality = GaussianBlur(volumes.validness, side, options.blur_sigma_voxels);
  const auto threshold = static_cast<float>(options.quality_threshold);
  for (float& q : quality) {
    if (!(q >= threshold)) q = 0.0f;  // NaN drops too
  }

  // One grasp per local maximum above the threshold with a usable quaternion.
  std::vector<FfGrasp> grasps;
  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      for (int k = 0; k < side; ++k) {
        const int idx = (i * side + j) * side + k;
        if (quality[idx] <= 0.0f || !IsLocalMaximum(quality, side, i, j, k, options.nms_radius_voxels)) continue;
        const float* qv = &volumes.quat_wxyz[4 * static_cast<std::size_t>(idx)];
        Eigen::Quaterniond q_WH(qv[0], qv[1], qv[2], qv[3]);
        const double norm = q_WH.norm();
        if (!std::isfinite(norm) || norm < 1e-6) continue;  // the head gave no rotation here
        if (!std::isfinite(volumes.grs_N[idx]) || !std::isfinite(volumes.width_m[idx])) continue;
        q_WH.coeffs() /= norm;
        FfGrasp g;
        g.X_WH.linear() = q_WH.toRotationMatrix();
        g.X_WH.translation() = volumes.origin_W_m + volumes.voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5);
        g.width_m = volumes.width_m[idx];
        g.quality = quality[idx];
        g.grs_N = volumes.grs_N[idx];
        g.i = i;
        g.j = j;
        g.k = k;
        grasps.push_back(g);
      }
    }
  }

  // Order (ties: the other key, then the voxel index, so the result is deterministic) and cap.
  const auto index = [side](const FfGrasp& g) { return (g.i * side + g.j) * side + g.k; };
  if (options.order == FfOrder::kQuality) {
    std::sort(grasps.begin(), grasps.end(), [&](const FfGrasp& a, const FfGrasp& b) {
      if (a.quality != b.quality) return a.quality > b.quality;
      if (a.grs_N != b.grs_N) return a.grs_N > b.grs_N;
      return index(a) < index(b);
    });
  } else {
    std::sort(grasps.begin(), grasps.end(), [&](const FfGrasp& a, const FfGrasp& b) {
      if (a.grs_N != b.grs_N) return a.grs_N > b.grs_N;
      if (a.quality != b.quality) return a.quality > b.quality;
      return index(a) < index(b);
    });
  }
  if (static_cast<int>(grasps.size()) > options.max_grasps) grasps.resize(options.max_grasps);
  return grasps;
}

}  // namespace twinpick::planner::grasp
