// Projective single-view TSDF integration (full and target-masked) and the planner's perception
// input: every voxel centre is projected into the image and compared with the depth of its pixel.
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "planner/perception/tsdf.h"
#include "common/input_error.h"

namespace twinpick::planner::perception {
namespace {

// Throws twinpick::InputError("depth image", ...) unless image and options are valid.
void CheckInputs(const DepthImage& image, const Eigen::Vector3d& origin_W_m, const TsdfOptions& options) {
  std::string why;
  if (!image.IsValid(&why)) throw twinpick::InputError("depth image", "image", why);
  if (!options.IsValid(&why)) throw twinpick::InputError("depth image", "tsdf options", why);
  if (!origin_W_m.allFinite()) throw twinpick::InputError("depth image", "origin_W_m", "must be finite");
}

// The integration proper, inputs already checked. label 0: full scene; label > 0: masked.
TsdfGrid IntegrateChecked(const DepthImage& image, const Eigen::Vector3d& origin_W_m, const TsdfOptions& options,
                          std::uint16_t label) {
  TsdfGrid grid;
  grid.origin_W_m = origin_W_m;
  grid.voxel_m = options.voxel_m;
  grid.side = options.side;
  const int side = options.side;
  grid.values.assign(static_cast<std::size_t>(side) * side * side, -1.0f);

  // World -> camera (OpenCV frame) in float; the k step moves the point along z_W by one voxel.
  const Eigen::Isometry3d X_CW = image.X_WC.inverse();
  const Eigen::Matrix3f R_CW = X_CW.linear().cast<float>();
  const Eigen::Vector3f step_C = R_CW.col(2) * static_cast<float>(options.voxel_m);
  const float fx = static_cast<float>(image.fx_px), fy = static_cast<float>(image.fy_px);
  const float cx = static_cast<float>(image.cx_px), cy = static_cast<float>(image.cy_px);
  const float u_max = static_cast<float>(image.width_px) - 0.5f;
  const float v_max = static_cast<float>(image.height_px) - 0.5f;
  const float trunc_m = static_cast<float>(options.truncation_voxels * options.voxel_m);
  const float inv_trunc = 1.0f / trunc_m;
  const int width = image.width_px;
  const float* depth = image.depth_m.data();
  const std::uint16_t* mask = image.mask.empty() ? nullptr : image.mask.data();
  float* out = grid.values.data();

  for (int i = 0; i < side; ++i) {
    for (int j = 0; j < side; ++j) {
      // Camera-frame centre of voxel (i, j, 0); then walk up the column.
      const Eigen::Vector3d p0_W = origin_W_m + options.voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, 0.5);
      Eigen::Vector3f p_C = (X_CW * p0_W).cast<float>();
      float* column = out + (static_cast<std::size_t>(i) * side + j) * side;
      for (int k = 0; k < side; ++k, p_C += step_C) {
        const float z = p_C.z();
        if (!(z > 1e-6f)) continue;  // behind the camera: unobserved
        const float inv_z = 1.0f / z;
        const float u = fx * p_C.x() * inv_z + cx;
        const float v = fy * p_C.y() * inv_z + cy;
        if (!(u > -0.5f && u < u_max && v > -0.5f && v < v_max)) continue;  // outside the image
        const int pixel = static_cast<int>(v + 0.5f) * width + static_cast<int>(u + 0.5f);
        // Masked mode: a pixel of anything but the target is free space through the cube.
        if (label != 0 && mask[pixel] != label) {
          column[k] = 1.0f;
          continue;
        }
        const float d = depth[pixel];
        if (!(d > 0.0f)) continue;  // no return: no information
        const float sdf_m = d - z;
        if (sdf_m < -trunc_m) continue;  // occluded beyond the truncation
        column[k] = sdf_m >= trunc_m ? 1.0f : sdf_m * inv_trunc;
      }
    }
  }
  return grid;
}

}  // namespace

TsdfGrid IntegrateDepth(const DepthImage& image, const Eigen::Vector3d& origin_W_m, const TsdfOptions& options,
                        std::uint16_t label) {
  CheckInputs(image, origin_W_m, options);
  if (label != 0 && image.mask.empty()) {
    throw twinpick::InputError("depth image", "mask", "label " + std::to_string(label) + " asked for but the mask is empty");
  }
  return IntegrateChecked(image, origin_W_m, options, label);
}

PerceptionInput BuildPerceptionInput(const DepthImage& image, int target_index, const Eigen::Vector3d& p_target_W_m,
                                     double table_z_m, const TsdfOptions& options) {
  if (!p_target_W_m.allFinite() || !std::isfinite(table_z_m)) {
    throw twinpick::InputError("depth image", "p_target_W_m / table_z_m", "must be finite");
  }
  const Eigen::Vector3d origin_W_m = CubeOriginForTarget(p_target_W_m, table_z_m, options);
  CheckInputs(image, origin_W_m, options);
  if (image.mask.empty()) throw twinpick::InputError("depth image", "mask", "the perception input needs a mask");
  if (target_index < 0 || target_index >= 65535) {
    throw twinpick::InputError("depth image", "target_index", std::to_string(target_index) + " outside [0, 65534]");
  }
  const auto label = static_cast<std::uint16_t>(target_index + 1);

  PerceptionInput input;
  input.p_target_W_m = p_target_W_m;
  input.scene = IntegrateChecked(image, origin_W_m, options, 0);
  input.target = IntegrateChecked(image, origin_W_m, options, label);

  // The target's pixels back-projected into the world.
  for (int v = 0; v < image.height_px; ++v) {
    for (int u = 0; u < image.width_px; ++u) {
      const std::size_t pixel = static_cast<std::size_t>(v) * image.width_px + u;
      const float d = image.depth_m[pixel];
      if (image.mask[pixel] != label || !(d > 0.0f)) continue;
      input.target_cloud_W_m.push_back(PointAtPixelW(image, u, v, d));
    }
  }
  return input;
}

}  // namespace twinpick::planner::perception
