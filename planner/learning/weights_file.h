#pragma once
// The weights file written by `twinpick train` and read by GraspNetworks::Load: a LibTorch archive
// holding "format_version", the ModelInfo fields ("info.*") and every parameter and buffer of the
// model under its module path ("detector.enc1_w", "diffusion.lin0.weight", ...).
#include <string>

#include "planner/learning/grasp_networks.h"

namespace twinpick::planner::learning {

// Writes nets (created by this library) with info atomically (temp + rename). Throws
// twinpick::InputError(path, ...) when it cannot write.
void SaveGraspNetworks(const GraspNetworks& nets, const ModelInfo& info, const std::string& path);

// For the Load tests: a file with a different format version, a tensor of the wrong shape or a
// tensor left out.
struct WeightsFileDefect {
  int format_version = kModelFormatVersion;
  std::string reshape_tensor;   // this tensor is written with one more row
  std::string omit_tensor;      // this tensor is not written
};
void SaveGraspNetworksWithDefect(const GraspNetworks& nets, const std::string& path, const WeightsFileDefect& defect);

}  // namespace twinpick::planner::learning
