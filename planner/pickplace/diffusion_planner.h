#pragma once
// The paper's planner (FACTS §1): constrained denoising of a batch of candidates, each a coupled
// six-configuration QP stepped once per denoising step with the network's twist driving the pick
// (denoising_step.h); then the validness mask at the pick TCP voxel, the pose critic, GRS
// sorting, and the hand-region order on the observed target cloud (hand_region.h: the target
// between the open pads, not in the fingers' way, an outline square to the closing axis first);
// the survivors in that order are polished (the couplings and the place converge with
// the pick TCP held) one at a time, and the first converged one whose dense motion
// (motion::BuildPickPlaceMotion) passes wins. GRS bins: the highest first, the lower ones only
// when no candidate of the higher bin yields a plan.
#include <string>

#include "planner/learning/grasp_networks.h"
#include "planner/pickplace/pick_place_planner.h"

namespace twinpick::planner::pickplace {

// The detector's validness and GRS at the voxel holding p_W (0, 0 outside the cube).
struct VoxelScores {
  bool inside = false;
  double validness = 0.0;
  double grs_N = 0.0;
};
VoxelScores ScoresAt(const learning::DetectorVolumes& volumes, const Eigen::Vector3d& p_W_m);

class DiffusionPlanner : public PickPlacePlanner {
 public:
  std::string name() const override { return "diffusion"; }
  // Timings (s): tsdf and world_model (side by side; collision_world: the depth part), detect (the
  // encoder), detect_heads (the decoder and FF heads, a task beside the first bin's candidates,
  // inside denoising's wall time), initial_configurations, denoising (of which
  // denoising_network: the twists, thread time), polish, selection,
  // motion (without the polish inside it), total. Counts: candidates (all bins), survivors (after
  // the mask and the critic, before the polish), pick/place trajectory solves (one
  // each per motion attempt), trajectory_ik_s (motion time).
  PickPlaceResult Plan(const PickPlaceRequest& request) const override;
};

}  // namespace twinpick::planner::pickplace
