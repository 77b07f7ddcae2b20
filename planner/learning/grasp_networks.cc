// GraspNetworks on LibTorch: Detect (encoder + heads + embedding), the Eigen diffusion MLP, the
// reverse process, untrained creation and the test hooks.
#include "planner/learning/grasp_networks.h"

#include <algorithm>
#include <cmath>

#include "planner/learning/diffusion_process.h"
#include "planner/learning/grasp_networks_impl.h"
#include "planner/learning/network_checks.h"
#include "twin/data_paths.h"
#include "common/input_error.h"

namespace twinpick::planner::learning {

namespace internal {

namespace {

void CheckGrid(const perception::TsdfGrid& grid, const char* field) {
  const int s = perception::kTsdfSide;
  if (grid.side != s || static_cast<int>(grid.values.size()) != s * s * s)
    throw twinpick::InputError("Detect", field, "grid must be " + std::to_string(s) + "^3 (side " +
                                                std::to_string(grid.side) + ", " + std::to_string(grid.values.size()) +
                                                " values)");
  if (std::abs(grid.voxel_m - perception::kTsdfVoxel_m) > 1e-9)
    throw twinpick::InputError("Detect", std::string(field) + ".voxel_m", "must be " + std::to_string(perception::kTsdfVoxel_m));
}
}  // namespace

TorchGraspNetworks::TorchGraspNetworks(GraspModel model, ModelInfo info) : model_(std::move(model)), info_(std::move(info)) {
  model_->eval();
  RefreshEigenMlp();
}

void TorchGraspNetworks::RefreshEigenMlp() {
  mlp_ = ExportMlp(model_->diffusion);
  critic_ = ExportCritic(model_->critic);
}

void HeadFeaturesAt(const DetectorVolumes& volumes, int voxel, float* out7) {
  std::fill(out7, out7 + kCriticHeadFeatures, 0.0f);
  if (voxel < 0 || static_cast<size_t>(voxel) >= volumes.validness.size()) return;
  out7[0] = volumes.validness[voxel];
  out7[1] = volumes.grs_N[voxel] / static_cast<float>(kGrsScale_N);
  for (int c = 0; c < 4; ++c) out7[2 + c] = volumes.quat_wxyz[4 * voxel + c];
  out7[6] = volumes.width_m[voxel] / static_cast<float>(kWidthScale_m);
}

std::vector<float> TorchGraspNetworks::PoseValidness(const DetectorVolumes& volumes,
                                                     const std::vector<Eigen::Isometry3d>& X_WH) const {
  if (!info_.pose_critic) throw twinpick::InputError("PoseValidness", "pose_critic", "these weights hold no trained pose critic");
  const size_t n3 = static_cast<size_t>(volumes.side) * volumes.side * volumes.side;
  if (volumes.scene_tsdf.size() != n3 || volumes.target_tsdf.size() != n3)
    throw twinpick::InputError("PoseValidness", "volumes.scene_tsdf", "volumes must come from Detect (input grids kept)");
  const CriticGrids grids{volumes.scene_tsdf.data(), volumes.target_tsdf.data(), volumes.origin_W_m, volumes.voxel_m,
                          volumes.side};
  // Features per pose (one column each), then the Eigen MLP and the sigmoid.
  Eigen::MatrixXf features(kCriticInputSize, static_cast<Eigen::Index>(X_WH.size()));
  const Eigen::Vector3d centre = volumes.Centre_W();
  for (size_t i = 0; i < X_WH.size(); ++i) {
    float heads[kCriticHeadFeatures];
    HeadFeaturesAt(volumes, VoxelIndexAt(grids, X_WH[i].translation()), heads);
    CriticFeatures(grids, heads, X_WH[i], centre, features.col(static_cast<Eigen::Index>(i)).data());
  }
  std::vector<float> p(X_WH.size());
  if (X_WH.empty()) return p;
  const Eigen::VectorXf logits = critic_.Logits(features);
  for (size_t i = 0; i < p.size(); ++i) p[i] = 1.0f / (1.0f + std::exp(-logits[static_cast<Eigen::Index>(i)]));
  return p;
}

namespace {

// Voxel `i` of out's head fields from its 7 logits: sigmoid, scaled GRS, normalised quaternion, width.
void DecodeVoxel(const float logit[kHeadChannels], int64_t i, DetectorVolumes* out) {
  out->validness[i] = 1.0f / (1.0f + std::exp(-logit[kHeadValidness]));
  out->grs_N[i] = std::max(0.0f, static_cast<float>(kGrsScale_N) * logit[kHeadGrs]);
  float q[4], norm2 = 0.0f;
  for (int c = 0; c < 4; ++c) { q[c] = logit[kHeadQuat + c]; norm2 += q[c] * q[c]; }
  const float inv = norm2 > 1e-20f ? 1.0f / std::sqrt(norm2) : 0.0f;
  for (int c = 0; c < 4; ++c) out->quat_wxyz[4 * i + c] = norm2 > 1e-20f ? q[c] * inv : (c == 0 ? 1.0f : 0.0f);
  out->width_m[i] = std::clamp(static_cast<float>(kWidthScale_m) * logit[kHeadWidth], 0.0f,
                               static_cast<float>(kWidthScale_m));
}

void ResizeHeadFields(int64_t n, DetectorVolumes* out) {
  out->validness.resize(n);
  out->grs_N.resize(n);
  out->quat_wxyz.resize(4 * n);
  out->width_m.resize(n);
}

// Whether this CPU has fused multiply-add (asked once; LibTorch's kernels then use it).
bool CpuHasFma() {
#if defined(__x86_64__) || defined(__i386__)
  static const bool has = __builtin_cpu_supports("fma");
  return has;
#else
  return false;
#endif
}

// One axis of the 2x linear upsampling (align_corners false): source cells i0, i1 and weights.
struct LinearTap {
  int i0, i1;
  float w0, w1;
};
LinearTap TapAt(int fine, int side_coarse) {
  // LibTorch's source index: 0.5 (fine + 0.5) - 0.5, clamped at 0; i1 stays at the last cell.
  float real = 0.5f * (static_cast<float>(fine) + 0.5f) - 0.5f;
  if (real < 0.0f) real = 0.0f;
  const int i0 = std::min(static_cast<int>(real), side_coarse - 1);
  const float w1 = std::min(std::max(real - static_cast<float>(i0), 0.0f), 1.0f);
  return {i0, i0 + (i0 < side_coarse - 1 ? 1 : 0), 1.0f - w1, w1};
}

}  // namespace

void DecodeHeads(const torch::Tensor& logits40, DetectorVolumes* out) {
  // logits40: [7, n] contiguous float; per voxel: sigmoid, scaled GRS, normalised quaternion, width.
  const torch::Tensor l = logits40.contiguous();
  const int64_t n = l.size(1);
  const float* v = l.data_ptr<float>();
  ResizeHeadFields(n, out);
  for (int64_t i = 0; i < n; ++i) {
    float logit[kHeadChannels];
    for (int c = 0; c < kHeadChannels; ++c) logit[c] = v[c * n + i];
    DecodeVoxel(logit, i, out);
  }
}

void UpsampledLogitsAt(const float* logits20, int side20, int i, int j, int k, float* out7) {
  const LinearTap d = TapAt(i, side20), h = TapAt(j, side20), w = TapAt(k, side20);
  const int64_t plane = static_cast<int64_t>(side20) * side20, cells = plane * side20;
  // t0 w0 + t1 w1 at each level, innermost axis first; LibTorch's kernel for a CPU with FMA
  // contracts it to fma(t0, w0, t1 w1) (the test compares every voxel).
  const auto blend = [](float t0, float w0, float t1, float w1) {
    const float b = t1 * w1;
    return CpuHasFma() ? std::fma(t0, w0, b) : t0 * w0 + b;
  };
  const auto along_w = [&](const float* row) { return blend(row[w.i0], w.w0, row[w.i1], w.w1); };
  const auto along_h = [&](const float* slice) {
    return blend(along_w(slice + h.i0 * side20), h.w0, along_w(slice + h.i1 * side20), h.w1);
  };
  for (int c = 0; c < kHeadChannels; ++c) {
    const float* channel = logits20 + c * cells;
    out7[c] = blend(along_h(channel + d.i0 * plane), d.w0, along_h(channel + d.i1 * plane), d.w1);
  }
}

DetectorVolumes TorchGraspNetworks::DetectEncoder(const perception::TsdfGrid& scene,
                                                  const perception::TsdfGrid& target) const {
  CheckGrid(scene, "scene");
  CheckGrid(target, "target");
  if ((scene.origin_W_m - target.origin_W_m).norm() > 1e-9)
    throw twinpick::InputError("Detect", "target.origin_W_m", "must equal the scene grid's origin (same cube)");
  torch::NoGradGuard no_grad;
  const torch::Tensor bottleneck = model_->detector->Encode(VolumesTensor(scene.values, target.values)).contiguous();
  const torch::Tensor embedding = model_->detector->Embed(bottleneck).contiguous();
  DetectorVolumes out;
  out.side = scene.side;
  out.origin_W_m = scene.origin_W_m;
  out.voxel_m = scene.voxel_m;
  out.scene_embedding.assign(embedding.data_ptr<float>(), embedding.data_ptr<float>() + embedding.numel());
  out.bottleneck.assign(bottleneck.data_ptr<float>(), bottleneck.data_ptr<float>() + bottleneck.numel());
  out.scene_tsdf = scene.values;
  out.target_tsdf = target.values;
  return out;
}

void TorchGraspNetworks::DetectHeadLogits(DetectorVolumes* volumes) const {
  if (volumes == nullptr || static_cast<int>(volumes->bottleneck.size()) != kDetectorBottleneckSize)
    throw twinpick::InputError("DetectHeads", "volumes.bottleneck",
                               "must hold " + std::to_string(kDetectorBottleneckSize) + " values (from DetectEncoder)");
  torch::NoGradGuard no_grad;
  const torch::Tensor bottleneck =
      torch::from_blob(volumes->bottleneck.data(), {1, kDetectorBottleneckChannels, kDetectorBottleneckSide, kDetectorBottleneckSide, kDetectorBottleneckSide}, torch::kFloat);
  const torch::Tensor logits20 = model_->detector->Heads(bottleneck).contiguous();
  volumes->head_logits20.assign(logits20.data_ptr<float>(), logits20.data_ptr<float>() + logits20.numel());
}

void TorchGraspNetworks::DetectHeads(DetectorVolumes* volumes) const {
  DetectHeadLogits(volumes);
  torch::NoGradGuard no_grad;
  const int64_t s20 = volumes->side / 2;
  const torch::Tensor logits20 = torch::from_blob(volumes->head_logits20.data(), {1, kHeadChannels, s20, s20, s20}, torch::kFloat);
  const torch::Tensor logits40 = UpsampleHeads(logits20);
  DecodeHeads(logits40[0].reshape({kHeadChannels, -1}), volumes);
}

void TorchGraspNetworks::DecodeHeadsAt(DetectorVolumes* volumes, const std::vector<Eigen::Vector3d>& p_W) const {
  const int side = volumes != nullptr ? volumes->side : 0, s20 = side / 2;
  if (volumes == nullptr || side % 2 != 0 ||
      volumes->head_logits20.size() != static_cast<size_t>(kHeadChannels) * s20 * s20 * s20)
    throw twinpick::InputError("DecodeHeadsAt", "volumes.head_logits20",
                               "must hold 7 x (side/2)^3 values (from DetectHeadLogits)");
  const int64_t n = static_cast<int64_t>(side) * side * side;
  if (static_cast<int64_t>(volumes->validness.size()) != n) ResizeHeadFields(n, volumes);
  // The voxels as the critic (and the planner's ScoresAt) find them.
  const CriticGrids cube{nullptr, nullptr, volumes->origin_W_m, volumes->voxel_m, side};
  for (const Eigen::Vector3d& p : p_W) {
    const int voxel = VoxelIndexAt(cube, p);
    if (voxel < 0) continue;
    float logit[kHeadChannels];
    UpsampledLogitsAt(volumes->head_logits20.data(), s20, voxel / (side * side), (voxel / side) % side, voxel % side, logit);
    DecodeVoxel(logit, voxel, volumes);
  }
}

Eigen::VectorXf ConditionVector(const DetectorVolumes& volumes, int grs_bin, bool bin_conditioning) {
  if (static_cast<int>(volumes.scene_embedding.size()) != kSceneEmbeddingSize)
    throw twinpick::InputError("DenoisingTwists", "volumes.scene_embedding",
                           "must hold " + std::to_string(kSceneEmbeddingSize) + " values (from Detect)");
  if (grs_bin < -1 || grs_bin >= kGrsBinInputs)
    throw twinpick::InputError("DenoisingTwists", "grs_bin", "must be in [-1, 2], got " + std::to_string(grs_bin));
  Eigen::VectorXf c = Eigen::VectorXf::Zero(kGrsBinInputs + kSceneEmbeddingSize);
  if (bin_conditioning && grs_bin >= 0) c[grs_bin] = 1.0f;
  for (int i = 0; i < kSceneEmbeddingSize; ++i) c[kGrsBinInputs + i] = volumes.scene_embedding[i];
  return c;
}

std::vector<Vector6d> TorchGraspNetworks::PredictDisplacements(const DetectorVolumes& volumes,
                                                               const std::vector<Eigen::Isometry3d>& X_WH, int k,
                                                               int grs_bin, bool use_torch) const {
  if (k < 1 || k > kDiffusionSteps)
    throw twinpick::InputError("DenoisingTwists", "k", "must be in [1, " + std::to_string(kDiffusionSteps) + "], got " +
                                                       std::to_string(k));
  const Eigen::VectorXf condition = ConditionVector(volumes, grs_bin, info_.bin_conditioning);
  const int n = static_cast<int>(X_WH.size());
  Eigen::MatrixXf poses(kPoseEncodingSize, n);
  const Eigen::Vector3d centre = volumes.Centre_W();
  for (int i = 0; i < n; ++i) EncodePose(X_WH[i], centre, poses.col(i).data());
  Eigen::MatrixXf out(kDiffusionOutputSize, n);
  if (n == 0) return {};
  if (use_torch) {
    // The LibTorch module on the same inputs (rows = poses).
    torch::NoGradGuard no_grad;
    const torch::Tensor p = torch::from_blob(poses.data(), {n, kPoseEncodingSize}, torch::kFloat).clone();
    const torch::Tensor c = torch::from_blob(const_cast<float*>(condition.data()), {1, condition.size()}, torch::kFloat)
                                .expand({n, condition.size()});
    const torch::Tensor input = DiffusionInput(p, std::vector<int>(n, k), model_->diffusion->fourier_w, c);
    const torch::Tensor y = model_->diffusion->forward(input).contiguous();
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < kDiffusionOutputSize; ++j) out(j, i) = y[i][j].item<float>();
  } else {
    out = mlp_.Forward(poses, k, condition);
  }
  std::vector<Vector6d> D(n);
  for (int i = 0; i < n; ++i) D[i] = OutputToDisplacement(out.col(i).data());
  return D;
}

std::vector<Vector6d> TorchGraspNetworks::DenoisingTwists(const DetectorVolumes& volumes,
                                                          const std::vector<Eigen::Isometry3d>& X_WH, int k,
                                                          int grs_bin, std::mt19937_64* noise) const {
  std::vector<Vector6d> V = PredictDisplacements(volumes, X_WH, k, grs_bin, /*use_torch=*/false);
  for (Vector6d& v : V) v = ReverseTwist(v, k, noise);
  return V;
}

namespace {

// The Eigen MLP folded for one condition (eigen_mlp.h), plus the pose encoding and the process.
class FoldedPoseDenoiser final : public PoseDenoiser {
 public:
  FoldedPoseDenoiser(const EigenDiffusionMlp& mlp, const Eigen::VectorXf& condition, const Eigen::Vector3d& centre_W)
      : mlp_(mlp, condition), centre_W_(centre_W) {}
  Vector6d Twist(const Eigen::Isometry3d& X_WH, int k, int k_next, std::mt19937_64* noise) const override {
    if (k < 1 || k > kDiffusionSteps)
      throw twinpick::InputError("PoseDenoiser::Twist", "k", "must be in [1, " + std::to_string(kDiffusionSteps) +
                                                             "], got " + std::to_string(k));
    if (k_next < 0 || k_next >= k)
      throw twinpick::InputError("PoseDenoiser::Twist", "k_next", "must be in [0, k - 1 = " + std::to_string(k - 1) +
                                                                  "], got " + std::to_string(k_next));
    float pose[kPoseEncodingSize], out[kDiffusionOutputSize];
    EncodePose(X_WH, centre_W_, pose);
    mlp_.Forward(pose, k, out);
    return ReverseTwist(OutputToDisplacement(out), k, k_next, noise);
  }

 private:
  FoldedDiffusionMlp mlp_;
  Eigen::Vector3d centre_W_;
};

}  // namespace

std::unique_ptr<PoseDenoiser> TorchGraspNetworks::MakeDenoiser(const DetectorVolumes& volumes, int grs_bin) const {
  return std::make_unique<FoldedPoseDenoiser>(mlp_, ConditionVector(volumes, grs_bin, info_.bin_conditioning),
                                              volumes.Centre_W());
}

std::vector<Eigen::Isometry3d> TorchGraspNetworks::SampleInitialPoses(const DetectorVolumes& volumes, int count,
                                                                      std::mt19937_64& rng) const {
  std::vector<Eigen::Isometry3d> X(std::max(0, count));
  for (auto& x : X) x = SampleNoisePose(volumes.Centre_W(), rng);
  return X;
}

// The module's implementations of the public functions (torch_module.h).
std::unique_ptr<GraspNetworks> CreateUntrainedNetworks(std::uint64_t seed) {
  SetDefaultTorchThreadsOnce();
  return std::make_unique<TorchGraspNetworks>(MakeModel(seed), ModelInfo{});
}

std::vector<Vector6d> PredictDisplacementsImpl(const GraspNetworks& nets, const DetectorVolumes& volumes,
                                           const std::vector<Eigen::Isometry3d>& X_WH, int k, int grs_bin,
                                           MlpBackend backend) {
  const auto* impl = dynamic_cast<const TorchGraspNetworks*>(&nets);
  if (impl == nullptr) throw std::logic_error("PredictDisplacements: networks not created by twinpick_learning");
  return impl->PredictDisplacements(volumes, X_WH, k, grs_bin, backend == MlpBackend::kLibTorch);
}

double UpsampleConvParityMaxErrorImpl(std::uint64_t seed, int kernel, int channels_in, int channels_out, int side) {
  torch::manual_seed(seed);
  torch::NoGradGuard no_grad;
  const torch::Tensor x = torch::randn({2, channels_in, side, side, side});
  const torch::Tensor w = torch::randn({channels_out, channels_in, kernel, kernel, kernel});
  const torch::Tensor b = torch::randn({channels_out});
  const torch::Tensor a = UpsampleConvParity(x, w, b);
  const torch::Tensor r = UpsampleConvReference(x, w, b);
  if (a.sizes() != r.sizes()) return INFINITY;
  return (a - r).abs().max().item<double>();
}

void SetOneDnnConvolutionImpl(bool on) { SetConvPath(on ? ConvPath::kOneDnn : ConvPath::kDefault); }
void SetNetworkThreadsImpl(int threads) { SetTorchThreads(threads); }

}  // namespace internal

}  // namespace twinpick::planner::learning
