#pragma once
// The pose critic (issue 12): a small MLP that says whether one full hand pose is a grasp, where
// the per-voxel validness head can only say whether a *position* is. It sees the pose (the
// diffusion model's 27-value encoding), both TSDF volumes probed at 17 points of the open
// gripper (between the pads, along the approach, at the open fingers, at the palm: collisions and
// empty hands show there) and the decoded FF heads at the TCP voxel. Torch-free; the LibTorch
// module that trains it is internal::PoseCriticImpl (torch_nets.h). Trained on valid label
// grasps against hard negatives: the twin's invalid label grasps (colliding, not held, too
// weak), valid grasps backed out or slid sideways until the object leaves the hand, and random
// poses where no valid grasp is.
#include <array>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/learning/diffusion_process.h"

namespace twinpick::planner::learning {

inline constexpr int kCriticProbePoints = 17;
inline constexpr int kCriticHeadFeatures = 7;  // validness, GRS / 10 N, quaternion (4), width / 0.085 m
inline constexpr int kCriticInputSize = kPoseEncodingSize + 2 * kCriticProbePoints + kCriticHeadFeatures;
inline constexpr int kCriticHidden = 128;
inline constexpr int kCriticLayers = 3;        // linear layers: 2 hidden (SiLU) + 1 output logit

// The probe points in the hand frame H [m] (TCP origin, y closing axis, z approach).
const std::array<Eigen::Vector3d, kCriticProbePoints>& CriticProbePoints_H();

// Two side^3 TSDF volumes on one axis-aligned cube (TsdfGrid storage order, values in [-1, 1]).
struct CriticGrids {
  const float* scene = nullptr;
  const float* target = nullptr;
  Eigen::Vector3d origin_W_m = Eigen::Vector3d::Zero();
  double voxel_m = 0.0;
  int side = 0;
};

// Storage index of the voxel holding p_W, or -1 outside the cube.
int VoxelIndexAt(const CriticGrids& grids, const Eigen::Vector3d& p_W);

// The critic's kCriticInputSize inputs for pose X_WH: pose encoding about centre_W, the two volumes
// trilinearly probed (1 = free outside the cube), the 7 decoded head values at the TCP voxel.
void CriticFeatures(const CriticGrids& grids, const float* heads7, const Eigen::Isometry3d& X_WH,
                    const Eigen::Vector3d& centre_W, float* out);

// The critic's inference in Eigen on weights exported from the LibTorch module.
struct EigenCriticMlp {
  std::vector<Eigen::MatrixXf> weights;  // out x in, nn::Linear layout
  std::vector<Eigen::VectorXf> biases;
  bool Empty() const { return weights.empty(); }
  // Logits (one per column of features, kCriticInputSize x batch).
  Eigen::VectorXf Logits(const Eigen::MatrixXf& features) const;
};

}  // namespace twinpick::planner::learning
