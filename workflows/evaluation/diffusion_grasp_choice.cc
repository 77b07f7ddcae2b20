#include "workflows/evaluation/diffusion_grasp_choice.h"

#include <cmath>

#include "common/input_error.h"
#include "planner/diffik/diffik.h"
#include "planner/grasp/antipodal_sampler.h"
#include "planner/grasp/grasp_dataset.h"

namespace twinpick::workflows {
namespace {

double At(const std::vector<float>& v, int idx) { return static_cast<double>(v[idx]); }

}  // namespace

planner::pickplace::HandRegionCheck HandRegionOfPose(const Eigen::Isometry3d& X_WH,
                                                     const std::vector<Eigen::Vector3d>& target_cloud_W_m) {
  const double approach_back_m = planner::diffik::PickPlaceSpec{}.approach_back_m;
  return planner::pickplace::CheckHandRegion(X_WH, planner::grasp::GripperGeometry{}, approach_back_m, target_cloud_W_m,
                                             planner::pickplace::HandRegionLimits{});
}

std::vector<Eigen::Vector3d> SceneCloudInCube(const planner::perception::DepthImage& image,
                                              const planner::learning::DetectorVolumes& volumes) {
  std::vector<Eigen::Vector3d> cloud_W_m;
  const Eigen::Vector3d lo = volumes.origin_W_m;
  const Eigen::Vector3d hi = lo + Eigen::Vector3d::Constant(volumes.side * volumes.voxel_m);
  for (int v = 0; v < image.height_px; v += 2) {
    for (int u = 0; u < image.width_px; u += 2) {
      const float d = image.depth_m[static_cast<std::size_t>(v) * image.width_px + u];
      if (!(d > 0.0f)) continue;
      const Eigen::Vector3d p_W = planner::perception::PointAtPixelW(image, u, v, d);
      if ((p_W.array() >= lo.array()).all() && (p_W.array() < hi.array()).all()) cloud_W_m.push_back(p_W);
    }
  }
  return cloud_W_m;
}

int SceneSweepPoints(const Eigen::Isometry3d& X_WH, const std::vector<Eigen::Vector3d>& scene_cloud_W_m) {
  return planner::pickplace::OpenHandSweepPoints(X_WH, planner::grasp::GripperGeometry{},
                                                 planner::diffik::PickPlaceSpec{}.approach_back_m,
                                                 planner::pickplace::HandRegionLimits{}.sweep_inset_m, scene_cloud_W_m);
}

int DetectorVoxelOf(const planner::learning::DetectorVolumes& volumes, const Eigen::Vector3d& p_W_m) {
  const Eigen::Vector3d g = ((p_W_m - volumes.origin_W_m) / volumes.voxel_m).array().floor();
  if (!g.allFinite() || (g.array() < 0.0).any() || (g.array() >= volumes.side).any()) return -1;
  const int i = static_cast<int>(g.x()), j = static_cast<int>(g.y()), k = static_cast<int>(g.z());
  return (i * volumes.side + j) * volumes.side + k;
}

DiffusionOrder DiffusionOrderByName(const std::string& name) {
  if (name == "grs") return DiffusionOrder::kGrs;
  if (name == "planner") return DiffusionOrder::kPlanner;
  if (name == "checked") return DiffusionOrder::kChecked;
  throw twinpick::InputError("--selection", "selection", "'" + name + "' is not one of: checked, planner, grs");
}

bool DiffusionSurvivorFirst(const DiffusionChoice& a, const DiffusionChoice& b, bool by_critic) {
  if (a.hand_rank != b.hand_rank) return a.hand_rank > b.hand_rank;
  if (a.approach_clear != b.approach_clear) return a.approach_clear;
  return by_critic ? a.critic > b.critic : a.grs_N > b.grs_N;
}

DiffusionChoice ChooseDiffusionGrasp(const planner::learning::GraspNetworks& nets,
                                     const planner::learning::DetectorVolumes& volumes, int samples,
                                     double validness_mask, std::mt19937_64& rng, double critic_threshold,
                                     const DiffusionSelection& selection) {
  const bool hand_region = selection.order != DiffusionOrder::kGrs;
  const bool checked = selection.order == DiffusionOrder::kChecked;
  const bool by_critic = checked && nets.info().pose_critic;
  const bool critic_known = nets.info().pose_critic && (critic_threshold >= 0.0 || by_critic);
  int samples_drawn = 0, samples_in_mask = 0;
  std::vector<Eigen::Isometry3d> top_bin_poses;
  DiffusionChoice chosen, waiting;
  for (int bin = planner::grasp::kNumGrsBins - 1; bin >= 0 && !chosen.found; --bin) {
    const std::vector<Eigen::Isometry3d> poses = planner::learning::SampleGraspPoses(nets, volumes, samples, bin, rng);
    if (bin == planner::grasp::kNumGrsBins - 1) top_bin_poses = poses;
    samples_drawn += static_cast<int>(poses.size());
    const std::vector<float> critic = critic_known ? nets.PoseValidness(volumes, poses) : std::vector<float>(poses.size(), -1.0f);
    // The bin's best survivor of the masks.
    DiffusionChoice best;
    for (size_t i = 0; i < poses.size(); ++i) {
      const Eigen::Isometry3d& X_WH = poses[i];
      const int idx = DetectorVoxelOf(volumes, X_WH.translation());
      if (idx < 0 || !(At(volumes.validness, idx) >= validness_mask)) continue;
      if (critic_threshold >= 0.0 && critic[i] < critic_threshold) continue;
      ++samples_in_mask;
      DiffusionChoice c;
      c.found = true;
      c.X_WH = X_WH;
      c.grs_bin = bin;
      c.validness = At(volumes.validness, idx);
      c.grs_N = At(volumes.grs_N, idx);
      c.critic = critic[i];
      if (hand_region) c.hand_rank = HandRegionOfPose(X_WH, selection.target_cloud_W_m).Rank();
      if (checked) c.approach_clear = SceneSweepPoints(X_WH, selection.scene_cloud_W_m) == 0;
      if (!best.found || DiffusionSurvivorFirst(c, best, by_critic)) best = c;
    }
    if (!best.found) continue;
    // The planner's deferral: a best survivor that fails the hand-region check waits.
    if (hand_region && best.hand_rank <= 0) {
      if (!waiting.found) waiting = best;
      continue;
    }
    chosen = best;
  }
  // No bin's best passed the check: the first waiting one (or none).
  DiffusionChoice choice = chosen.found ? chosen : waiting;
  choice.samples_drawn = samples_drawn;
  choice.samples_in_mask = samples_in_mask;
  choice.top_bin_poses = std::move(top_bin_poses);
  return choice;
}

}  // namespace twinpick::workflows
