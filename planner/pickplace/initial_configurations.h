#pragma once
// Heuristic collision-free start configurations for the constrained denoising (FACTS §1): the
// pick group of each candidate starts at a configuration whose TCP is as close as a short
// collision-aware IK gets to the candidate's step-K hand pose (GraspNetworks::SampleInitialPoses),
// seeded from a top-down configuration above the target; the place group starts top-down above
// the place target. The IK runs without collision rows (~10 us) and its result is checked with
// motion::ConfigurationFree (~3 us); every returned configuration is inside the joint limits and collision-free.
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "planner/diffik/diffik.h"

namespace twinpick::planner::pickplace {

struct InitialConfigurationOptions {
  int ik_iterations = 40;          // IK steps toward a sampled pose (no collision rows: checked after)
  double above_target_m = 0.12;    // seed TCP height above the target's top
  double above_place_m = 0.25;     // place seed TCP height above the place target
  double env_margin_m = 0.005;     // collision-free test (motion::ConfigurationFree)
  double self_margin_m = 0.002;
  diffik::DiffIkOptions diffik;
  int threads = 1;                 // MakeInitialConfigurations' IKs on this many threads (same result)
};

// Top-down TCP pose (approach axis z_H = -z_W) at p_W_m with the closing axis turned by yaw_rad.
Eigen::Isometry3d TopDownPose(const Eigen::Vector3d& p_W_m, double yaw_rad);

// The two seeds, computed once per plan: top-down above the target's top and above the place
// target (each raised in 5 cm steps until collision-free; ready when none is).
struct InitialSeeds {
  kinematics::Vector7d q_above_target_rad = kinematics::Vector7d::Zero();
  kinematics::Vector7d q_place_rad = kinematics::Vector7d::Zero();
};
InitialSeeds MakeInitialSeeds(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                              const Eigen::Vector3d& p_target_top_W_m, const Eigen::Vector3d& p_place_target_W_m,
                              const kinematics::Vector7d& q_ready_rad, const InitialConfigurationOptions& options);

struct InitialConfigurations {
  std::vector<kinematics::Vector7d> q_pick_rad;   // one per requested pose
  kinematics::Vector7d q_place_rad = kinematics::Vector7d::Zero();
  int fallbacks = 0;                              // candidates that fell back to a top-down seed
};

// One pick configuration per pose of X_WH_init: a short IK toward the pose from the target seed
// (kept when collision-free), else toward a top-down pose above the target with a random yaw
// (rng, drawn in pose order), else the seed itself.
InitialConfigurations MakeInitialConfigurations(const kinematics::ArmKinematics& kin,
                                                const kinematics::CollisionModel& collision,
                                                const InitialSeeds& seeds,
                                                const std::vector<Eigen::Isometry3d>& X_WH_init,
                                                const Eigen::Vector3d& p_target_top_W_m,
                                                const InitialConfigurationOptions& options, std::mt19937_64& rng);

// Step-K-like hand poses without networks (tests with a twist field): positions uniform in a box
// of half extent half_m around centre_W, top-down with a uniform yaw, tilted up to max_tilt_rad.
std::vector<Eigen::Isometry3d> HeuristicInitialPoses(const Eigen::Vector3d& centre_W_m, double half_m, int count,
                                                     double max_tilt_rad, std::mt19937_64& rng);

}  // namespace twinpick::planner::pickplace
