#pragma once
// Training examples from a TPGS scene sample (planner/grasp/grasp_dataset.h): the two volumes, the
// detector labels at voxels (every grasp at its TCP voxel: validness = valid, and for valid grasps
// GRS, quaternion, width; every negative point: validness 0) and the diffusion poses (the valid
// grasps with their GRS bin). Torch-free; uses only the header parts of the dataset types.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/grasp/grasp_dataset.h"

namespace twinpick::planner::learning {

struct VoxelLabel {
  int voxel = 0;            // storage index in the 40^3 grid
  bool valid = false;       // validness target
  float grs_N = 0.0f;       // valid only
  float quat_wxyz[4] = {1, 0, 0, 0};
  float width_m = 0.0f;
};

struct PoseLabel {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  int grs_bin = 0;
};

struct TrainingScene {
  std::string name;                      // sample file name
  Eigen::Vector3d origin_W_m = Eigen::Vector3d::Zero();
  double voxel_m = 0.0;
  std::vector<float> scene, target;      // 40^3 each
  std::vector<VoxelLabel> voxels;
  std::vector<PoseLabel> poses;
  std::vector<Eigen::Isometry3d> invalid_poses;     // the twin's invalid label grasps (pose critic negatives)
  std::vector<Eigen::Vector3d> negative_points_W_m;  // voxel centres with no valid grasp near
  Eigen::Vector3d Centre_W() const;
  int HighestBin() const;                // of the valid poses; -1 when none
};

// The GRS bin (same edges as planner::grasp::GrsBin; kept here so that twinpick_learning does
// not link the planner library).
int GrsBinOf(double grs_N);

// Throws twinpick::InputError(name, field, ...) when the grids are not 40^3 on one cube.
TrainingScene MakeTrainingScene(const grasp::GraspSample& sample, const std::string& name);

}  // namespace twinpick::planner::learning
