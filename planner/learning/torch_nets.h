#pragma once
// INTERNAL to planner/learning: the LibTorch modules. Include only from planner/learning/*.cc
// (the public interface, grasp_networks.h, stays torch-free).
//
// Detector (VGN-style, FACTS §1): encoder 2->16 k5, 16->32 k3, 32->64 k3, all stride 2 (40->20->
// 10->5); decoder 64->64 k3 at 5^3, then "nearest x2 upsample + conv" twice (64->32 k3 to 10^3,
// 32->16 k5 to 20^3), each computed exactly as 8 parity convolutions (k 3) on the coarse grid;
// per-voxel FF heads (1x1x1, 16->7) on the 20^3 features, trilinearly upsampled to 40^3. Scene
// embedding: 64->128 k5 valid conv over the 5^3 bottleneck. Diffusion: MLP 190 -> 256 x 3 (SiLU) -> 6.
#include <torch/torch.h>

#include <array>
#include <mutex>
#include <string>
#include <vector>

#include "planner/learning/eigen_mlp.h"
#include "planner/learning/pose_critic.h"

namespace twinpick::planner::learning::internal {

// Head channels of the detector (logits20 / logits40).
inline constexpr int kHeadValidness = 0;   // logit
inline constexpr int kHeadGrs = 1;         // grs_N / kGrsScale_N
inline constexpr int kHeadQuat = 2;        // 4 channels, w x y z (normalised at decoding)
inline constexpr int kHeadWidth = 6;       // width_m / kWidthScale_m
inline constexpr int kHeadChannels = 7;
inline constexpr double kGrsScale_N = 10.0;
inline constexpr double kWidthScale_m = 0.085;

// Convolution path: LibTorch's default dispatch or oneDNN forced (at::mkldnn_convolution).
enum class ConvPath { kDefault, kOneDnn };
void SetConvPath(ConvPath path);
ConvPath GetConvPath();
torch::Tensor Conv3d(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b, int stride, int pad);
// conv(nearest_upsample_x2(x), w, pad k/2) computed as 8 parity convolutions on x: the kernel
// folded once per weight (ParityKernel of w [O, I, k, k, k], b [O]: [8 O, I, 3, 3, 3], [8 O]),
// then one k3 convolution on the coarse grid with the parities interleaved.
struct ParityKernel {
  torch::Tensor w, b;
};
ParityKernel FoldParityKernel(const torch::Tensor& w, const torch::Tensor& b);
torch::Tensor ApplyParityKernel(const torch::Tensor& x, const ParityKernel& kernel);
torch::Tensor UpsampleConvParity(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b);
// The reference: the upsample materialised, then the convolution.
torch::Tensor UpsampleConvReference(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b);

struct DetectorOutput {
  torch::Tensor logits20;    // [B, 7, 20, 20, 20]
  torch::Tensor embedding;   // [B, 128]
};

class DetectorNetImpl : public torch::nn::Module {
 public:
  DetectorNetImpl();
  DetectorOutput forward(const torch::Tensor& volumes);   // [B, 2, 40, 40, 40]: Heads and Embed of Encode
  torch::Tensor Encode(const torch::Tensor& volumes);     // -> the bottleneck [B, 64, 5, 5, 5]
  torch::Tensor Heads(const torch::Tensor& bottleneck);   // -> logits20
  torch::Tensor Embed(const torch::Tensor& bottleneck);   // -> embedding
  std::vector<torch::Tensor> HeadParameters();            // the FF heads only
 private:
  torch::Tensor AddConv(const std::string& name, int in, int out, int k);
  // conv's parity kernel: folded afresh while autograd records (training), else the one folded
  // when its weights last changed (their version counters; folding is ~45 % of the heads' time).
  ParityKernel UpsampleKernel(int conv);
  std::vector<torch::Tensor> w_, b_;   // enc1..3, dec1..3, embed, heads
  struct CachedKernel {
    ParityKernel kernel;
    const void* w_data = nullptr;
    int64_t w_version = -1, b_version = -1;
  };
  std::mutex kernel_mutex_;
  std::array<CachedKernel, 2> kernels_;  // dec2, dec3
};
TORCH_MODULE(DetectorNet);

// logits20 -> logits at the 40^3 voxels [B, 7, 40, 40, 40] (trilinear, align_corners = false).
torch::Tensor UpsampleHeads(const torch::Tensor& logits20);

class DiffusionMlpImpl : public torch::nn::Module {
 public:
  DiffusionMlpImpl();
  torch::Tensor forward(const torch::Tensor& input);   // [N, 190] -> [N, 6]
  torch::Tensor fourier_w;                             // buffer [16]
  std::vector<torch::nn::Linear> layers;
};
TORCH_MODULE(DiffusionMlp);

// The pose critic (pose_critic.h): kCriticInputSize -> 128 -> 128 -> 1 logit, SiLU.
class PoseCriticImpl : public torch::nn::Module {
 public:
  PoseCriticImpl();
  torch::Tensor forward(const torch::Tensor& features);   // [N, 68] -> [N]
  std::vector<torch::nn::Linear> layers;
};
TORCH_MODULE(PoseCritic);

class GraspModelImpl : public torch::nn::Module {
 public:
  GraspModelImpl();
  DetectorNet detector{nullptr};
  DiffusionMlp diffusion{nullptr};
  PoseCritic critic{nullptr};
};
TORCH_MODULE(GraspModel);

// A fresh model, deterministic from seed (LibTorch's global generator is seeded).
GraspModel MakeModel(std::uint64_t seed);
// The MLP's weights as Eigen matrices.
EigenDiffusionMlp ExportMlp(DiffusionMlp& mlp);
EigenCriticMlp ExportCritic(PoseCritic& critic);
// Diffusion inputs for the torch MLP: poses [N, 27], k per row, condition [N, 131] -> [N, 190].
torch::Tensor DiffusionInput(const torch::Tensor& poses, const std::vector<int>& k, const torch::Tensor& fourier_w,
                             const torch::Tensor& condition);
// Two TSDF grids (side^3 each) -> [1, 2, 40, 40, 40].
torch::Tensor VolumesTensor(const std::vector<float>& scene, const std::vector<float>& target);
// Intra-op threads of LibTorch and of its BLAS (OpenBLAS workers spin beside the planner otherwise).
void SetTorchThreads(int threads);
// The inference default (kDefaultInferenceThreads), set once per process at the first network
// creation; SetTorchThreads / SetNetworkThreads override it.
inline constexpr int kDefaultInferenceThreads = 1;
void SetDefaultTorchThreadsOnce();

}  // namespace twinpick::planner::learning::internal
