#pragma once
// Hooks for the tests and benchmarks (torch-free): the two MLP backends side by side, the
// parity-folded upsampling convolution against its reference, the convolution path and threads.
#include <cstdint>
#include <vector>

#include "planner/learning/grasp_networks.h"

namespace twinpick::planner::learning {

enum class MlpBackend { kEigen, kLibTorch };
// The diffusion MLP's displacement predictions D (before the step fraction), one per pose.
std::vector<Vector6d> PredictDisplacements(const GraspNetworks& nets, const DetectorVolumes& volumes,
                                           const std::vector<Eigen::Isometry3d>& X_WH, int k, int grs_bin,
                                           MlpBackend backend);

// Max |parity-folded - (nearest upsample, then conv)| on a random input (kernel 3 or 5).
double UpsampleConvParityMaxError(std::uint64_t seed, int kernel, int channels_in, int channels_out, int side);

// true: oneDNN forced for every convolution (default); false: LibTorch's own dispatch.
void SetOneDnnConvolution(bool on);
// LibTorch intra-op threads for the networks (default 1: see docs/networks.md).
void SetNetworkThreads(int threads);

}  // namespace twinpick::planner::learning
