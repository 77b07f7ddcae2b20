#pragma once
// The collision world a perception planner builds from its depth frames (issue 10): every
// observed point above the table inside the pick region, plus a conservative model of the space
// the surfaces hide — each observed point's shadow, the ray behind it from the camera down to
// the table — so the arm never plans through the unseen back of an object. The target (its
// mask, grown by a few pixels for a segmentation's boundary error) is kept apart: the fingers may
// touch it at the grasp, and its points give the carried object's extent.
//
// Representation: occupied voxels (edge voxel_m, world-aligned) of the observed + shadow points;
// only the boundary voxels (a 6-neighbour free) are returned, as voxel centres, since an
// interior voxel is never the nearest one to a robot proxy outside.
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/perception/tsdf.h"

namespace twinpick::planner::perception {

struct DepthWorldOptions {
  double voxel_m = 0.01;              // occupancy voxel edge
  double table_margin_m = 0.008;      // points below table_z + this are the table
  int pixel_stride = 2;               // every stride-th pixel in u and v is back-projected
  int mask_grow_px = 4;               // target mask grown by this many pixels (a segmentation is 1-3 px off)
  // Points outside this world box are ignored (the static cell's MJCF models what is there).
  // Default: the table in front of the robot; planners set the pick square (SetPickRegion).
  Eigen::Vector3d region_min_W_m = Eigen::Vector3d(0.15, -0.45, 0.0);
  Eigen::Vector3d region_max_W_m = Eigen::Vector3d(0.90, 0.45, 0.45);
  bool IsValid(std::string* why) const;
};

// The pick region of a pick square (centre, side) grown by margin_m on each side, from the
// table up to height_m above it.
void SetPickRegion(const Eigen::Vector2d& centre_W_m, double side_m, double margin_m, double table_z_m,
                   double height_m, DepthWorldOptions* options);

struct DepthWorld {
  std::vector<Eigen::Vector3d> obstacle_voxels_W;   // boundary voxel centres of everything but the target
  std::vector<Eigen::Vector3d> target_voxels_W;     // boundary voxel centres of the target (observed + shadow)
  std::vector<Eigen::Vector3d> target_observed_W;   // the target's observed surface points (not voxelised)
  double voxel_m = 0.01;
  double table_z_m = 0.0;
  int observed_points = 0;                          // back-projected points kept (both kinds)
  int ignored_points = 0;                           // dropped by ignore_W (the robot)
  int occupied_voxels = 0;                          // observed + shadow voxels before the boundary pass
};

// Builds the world from frames (each with a mask; pixels == target_label are the target, every
// other label is treated as "not the target"). ignore_W(p_W, camera_W): points it returns true
// for are dropped before anything else (the robot's own body in the image, and the mixed pixels
// at its silhouette; empty = keep all). Throws
// InputError("depth image", field, ...) for an invalid frame or options, or a frame without a mask.
DepthWorld BuildDepthWorld(const std::vector<DepthImage>& frames, std::uint16_t target_label, double table_z_m,
                           const DepthWorldOptions& options = {},
                           const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>& ignore_W = {});

// The carried object as the planner perceives it: from the target's voxels (observed surface
// completed down to the table) in world.
struct PerceivedObject {
  bool ok = false;
  Eigen::Vector3d footprint_centre_W_m = Eigen::Vector3d::Zero();  // x, y: centre of the observed top band; z: table
  Eigen::Vector3d min_W_m = Eigen::Vector3d::Zero(), max_W_m = Eigen::Vector3d::Zero();  // bounding box (voxels)
  double height_m = 0.0;                 // top of the observed surface above the table
  std::vector<Eigen::Vector3d> points_W; // completed shape: the target's boundary voxel centres
  int observed_points = 0;
};
// Throws nothing: ok = false with fewer than min_points observed target points.
PerceivedObject PerceiveObject(const DepthWorld& world, int min_points = 20);

// The footprint rule: mean x, y of the observed points in their top band (the upper 30 % of their
// height above the table, at least 2 cm), so the sides an off-axis camera sees do not pull it.
// *top_m receives the highest point's z (table_z_m when there is none). False without points.
bool ObservedTopBandCentre(const std::vector<Eigen::Vector3d>& observed_W, double table_z_m,
                           Eigen::Vector2d* centre_W_m, double* top_m = nullptr);

}  // namespace twinpick::planner::perception
