// The shared planner interface: names, option checks, the factory.
#include "planner/pickplace/pick_place_planner.h"

#include <cmath>
#include <string>

#include "planner/perception/depth_holes.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {
const char* kOptions = "pick-place planner options";
constexpr int kMinTargetPixels = 20;  // fewer target pixels than this: the target is not seen
}

const char* ToString(FailureClass failure) {
  switch (failure) {
    case FailureClass::kNone: return "none";
    case FailureClass::kNoCandidate: return "no candidate";
    case FailureClass::kInvalidGrasp: return "invalid grasp";
    case FailureClass::kIk: return "IK";
    case FailureClass::kTrajectory: return "trajectory";
    case FailureClass::kPrm: return "PRM";
    case FailureClass::kValidation: return "validation";
  }
  return "?";
}

void PlannerOptions::Validate() const {
  std::string why;
  if (!gripper.IsValid(&why)) throw twinpick::InputError(kOptions, "gripper", why);
  if (!diffik.IsValid(&why)) throw twinpick::InputError(kOptions, "diffik", why);
  if (batch < 1 || batch > 256) throw twinpick::InputError(kOptions, "batch", "must be in [1, 256]");
  if (denoising_steps < 1 || denoising_steps > learning::kDiffusionSteps)
    throw twinpick::InputError(kOptions, "denoising_steps", "must be in [1, " + std::to_string(learning::kDiffusionSteps) + "]");
  if (polish_iterations < 0 || polish_iterations > 1000)
    throw twinpick::InputError(kOptions, "polish_iterations", "must be in [0, 1000]");
  if (!(validness_threshold >= 0.0 && validness_threshold <= 1.0))
    throw twinpick::InputError(kOptions, "validness_threshold", "must be in [0, 1]");
  if (!(critic_threshold >= 0.0 && critic_threshold <= 1.0))
    throw twinpick::InputError(kOptions, "critic_threshold", "must be in [0, 1]");
  if (threads < 0 || threads > 64) throw twinpick::InputError(kOptions, "threads", "must be in [0, 64] (0 = all cores)");
  if (max_motion_attempts < 1 || max_motion_attempts > 256)
    throw twinpick::InputError(kOptions, "max_motion_attempts", "must be in [1, 256]");
  if (!(ff_quality_threshold >= 0.0 && ff_quality_threshold <= 1.0))
    throw twinpick::InputError(kOptions, "ff_quality_threshold", "must be in [0, 1]");
  if (baseline_max_grasps < 1 || baseline_max_grasps > 1000)
    throw twinpick::InputError(kOptions, "baseline_max_grasps", "must be in [1, 1000]");
  if (hand_region.min_region_points < 0)
    throw twinpick::InputError(kOptions, "hand_region.min_region_points", "must be >= 0");
  if (hand_region.min_sweep_points < 1)
    throw twinpick::InputError(kOptions, "hand_region.min_sweep_points", "must be >= 1");
  if (!(hand_region.sweep_inset_m >= 0.0 && hand_region.sweep_inset_m <= 0.01))
    throw twinpick::InputError(kOptions, "hand_region.sweep_inset_m", "must be in [0, 0.01] m");
  if (!(hand_region.min_pad_overlap_m >= 0.0 && hand_region.min_pad_overlap_m <= 0.1))
    throw twinpick::InputError(kOptions, "hand_region.min_pad_overlap_m", "must be in [0, 0.1] m");
  if (!(hand_region.max_outline_angle_rad > 0.0 && hand_region.max_outline_angle_rad <= 1.5707963267948966))
    throw twinpick::InputError(kOptions, "hand_region.max_outline_angle_rad", "must be in (0, pi/2] rad");
  if (place_yaws < 1 || place_yaws > 360) throw twinpick::InputError(kOptions, "place_yaws", "must be in [1, 360]");
  if (!depth_world.IsValid(&why)) throw twinpick::InputError(kOptions, "depth_world", why);
  if (!(pick_region_margin_m >= 0.0 && pick_region_margin_m <= 0.3))
    throw twinpick::InputError(kOptions, "pick_region_margin_m", "must be in [0, 0.3] m");
  if (fill_depth_holes_px < 0 || fill_depth_holes_px > 10)
    throw twinpick::InputError(kOptions, "fill_depth_holes_px", "must be in [0, 10] px");
  if (!(robot_filter_margin_m >= 0.0 && robot_filter_margin_m <= 0.1))
    throw twinpick::InputError(kOptions, "robot_filter_margin_m", "must be in [0, 0.1] m");
  if (!(carried_margin_m >= 0.0 && carried_margin_m <= 0.05))
    throw twinpick::InputError(kOptions, "carried_margin_m", "must be in [0, 0.05] m");
}

RequestTargetProblem SeenTargetProblem(const PickPlaceRequest& r) {
  // The target seen in frames[0] (enough pixels with its label and a depth).
  int seen = 0;
  const perception::DepthImage& first = r.frames[0];
  for (size_t i = 0; i < first.mask.size(); ++i)
    if (first.mask[i] == r.target_label && first.depth_m[i] > 0.0f) ++seen;
  if (seen < kMinTargetPixels)
    return {"frames[0].mask", "only " + std::to_string(seen) + " pixel(s) with the target's label " +
                                  std::to_string(r.target_label) + " and a depth; at least " +
                                  std::to_string(kMinTargetPixels) + " are needed"};
  // The pose estimate inside the pick square grown by the region margin.
  const Eigen::Vector3d p = r.target.X_WO.translation();
  const double half = 0.5 * r.cell->pick_area_side_m + r.options.pick_region_margin_m;
  const Eigen::Vector2d c = r.cell->pick_area_centre_W_m;
  if (std::abs(p.x() - c.x()) > half || std::abs(p.y() - c.y()) > half || p.z() < r.cell->table_top_z_m - 0.05 ||
      p.z() > r.cell->table_top_z_m + 0.40)
    return {"target.X_WO", "position (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
                               std::to_string(p.z()) + ") m is outside the pick region: x in [" +
                               std::to_string(c.x() - half) + ", " + std::to_string(c.x() + half) + "], y in [" +
                               std::to_string(c.y() - half) + ", " + std::to_string(c.y() + half) +
                               "], z within [-0.05, 0.40] m of the table"};
  return {};
}

void ValidateRequest(const PickPlaceRequest& r, bool needs_networks) {
  const char* kRequest = "pick-place request";
  if (!r.cell || !r.cell->model || !r.cell->data) throw twinpick::InputError(kRequest, "cell", "must be set (the static cell)");
  if (needs_networks && !r.networks && !(r.volumes && r.twist_field))
    throw twinpick::InputError(kRequest, "networks", "must be set (or both volumes and twist_field)");
  if (!needs_networks && !r.networks && !r.volumes)
    throw twinpick::InputError(kRequest, "networks", "must be set (or volumes)");
  // Frames: valid images, each with a mask; the target seen in frames[0].
  if (r.frames.empty()) throw twinpick::InputError(kRequest, "frames", "at least one depth frame is needed");
  std::string why;
  for (size_t f = 0; f < r.frames.size(); ++f) {
    const std::string field = "frames[" + std::to_string(f) + "]";
    if (!r.frames[f].IsValid(&why)) throw twinpick::InputError(kRequest, field, why);
    if (r.frames[f].mask.empty()) throw twinpick::InputError(kRequest, field + ".mask", "every frame needs the target's mask");
  }
  if (r.target_label == 0) throw twinpick::InputError(kRequest, "target_label", "must be in [1, 65535] (0 is the background)");
  const Eigen::Matrix3d R = r.target.X_WO.linear();
  if (!r.target.X_WO.matrix().allFinite() || (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff() > 1e-6)
    throw twinpick::InputError(kRequest, "target.X_WO", "must be a finite rigid transform");
  if (!r.q_capture_rad.allFinite()) throw twinpick::InputError(kRequest, "q_capture_rad", "must be finite");
  if (!r.target.upright_axis_O.allFinite() || r.target.upright_axis_O.norm() < 1e-9)
    throw twinpick::InputError(kRequest, "target.upright_axis_O", "must be a finite non-zero vector");
  const RequestTargetProblem problem = SeenTargetProblem(r);
  if (!problem.field.empty()) throw twinpick::InputError(kRequest, problem.field, problem.message);
  r.options.Validate();
}

perception::PerceptionInput RequestPerception(const PickPlaceRequest& request) {
  const perception::DepthImage filled = perception::FillDepthHoles(request.frames[0], request.options.fill_depth_holes_px);
  const int target_index = static_cast<int>(request.target_label) - 1;
  const Eigen::Vector3d p_estimate_W = request.target.X_WO.translation();
  perception::PerceptionInput input =
      perception::BuildPerceptionInput(filled, target_index, p_estimate_W, request.cell->table_top_z_m);
  // The volumes are centred on the pose estimate's origin, as in training, unless the observed
  // object lies more than kVolumeRecentre_m from it: an object whose frame origin is not at its
  // centre (scanned meshes) would sit off-centre in the cube the networks were trained on.
  Eigen::Vector2d c;
  if (perception::ObservedTopBandCentre(input.target_cloud_W_m, request.cell->table_top_z_m, &c) &&
      (c - p_estimate_W.head<2>()).norm() > kVolumeRecentre_m)
    input = perception::BuildPerceptionInput(filled, target_index, Eigen::Vector3d(c.x(), c.y(), p_estimate_W.z()),
                                             request.cell->table_top_z_m);
  return input;
}

const learning::DetectorVolumes& RequestVolumes(const PickPlaceRequest& request,
                                                const perception::PerceptionInput& perception,
                                                learning::DetectorVolumes* storage) {
  if (request.volumes) return *request.volumes;
  *storage = request.networks->Detect(perception.scene, perception.target);
  return *storage;
}

}  // namespace twinpick::planner::pickplace
