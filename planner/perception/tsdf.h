#pragma once
// Single-view TSDF perception (FACTS §1): one depth image integrated into two 40^3 volumes, the
// full scene and the target-masked scene, a 30 cm cube standing on the table around the target,
// voxel 7.5 mm, truncation 4 voxels. No OpenCV, no GL: the planner takes a plain depth image.
//
// Grid convention: voxel (i, j, k) spans origin_W_m + [i, i+1) x [j, j+1) x [k, k+1) voxels, its
// centre at origin_W_m + (i + 0.5, j + 0.5, k + 0.5) * voxel_m; i along x_W, j along y_W, k along
// z_W (the cube is axis-aligned with the world); storage index (i * side + j) * side + k.
// Values: clamp(sdf / truncation, -1, 1), positive in front of the observed surface (free
// space = +1), negative behind it; a voxel no ray observed (weight 0: occluded beyond the
// truncation, or outside the image) holds -1.
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace twinpick::planner::perception {

inline constexpr int kTsdfSide = 40;
inline constexpr double kTsdfVoxel_m = 0.0075;     // 40 x 7.5 mm = 30 cm
inline constexpr int kTsdfTruncationVoxels = 4;

// A depth image with its pinhole camera (OpenCV frame: x right, y down, z forward).
struct DepthImage {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0, fy_px = 0.0, cx_px = 0.0, cy_px = 0.0;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  // camera in world
  std::vector<float> depth_m;        // H x W row-major, rows top-down, metres along z_C; 0 = no return
  std::vector<std::uint16_t> mask;   // H x W labels (0 none, i + 1 = object i); empty = no mask
  bool IsValid(std::string* why) const;  // sizes agree, focal lengths > 0, depths finite and >= 0
};

// The world point seen at pixel (u, v) with depth z_m along z_C (the pinhole back-projection).
inline Eigen::Vector3d PointAtPixelW(const DepthImage& image, int u, int v, double z_m) {
  return image.X_WC * Eigen::Vector3d((u - image.cx_px) * z_m / image.fx_px, (v - image.cy_px) * z_m / image.fy_px, z_m);
}

struct TsdfOptions {
  int side = kTsdfSide;
  double voxel_m = kTsdfVoxel_m;
  int truncation_voxels = kTsdfTruncationVoxels;
  bool IsValid(std::string* why) const;
};

struct TsdfGrid {
  Eigen::Vector3d origin_W_m = Eigen::Vector3d::Zero();  // lower corner of the cube
  double voxel_m = kTsdfVoxel_m;
  int side = kTsdfSide;
  std::vector<float> values;         // side^3, see the convention above

  int Index(int i, int j, int k) const { return (i * side + j) * side + k; }
  float At(int i, int j, int k) const { return values[Index(i, j, k)]; }
  Eigen::Vector3d VoxelCentre_W(int i, int j, int k) const;
  Eigen::Vector3d Centre_W() const;  // centre of the cube
  // The voxel holding p_W; false when p_W lies outside the cube.
  bool VoxelOf(const Eigen::Vector3d& p_W_m, int* i, int* j, int* k) const;
  // Trilinear interpolation of values at p_W (clamped to the voxel centres at the border).
  float Sample(const Eigen::Vector3d& p_W_m) const;
};

// Lower corner of the cube for a target at p_target_W: x, y centred on the target, bottom face on
// the table top (z = table_z_m).
Eigen::Vector3d CubeOriginForTarget(const Eigen::Vector3d& p_target_W_m, double table_z_m,
                                    const TsdfOptions& options = {});

// Integrate one depth image into a fresh grid at origin_W_m (projective TSDF, one view).
// label == 0: every pixel with depth > 0 is a surface. label > 0: only pixels whose mask equals
// label are surfaces; every other pixel is treated as free space all the way through the cube.
// Throws twinpick::InputError("depth image", field, ...) for an invalid image or options, or a
// label > 0 with an empty mask.
TsdfGrid IntegrateDepth(const DepthImage& image, const Eigen::Vector3d& origin_W_m,
                        const TsdfOptions& options = {}, std::uint16_t label = 0);

// The planner's perception input for one target: both volumes on the same cube, and the target's
// masked point cloud (world, m; for the baseline's hand-region test).
struct PerceptionInput {
  TsdfGrid scene;
  TsdfGrid target;
  std::vector<Eigen::Vector3d> target_cloud_W_m;
  Eigen::Vector3d p_target_W_m = Eigen::Vector3d::Zero();  // the target pose's position
};

// Builds the input for object target_index (mask label target_index + 1) whose pose position is
// p_target_W_m. Throws twinpick::InputError when the image is invalid or has no mask.
PerceptionInput BuildPerceptionInput(const DepthImage& image, int target_index,
                                     const Eigen::Vector3d& p_target_W_m, double table_z_m = 0.0,
                                     const TsdfOptions& options = {});

}  // namespace twinpick::planner::perception
