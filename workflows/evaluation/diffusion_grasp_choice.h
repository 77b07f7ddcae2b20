#pragma once
// grasp-eval's diffusion grasp: sample poses per GRS bin, keep those that pass the networks' masks,
// and choose one by the order --selection names (docs/grasp_eval.md, protocol step 4). Everything
// it reads is the camera's (the observed target cloud, the depth image's points) or the networks'.
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/learning/grasp_networks.h"
#include "planner/perception/tsdf.h"
#include "planner/pickplace/hand_region.h"

namespace twinpick::workflows {

// The voxel index of p_W in the detector volumes (TsdfGrid order), or -1 outside the cube.
int DetectorVoxelOf(const planner::learning::DetectorVolumes& volumes, const Eigen::Vector3d& p_W_m);

// The diffusion detector's choice (ChooseDiffusionGrasp): the winning sample and what was drawn.
struct DiffusionChoice {
  bool found = false;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
  int grs_bin = -1;
  int samples_drawn = 0;
  int samples_in_mask = 0;
  double validness = 0.0;
  double grs_N = 0.0;
  int hand_rank = -1;                            // the winner's hand-region rank (-1: kGrs)
  bool approach_clear = false;                   // kChecked: the winner's open-hand approach meets no camera point
  double critic = -1.0;                          // the winner's pose-critic probability (-1: none)
  std::vector<Eigen::Isometry3d> top_bin_poses;  // every sample of the highest bin, unmasked
};
// How the grasp is chosen among the samples that pass the masks (--selection).
enum class DiffusionOrder {
  kGrs,      // "grs": the highest predicted GRS at the TCP voxel (the selection before issue 12's checks)
  kPlanner,  // "planner": the diffusion planner's order: hand-region rank on the observed target
             // cloud (pickplace::CheckHandRegion), then GRS
  kChecked,  // "checked" (default): hand-region rank, then an open-hand approach clear of every
             // camera point in the cube (the floating hand's stand-in for the planner's collision
             // rows), then the pose critic's probability (GRS when the weights hold no critic)
};
DiffusionOrder DiffusionOrderByName(const std::string& name);  // throws InputError("--selection", ...)
struct DiffusionSelection {
  DiffusionOrder order = DiffusionOrder::kGrs;
  std::vector<Eigen::Vector3d> target_cloud_W_m;  // kPlanner, kChecked: the target's observed points
  std::vector<Eigen::Vector3d> scene_cloud_W_m;   // kChecked: every observed point in the cube
};
// Whether survivor a goes before b within a bin: higher hand-region rank, then a clear approach,
// then the higher critic probability (by_critic) or the higher GRS. (kGrs leaves rank -1 and
// clear false on every survivor, so GRS alone decides.)
bool DiffusionSurvivorFirst(const DiffusionChoice& a, const DiffusionChoice& b, bool by_critic);
// critic_threshold < 0: no pose critic; else a sample also needs the critic's probability >= it.
// Highest GRS bin first. kGrs: a lower bin only when no sample of the higher one passes the masks.
// kPlanner, kChecked: as the planner (docs/pickplace.md), a bin whose best survivor fails the
// hand-region check waits for the lower bins, and after the last bin the first waiting one wins.
DiffusionChoice ChooseDiffusionGrasp(const planner::learning::GraspNetworks& nets,
                                     const planner::learning::DetectorVolumes& volumes, int samples,
                                     double validness_mask, std::mt19937_64& rng, double critic_threshold = -1.0,
                                     const DiffusionSelection& selection = {});

// The diffusion planner's hand-region check of a grasp pose on the observed target cloud (the
// planner's gripper, limits and 10 cm approach).
planner::pickplace::HandRegionCheck HandRegionOfPose(const Eigen::Isometry3d& X_WH,
                                                     const std::vector<Eigen::Vector3d>& target_cloud_W_m);
// Every second pixel of a (hole-filled) depth image back-projected, kept inside the detector's
// cube: the neighbours and the table as the camera sees them.
std::vector<Eigen::Vector3d> SceneCloudInCube(const planner::perception::DepthImage& image,
                                              const planner::learning::DetectorVolumes& volumes);
// Camera points inside the open hand's approach sweep (pickplace::OpenHandSweepPoints with the
// hand-region check's inset).
int SceneSweepPoints(const Eigen::Isometry3d& X_WH, const std::vector<Eigen::Vector3d>& scene_cloud_W_m);

}  // namespace twinpick::workflows
