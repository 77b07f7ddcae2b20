#pragma once
// Validation figures of trained networks on held-out scenes (for the model card): the detector at
// the labelled voxels, and the reverse process against the scenes' valid label grasps.
#include <cstdint>
#include <string>
#include <vector>

#include "planner/learning/grasp_networks.h"
#include "planner/learning/training_data.h"

namespace twinpick::planner::learning {

struct ValidationFigures {
  int scenes = 0;
  std::int64_t voxels = 0, positive_voxels = 0;
  double validness_accuracy = 0;     // threshold 0.5, all labelled voxels
  double validness_balanced_accuracy = 0;
  double validness_ap = 0;           // average precision of validness for valid labels
  double grs_mae_N = 0;              // valid labels
  double rotation_error_deg = 0;     // mean, valid labels, nearer of the two symmetric grasps
  double width_mae_mm = 0;
  int sampled_poses = 0;             // SampleGraspPoses outputs (scenes with valid grasps)
  double sample_position_error_mm = 0;   // mean distance TCP -> nearest valid label grasp
  double sample_rotation_error_deg = 0;  // mean rotation error to that nearest grasp
  double sample_within_2cm_30deg = 0;    // share within 2 cm and 30 deg of some valid grasp
  double detect_ms = 0, sample_ms = 0;   // mean wall time per scene
  // Issue 12: the rotation head against the nearest valid label of the same voxel (a voxel holds
  // grasps of several approach angles; the per-label figure above averages them apart).
  double rotation_error_voxel_nearest_deg = 0;
  // The pose critic (when the weights hold one) on the scenes' label grasps, threshold 0.5:
  // valid grasps against the twin's invalid ones (colliding, not held, too weak).
  bool has_critic = false;
  std::int64_t critic_examples = 0;
  double critic_precision = 0, critic_recall = 0, critic_accuracy = 0;
  // The two masks on the reverse-process samples, "good" = within 2 cm and 30 deg of a valid grasp:
  // share passed, and precision / recall of passing for good samples.
  double sample_good = 0;                // share of samples that are good
  double sample_validness_pass = 0, sample_validness_precision = 0, sample_validness_recall = 0;
  double sample_critic_pass = 0, sample_critic_precision = 0, sample_critic_recall = 0;
};

// samples_per_scene poses per scene, conditioned on the scene's highest valid bin (or -1 without
// bin conditioning); at most max_sample_scenes scenes are sampled.
ValidationFigures ComputeValidationFigures(const GraspNetworks& nets, const std::vector<const TrainingScene*>& scenes,
                                           int samples_per_scene, int max_sample_scenes, std::uint64_t seed);

std::string ValidationFiguresJson(const ValidationFigures& f);

}  // namespace twinpick::planner::learning
