// The shared planner interface: names, option checks, the factory.
#include "planner/pickplace/pick_place_planner.h"

#include "twin/input_error.h"

namespace twinpick::planner::pickplace {
namespace {
const char* kOptions = "pick-place planner options";
}

const char* ToString(FailureClass failure) {
  switch (failure) {
    case FailureClass::kNone: return "none";
    case FailureClass::kNoCandidate: return "no candidate";
    case FailureClass::kInvalidGrasp: return "invalid grasp";
    case FailureClass::kIk: return "IK";
    case FailureClass::kTrajectory: return "trajectory";
    case FailureClass::kPrm: return "PRM";
  }
  return "?";
}

void PlannerOptions::Validate() const {
  std::string why;
  if (!gripper.IsValid(&why)) throw twin::InputError(kOptions, "gripper", why);
  if (!diffik.IsValid(&why)) throw twin::InputError(kOptions, "diffik", why);
  if (batch < 1 || batch > 256) throw twin::InputError(kOptions, "batch", "must be in [1, 256]");
  if (denoising_steps < 1 || denoising_steps > learning::kDiffusionSteps)
    throw twin::InputError(kOptions, "denoising_steps", "must be in [1, " + std::to_string(learning::kDiffusionSteps) + "]");
  if (polish_iterations < 0 || polish_iterations > 1000)
    throw twin::InputError(kOptions, "polish_iterations", "must be in [0, 1000]");
  if (!(validness_threshold >= 0.0 && validness_threshold <= 1.0))
    throw twin::InputError(kOptions, "validness_threshold", "must be in [0, 1]");
  if (max_motion_attempts < 1 || max_motion_attempts > 256)
    throw twin::InputError(kOptions, "max_motion_attempts", "must be in [1, 256]");
  if (!(ff_quality_threshold >= 0.0 && ff_quality_threshold <= 1.0))
    throw twin::InputError(kOptions, "ff_quality_threshold", "must be in [0, 1]");
  if (baseline_max_grasps < 1 || baseline_max_grasps > 1000)
    throw twin::InputError(kOptions, "baseline_max_grasps", "must be in [1, 1000]");
  if (hand_region_min_points < 0) throw twin::InputError(kOptions, "hand_region_min_points", "must be >= 0");
  if (place_yaws < 1 || place_yaws > 360) throw twin::InputError(kOptions, "place_yaws", "must be in [1, 360]");
}

void ValidateRequest(const PickPlaceRequest& r, bool needs_networks) {
  if (!r.model || !r.data || !r.idx || !r.scene)
    throw twin::InputError("pick-place request", "model/data/idx/scene", "must all be set");
  if (!r.perception) throw twin::InputError("pick-place request", "perception", "must be set");
  if (needs_networks && !r.networks && !(r.volumes && r.twist_field))
    throw twin::InputError("pick-place request", "networks", "must be set (or both volumes and twist_field)");
  if (!needs_networks && !r.networks && !r.volumes)
    throw twin::InputError("pick-place request", "networks", "must be set (or volumes)");
  const int t = r.scene->target_object;
  if (t < 0 || t >= static_cast<int>(r.scene->objects.size()) || t >= static_cast<int>(r.idx->object_bodies.size()))
    throw twin::InputError("scene", "target_object", "must index one of the scene's objects");
  r.options.Validate();
}

const learning::DetectorVolumes& RequestVolumes(const PickPlaceRequest& request, learning::DetectorVolumes* storage) {
  if (request.volumes) return *request.volumes;
  *storage = request.networks->Detect(request.perception->scene, request.perception->target);
  return *storage;
}

}  // namespace twinpick::planner::pickplace
