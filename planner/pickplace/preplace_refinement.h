#pragma once
// The pre-place refinement variant (issue 5): while the object is in the hand, a camera at the
// rack re-estimates the object's pose in the hand (X_HO) from its depth image and mask against
// the object model built from the first view (issue 10: the perceived completed shape of
// planning_world.h, never a mesh; point-to-point ICP from the nominal X_HO), then the place
// configurations are solved again with the pick part fixed (the coupled QP of denoising_step.h
// with the pick held) and the place trajectory is rebuilt from the arm's current configuration:
// PRM to the new place entry, straight down to approach and place, open, retreat, PRM to the end.
#include <string>
#include <vector>

#include <Eigen/Geometry>
#include "planner/diffik/diffik.h"
#include "planner/motion/pick_place_motion.h"
#include "planner/perception/tsdf.h"
#include "planner/pickplace/pick_place_planner.h"
#include "planner/pickplace/planning_world.h"
#include "common/trajectory.h"

namespace twinpick::planner::pickplace {

struct InHandEstimateOptions {
  int max_observed_points = 600;     // observed cloud downsampled to about this many
  int max_iterations = 40;
  double max_pair_distance_m = 0.03; // pairs farther apart are outliers
  double converged_step_m = 1e-5;    // stop when an iteration moves the estimate less than this
};

struct InHandEstimate {
  bool ok = false;
  std::string message;
  Eigen::Isometry3d X_HO = Eigen::Isometry3d::Identity();
  double rms_m = 0.0;                // residual of the inlier pairs
  int observed_points = 0;
  int iterations = 0;
};

// Estimate X_HO: the masked pixels (label) of the image back-projected to world points, aligned
// with model_points_O (the object's surface in its own frame) from X_WH * X_HO_nominal. Fails
// (ok = false) with too few observed points (< 20) or a residual above 5 mm.
InHandEstimate EstimateObjectInHand(const perception::DepthImage& image, std::uint16_t label,
                                    const std::vector<Eigen::Vector3d>& model_points_O, const Eigen::Isometry3d& X_WH,
                                    const Eigen::Isometry3d& X_HO_nominal, const InHandEstimateOptions& options = {});

struct PreplaceResult {
  bool ok = false;
  FailureClass failure = FailureClass::kNone;
  std::string message;
  diffik::PickPlaceConfigurations configs;  // pick part as given, place part re-solved
  twinpick::JointTrajectory place_trajectory;   // from q_now (t = 0), gripper closed until the release
  std::map<std::string, double> timings_s;
};

// Re-solve the place for a new X_HO (relative to the perceived target frame of
// BuildPlanningWorld(request)). request: the sensors-only request the plan was made from (its
// world, with the target ignored by every link: it is in the hand); plan_configs: the plan's six
// configurations (the pick part is kept; the place part seeds the new solve); q_now: the arm now.
PreplaceResult RefinePlace(const PickPlaceRequest& request, const diffik::PickPlaceConfigurations& plan_configs,
                           const kinematics::Vector7d& q_now_rad, const Eigen::Isometry3d& X_HO);
// The same on a world already built from that request (BuildPlanningWorld): its target shape
// is ignored by every link from here on.
PreplaceResult RefinePlace(PlanningWorld& world, const PlannerOptions& options,
                           const diffik::PickPlaceConfigurations& plan_configs, const kinematics::Vector7d& q_now_rad,
                           const Eigen::Isometry3d& X_HO);

}  // namespace twinpick::planner::pickplace
