#pragma once
// The LibTorch half of the networks (grasp_networks.cc, torch_nets.cc, trainer.cc,
// weights_file.cc) is the module libtwinpick_torch.so, opened on the first call that needs it
// (twin/module_loader.h): a command that runs no network does not load LibTorch at start-up
// (issue 13). The public functions of grasp_networks.h, network_checks.h, trainer.h and
// weights_file.h are defined on this side and forward to the module's table. Torch-free.
#include <atomic>
#include <cstdint>
#include <memory>
#include <ostream>
#include <string>
#include <vector>

#include "planner/learning/grasp_networks.h"
#include "planner/learning/network_checks.h"
#include "planner/learning/trainer.h"
#include "planner/learning/weights_file.h"

namespace twinpick::planner::learning {

inline constexpr int kTorchModuleVersion = 1;
inline constexpr const char* kTorchModuleName = "twinpick_torch";
inline constexpr const char* kTorchModuleEntry = "twinpick_torch_module";

// The module's functions (the same contracts as the public declarations they implement).
struct TorchModuleTable {
  int version = kTorchModuleVersion;
  std::unique_ptr<GraspNetworks> (*load)(const std::string& path);
  std::unique_ptr<GraspNetworks> (*create_untrained)(std::uint64_t seed);
  void (*save)(const GraspNetworks& nets, const ModelInfo& info, const std::string& path);
  void (*save_with_defect)(const GraspNetworks& nets, const std::string& path, const WeightsFileDefect& defect);
  std::vector<Vector6d> (*predict_displacements)(const GraspNetworks& nets, const DetectorVolumes& volumes,
                                                 const std::vector<Eigen::Isometry3d>& X_WH, int k, int grs_bin,
                                                 MlpBackend backend);
  double (*upsample_conv_parity_max_error)(std::uint64_t seed, int kernel, int channels_in, int channels_out,
                                           int side);
  void (*set_onednn_convolution)(bool on);
  void (*set_network_threads)(int threads);
  TrainResult (*train)(const std::vector<TrainingScene>& scenes, const TrainOptions& opt, std::ostream& log,
                       const std::atomic<bool>* stop);
  std::vector<std::string> (*checkpoint_scene_names)(const std::string& checkpoint_path);
  LossTerms (*evaluate_losses)(const GraspNetworks& nets, const std::vector<TrainingScene>& scenes, bool joint,
                               bool bin_conditioning, std::uint64_t seed);
};

// The module's table, opened once per process. Throws std::runtime_error (module_loader.h) when
// the module is missing or of another version.
const TorchModuleTable& TorchModule();

}  // namespace twinpick::planner::learning

// The module's entry (defined in libtwinpick_torch.so).
extern "C" const twinpick::planner::learning::TorchModuleTable* twinpick_torch_module();
