#pragma once
// Grasps read from the FF detector's volumes (VGN practice, FACTS §1): smooth the validness volume
// (Gaussian, sigma in voxels), keep voxels above the quality threshold, non-maximum suppression,
// one grasp per surviving voxel with the head's rotation and width at that voxel.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/learning/grasp_networks.h"

namespace twinpick::planner::grasp {

enum class FfOrder { kQuality, kGrs };   // best quality first (VGN) or highest GRS first (the baseline)

struct FfDetectionOptions {
  double quality_threshold = 0.9;
  double blur_sigma_voxels = 1.0;
  int nms_radius_voxels = 2;             // a voxel survives when it is the maximum within this radius
  int max_grasps = 64;
  FfOrder order = FfOrder::kQuality;
  bool IsValid(std::string* why) const;
};

struct FfGrasp {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // TCP pose: voxel centre + head rotation
  double width_m = 0.0;
  double quality = 0.0;                  // smoothed validness
  double grs_N = 0.0;
  int i = 0, j = 0, k = 0;               // voxel
};

// Throws twinpick::InputError("ff detection options", field, ...) for invalid options or volumes of the wrong size.
std::vector<FfGrasp> DetectFfGrasps(const learning::DetectorVolumes& volumes, const FfDetectionOptions& options = {});

}  // namespace twinpick::planner::grasp
