#pragma once
// The grasp-learning dataset: one binary file per scene, written by `twinpick datagen` and read by
// `twinpick train`. Format "TPGS" version 1 (docs/grasp_dataset.md): header, the two TSDF volumes,
// the labelled grasps on the target, the negative points. Frames: W world, H hand = TCP frame
// (z approach, y closing axis; planner/grasp/antipodal_sampler.h).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/perception/tsdf.h"

namespace twinpick::planner::grasp {

inline constexpr std::uint32_t kGraspSampleVersion = 1;

// Gravity-rejection-score bins (FACTS §1): 0: < 15 N, 1: 15-30 N, 2: > 30 N.
inline constexpr int kNumGrsBins = 3;
inline constexpr double kGrsBinEdges_N[kNumGrsBins - 1] = {15.0, 30.0};
int GrsBin(double grs_N);

// How deep the hand goes in: precision (fingertips) or power (deeper, the 2F-85 wraps).
enum class GraspMode : std::uint8_t { kPrecision = 0, kPower = 1 };

// One labelled grasp on the target, in the scene.
struct GraspLabel {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // TCP pose
  double width_m = 0.0;      // opening that holds the object
  double grs_N = 0.0;        // gravity rejection score: the force along gravity the grasp resists
  bool valid = false;        // held in the grasp simulation and collision-free in this scene
  GraspMode mode = GraspMode::kPrecision;
};

// One scene's sample.
struct GraspSample {
  std::uint64_t seed = 0;
  int scenario = 1;
  int num_objects = 0;
  int target_index = 0;
  std::string target_name;
  perception::TsdfGrid scene;    // full-scene volume
  perception::TsdfGrid target;   // target-masked volume, same cube
  std::vector<GraspLabel> grasps;                   // on the target, valid and invalid
  std::vector<Eigen::Vector3d> negative_points_W_m; // voxel centres with no valid grasp nearby (validness 0)
};

// Atomic write (temp file + rename). Throws twinpick::InputError(path, ...) when it cannot write.
void WriteGraspSample(const GraspSample& sample, const std::string& path);
// Throws twinpick::InputError(path, field, ...) for a missing file, a wrong magic or version, sizes
// out of range, non-finite values or a truncated file.
GraspSample ReadGraspSample(const std::string& path);
// The sample files (*.tpgs) of a folder, sorted by name; InputError when the folder is missing.
std::vector<std::string> ListGraspSamples(const std::string& dir);

}  // namespace twinpick::planner::grasp
