// The LibTorch module's entry: its function table (torch_module.h). Built into
// libtwinpick_torch.so only.
#include "planner/learning/grasp_networks_impl.h"
#include "planner/learning/torch_module.h"

extern "C" const twinpick::planner::learning::TorchModuleTable* twinpick_torch_module() {
  namespace in = twinpick::planner::learning::internal;
  static const twinpick::planner::learning::TorchModuleTable table = {
      twinpick::planner::learning::kTorchModuleVersion,
      in::LoadNetworksImpl,
      in::CreateUntrainedNetworks,
      in::SaveNetworksImpl,
      in::SaveNetworksWithDefectImpl,
      in::PredictDisplacementsImpl,
      in::UpsampleConvParityMaxErrorImpl,
      in::SetOneDnnConvolutionImpl,
      in::SetNetworkThreadsImpl,
      in::TrainImpl,
      in::CheckpointSceneNamesImpl,
      in::EvaluateLossesImpl,
  };
  return &table;
}
