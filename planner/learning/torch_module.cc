// The public network functions, forwarded to the LibTorch module (see torch_module.h).
#include "planner/learning/torch_module.h"

#include <cstdlib>

#include "twin/module_loader.h"

namespace twinpick::planner::learning {

const TorchModuleTable& TorchModule() {
  // Opened on first use. LibTorch's OpenBLAS starts its worker threads when it loads and they spin
  // for a while; the networks run on one thread by default (torch_nets.h), so start it with one
  // unless the user said otherwise.
  static const TorchModuleTable& table = [] () -> const TorchModuleTable& {
    setenv("OPENBLAS_NUM_THREADS", "1", /*overwrite=*/0);
    return twin::OpenModuleTable<TorchModuleTable>(kTorchModuleName, kTorchModuleEntry, kTorchModuleVersion);
  }();
  return table;
}

std::unique_ptr<GraspNetworks> GraspNetworks::Load(const std::string& path) { return TorchModule().load(path); }
std::unique_ptr<GraspNetworks> GraspNetworks::CreateUntrained(std::uint64_t seed) {
  return TorchModule().create_untrained(seed);
}
void SaveGraspNetworks(const GraspNetworks& nets, const ModelInfo& info, const std::string& path) {
  TorchModule().save(nets, info, path);
}
void SaveGraspNetworksWithDefect(const GraspNetworks& nets, const std::string& path, const WeightsFileDefect& defect) {
  TorchModule().save_with_defect(nets, path, defect);
}
std::vector<Vector6d> PredictDisplacements(const GraspNetworks& nets, const DetectorVolumes& volumes,
                                           const std::vector<Eigen::Isometry3d>& X_WH, int k, int grs_bin,
                                           MlpBackend backend) {
  return TorchModule().predict_displacements(nets, volumes, X_WH, k, grs_bin, backend);
}
double UpsampleConvParityMaxError(std::uint64_t seed, int kernel, int channels_in, int channels_out, int side) {
  return TorchModule().upsample_conv_parity_max_error(seed, kernel, channels_in, channels_out, side);
}
void SetOneDnnConvolution(bool on) { TorchModule().set_onednn_convolution(on); }
void SetNetworkThreads(int threads) { TorchModule().set_network_threads(threads); }
TrainResult Train(const std::vector<TrainingScene>& scenes, const TrainOptions& opt, std::ostream& log,
                  const std::atomic<bool>* stop) {
  return TorchModule().train(scenes, opt, log, stop);
}
std::vector<std::string> CheckpointSceneNames(const std::string& checkpoint_path) {
  return TorchModule().checkpoint_scene_names(checkpoint_path);
}
LossTerms EvaluateLosses(const GraspNetworks& nets, const std::vector<TrainingScene>& scenes, bool joint,
                         bool bin_conditioning, std::uint64_t seed) {
  return TorchModule().evaluate_losses(nets, scenes, joint, bin_conditioning, seed);
}

}  // namespace twinpick::planner::learning
