#pragma once
// The paper's DFS baseline (FACTS §1): the FF detector's grasps in GRS order; for each, the hand
// region must hold the target's masked cloud; pick IK + pick trajectory (entry -> approach ->
// grasp, lift); then place poses in turn (12 yaws for "upright, any yaw"); place IK + place
// trajectory; the first feasible pair, assembled with motion::BuildPickPlaceMotion, wins.
// Counts every pick and place trajectory solve.
#include <string>
#include <vector>

#include <Eigen/Geometry>

#include "planner/grasp/antipodal_sampler.h"
#include "planner/pickplace/hand_region.h"
#include "planner/pickplace/pick_place_planner.h"

namespace twinpick::planner::pickplace {

// The place object poses the baseline tries, in order: any-yaw: `yaws` yaws about the vertical
// (the upright pose first); region: the centre, then the four corners of the region (same yaw);
// single: the pose; discrete: each pose.
std::vector<Eigen::Isometry3d> BaselinePlacePoses(const PlaceTarget& target, const Eigen::Isometry3d& X_WO_pick,
                                                  const Eigen::Vector3d& upright_axis_O,
                                                  const Eigen::Vector3d& p_place_target_W_m, int yaws);

class BaselinePlanner : public PickPlacePlanner {
 public:
  std::string name() const override { return "baseline"; }
  // Timings (s): tsdf, world_model (collision_world: its depth part), detect, ff_detection,
  // hand_region, pick_trajectory, place_trajectory, motion, total.
  PickPlaceResult Plan(const PickPlaceRequest& request) const override;
};

}  // namespace twinpick::planner::pickplace
