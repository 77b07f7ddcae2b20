#pragma once
// INTERNAL to planner/learning (includes LibTorch): the GraspNetworks implementation, so that the
// trainer and the weights file can reach the modules. Include only from planner/learning/*.cc.
#include <memory>
#include <mutex>

#include "planner/learning/grasp_networks.h"
#include "planner/learning/network_checks.h"
#include "planner/learning/trainer.h"
#include "planner/learning/weights_file.h"
#include "planner/learning/torch_nets.h"

namespace twinpick::planner::learning::internal {

class TorchGraspNetworks final : public GraspNetworks {
 public:
  TorchGraspNetworks(GraspModel model, ModelInfo info);

  DetectorVolumes DetectEncoder(const perception::TsdfGrid& scene, const perception::TsdfGrid& target) const override;
  void DetectHeads(DetectorVolumes* volumes) const override;
  void DetectHeadLogits(DetectorVolumes* volumes) const override;
  void DecodeHeadsAt(DetectorVolumes* volumes, const std::vector<Eigen::Vector3d>& p_W) const override;
  std::vector<Vector6d> DenoisingTwists(const DetectorVolumes& volumes, const std::vector<Eigen::Isometry3d>& X_WH,
                                        int k, int grs_bin, std::mt19937_64* noise) const override;
  std::unique_ptr<PoseDenoiser> MakeDenoiser(const DetectorVolumes& volumes, int grs_bin) const override;
  std::vector<Eigen::Isometry3d> SampleInitialPoses(const DetectorVolumes& volumes, int count,
                                                    std::mt19937_64& rng) const override;
  std::vector<float> PoseValidness(const DetectorVolumes& volumes,
                                   const std::vector<Eigen::Isometry3d>& X_WH) const override;
  const ModelInfo& info() const override { return info_; }

  // Network-unit displacement predictions (6 per pose) by the Eigen MLP or the LibTorch module.
  std::vector<Vector6d> PredictDisplacements(const DetectorVolumes& volumes, const std::vector<Eigen::Isometry3d>& X_WH,
                                             int k, int grs_bin, bool use_torch) const;
  GraspModel& model() const { return model_; }
  void set_info(const ModelInfo& info) { info_ = info; }
  // Re-export the MLP weights after the module changed (training).
  void RefreshEigenMlp();

 private:
  mutable GraspModel model_;
  EigenDiffusionMlp mlp_;
  EigenCriticMlp critic_;
  ModelInfo info_;
};

// Decodes the 40^3 head logits [7, 40^3] (batch element taken) into DetectorVolumes' head fields.
void DecodeHeads(const torch::Tensor& logits40, DetectorVolumes* out);
// The 7 logits at fine voxel (i, j, k) of the 2x trilinear upsampling (align_corners false) of
// logits20 [7][side20^3]: the arithmetic of LibTorch's upsample_trilinear3d (tests compare them bit
// for bit).
void UpsampledLogitsAt(const float* logits20, int side20, int i, int j, int k, float* out7);
// The 7 decoded head values at storage index `voxel` of volumes (validness, GRS / 10 N, quaternion,
// width / 0.085 m): the critic's head features; zeros for voxel -1.
void HeadFeaturesAt(const DetectorVolumes& volumes, int voxel, float* out7);
// The conditioning vector [bin one-hot 3 | scene 128]; bin < 0 or conditioning off: zeros.
Eigen::VectorXf ConditionVector(const DetectorVolumes& volumes, int grs_bin, bool bin_conditioning);

// The module's implementations of the public functions (torch_module.h), one per table entry.
std::unique_ptr<GraspNetworks> LoadNetworksImpl(const std::string& path);
// Copy a weights file's tensors into model (fine-tuning from it); checks as LoadNetworksImpl.
void LoadWeightsIntoImpl(const std::string& path, GraspModel& model);
std::unique_ptr<GraspNetworks> CreateUntrainedNetworks(std::uint64_t seed);
void SaveNetworksImpl(const GraspNetworks& nets, const ModelInfo& info, const std::string& path);
void SaveNetworksWithDefectImpl(const GraspNetworks& nets, const std::string& path, const WeightsFileDefect& defect);
std::vector<Vector6d> PredictDisplacementsImpl(const GraspNetworks& nets, const DetectorVolumes& volumes,
                                               const std::vector<Eigen::Isometry3d>& X_WH, int k, int grs_bin,
                                               MlpBackend backend);
double UpsampleConvParityMaxErrorImpl(std::uint64_t seed, int kernel, int channels_in, int channels_out, int side);
void SetOneDnnConvolutionImpl(bool on);
void SetNetworkThreadsImpl(int threads);
TrainResult TrainImpl(const std::vector<TrainingScene>& scenes, const TrainOptions& opt, std::ostream& log,
                      const std::atomic<bool>* stop);
std::vector<std::string> CheckpointSceneNamesImpl(const std::string& checkpoint_path);
LossTerms EvaluateLossesImpl(const GraspNetworks& nets, const std::vector<TrainingScene>& scenes, bool joint,
                             bool bin_conditioning, std::uint64_t seed);

}  // namespace twinpick::planner::learning::internal
