#pragma once
// `twinpick grasp-eval`: the VGN-like floating-hand grasp benchmark on held-out objects. Per scene
// k = 0 .. M-1 (seed S + k): 1-5 objects of the "eval" set in the scenario-1 pick square, cam_pick
// rendered, both TSDF volumes built around the scene's target, the networks' Detect, one grasp
// chosen by the detector (ff: DetectFfGrasps' best by quality; diffusion: SampleGraspPoses from
// the highest GRS bin down, validness mask >= 0.5, highest predicted GRS) and tried with
// twin::RunFloatingGraspTrial. Checkpointed per scene (OUT/checkpoint.jsonl; the same command
// resumes), summarised in OUT/results.md + OUT/results.json, written atomically.
#include <cstdint>
#include <map>
#include <ostream>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <nlohmann/json.hpp>

#include "planner/learning/grasp_networks.h"

namespace twinpick::workflows {

struct GraspEvalConfig {
  std::string detector = "ff";      // "ff" or "diffusion"
  int scenes = 10;                  // M, in [1, 100000]
  unsigned long long seed = 0;      // S: scene k uses seed S + k
  std::string weights;              // weights file ("" = planner::learning::DefaultWeightsPath())
  long long untrained_seed = -1;    // >= 0: freshly initialised networks from this seed (tests only)
  int samples = 32;                 // diffusion: poses sampled per GRS bin, in [1, 4096]
  double validness_mask = 0.5;      // diffusion: a sample's TCP voxel needs at least this validness
  std::string out_dir;              // results folder ("" = the command's default)
  std::string depth_noise = "kinect";  // cam_pick's noise model (issue 10): none, kinect, d435
  std::string objects;              // --objects: catalog JSON or mesh folder ("" = the shipped catalog); its eval list
  bool pose_critic = true;          // diffusion: also mask by the weights' pose critic (when they hold one)
  double quality_threshold = 0.5;   // ff: a grasp's smoothed validness needs at least this, in [0, 1]
                                    // (0.9, VGN's, until 2026-12-21: docs/grasp_eval.md)
  std::string selection = "checked";  // diffusion: "checked", "planner" or "grs" (DiffusionOrder)
  int mask_stats = 0;               // diffusion: per scene, try this many unmasked top-bin samples in the floating
                                    // hand to measure the masks' precision / recall, in [0, 64]
  int shard_index = 0;              // this run does the scenes k with k % shard_count == shard_index
  int shard_count = 1;

  void Validate() const;            // throws twinpick::InputError naming the flag and the allowed range
  bool Untrained() const { return untrained_seed >= 0; }
  std::string WeightsPath() const;  // weights, or the default path
  nlohmann::json Identity() const;  // what a checkpoint must agree on to resume (all but out_dir)
  nlohmann::json GroupIdentity() const;  // Identity() without the shard (what shards of one run share)
  std::string Command() const;      // the command line that reproduces the run
  bool OwnsScene(int k) const { return k % shard_count == shard_index; }
  nlohmann::json Provenance() const;  // workflows/report/provenance.h
};

// The configuration stored in a results.json (Identity()); InputError naming source.
GraspEvalConfig GraspEvalConfigFromJson(const nlohmann::json& j, const std::string& source);

// One scene's trial.
struct GraspTrialRecord {
  int scene_index = 0;
  unsigned long long scene_seed = 0;
  int objects = 0;
  int target_object = 0;
  std::string target_name;
  std::string outcome;              // success, collision, slipped, no_grasp (trial outcomes) or no_detection
  std::string message;
  double target_lift_m = 0.0;
  bool has_grasp = false;
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // the grasp tried (TCP in world)
  double predicted_validness = 0.0; // at the grasp's voxel (ff: smoothed quality)
  double predicted_grs_N = 0.0;
  int detections = 0;               // ff: grasps after threshold + NMS
  int grs_bin = -1;                 // diffusion: the bin the chosen sample came from
  int hand_rank = -1;               // diffusion (checked, planner): the chosen pose's hand-region rank
  bool approach_clear = false;      // diffusion (checked): its open-hand approach meets no camera point
  int samples_drawn = 0;            // diffusion: over every bin tried
  int samples_in_mask = 0;          // diffusion: samples whose TCP voxel passed the validness mask
  // --mask-stats: unmasked samples tried in the floating hand, with what each mask said.
  struct MaskSample {
    bool validness_pass = false;    // TCP voxel validness >= --validness-mask
    double critic = -1.0;           // pose critic probability (-1: no critic)
    bool success = false;           // the floating-hand trial lifted the target
    std::string outcome;            // the floating trial's outcome ("" in records written before it)
    double validness = -1.0;        // TCP voxel validness (-1: outside the volume)
    double grs_N = 0.0;             // predicted GRS at the TCP voxel
    int hand_rank = -1;             // the planner's hand-region rank (pickplace::HandRegionCheck::Rank)
    double pad_overlap_m = -1.0;    // hand-region check: how far the target reaches into the pads
    int region_points = -1;         // hand-region check: target points between the open pads
    int sweep_points = -1;          // hand-region check: target points in the open hand's approach sweep
    int scene_sweep_points = -1;    // the same sweep against every camera point in the cube (neighbours, table)
  };
  std::vector<MaskSample> mask_samples;
  // Wall time per stage [s].
  double scene_s = 0.0;             // generation + settling + model
  double perception_s = 0.0;        // renderer set-up + cam_pick render + both TSDF volumes
  double tsdf_s = 0.0;              // of which: both TSDF volumes + the target cloud
  double detect_s = 0.0;            // encoder + heads
  double select_s = 0.0;            // ff detection, or diffusion sampling + mask + choice
  double trial_s = 0.0;             // floating-hand physics
};

nlohmann::json ToJson(const GraspTrialRecord& t);
GraspTrialRecord GraspTrialFromJson(const nlohmann::json& j);  // throws on a malformed record

struct GraspEvalSummary {
  int trials = 0;                   // one per scene
  int successes = 0;
  int executed = 0;                 // trials with a grasp to try
  double success_rate = 0.0;        // successes / trials (a scene without a grasp counts as a failure)
  double success_rate_executed = 0.0;  // successes / executed
  std::map<std::string, int> outcomes;
  long long samples_drawn = 0, samples_in_mask = 0;
  // --mask-stats: the masks on unmasked samples tried in the floating hand (positive = lifted).
  long long mask_tried = 0, mask_successes = 0;
  long long validness_pass = 0, validness_pass_success = 0, critic_pass = 0, critic_pass_success = 0;
  double scene_mean_s = 0.0, perception_mean_s = 0.0, tsdf_mean_s = 0.0, detect_mean_s = 0.0, select_mean_s = 0.0, trial_mean_s = 0.0;
};
GraspEvalSummary SummariseGraspTrials(const std::vector<GraspTrialRecord>& trials);
nlohmann::json ToJson(const GraspEvalSummary& s);

// results.json (schema twinpick.grasp_eval: config, provenance, networks, summary, trials) and
// results.md into out_dir, atomically. networks: what ran (label, weights, training info).
// merged_from: the shard folders of a merged table ([] for a run).
void WriteGraspEvalResults(const std::string& out_dir, const GraspEvalConfig& config, const nlohmann::json& networks,
                           const std::vector<GraspTrialRecord>& trials, bool complete, const nlohmann::json& provenance,
                           const std::vector<std::string>& merged_from = {});

// Runs (or resumes) this shard of the evaluation; writes config.out_dir/{checkpoint.jsonl, results.md,
// results.json}. networks_label says which networks ran (shown in the results, e.g. the
// weights path or "UNTRAINED (seed 1)"). Progress: one line per scene.
std::vector<GraspTrialRecord> RunGraspEvaluation(const GraspEvalConfig& config,
                                                 const planner::learning::GraspNetworks& nets,
                                                 const std::string& networks_label, std::ostream& progress);

}  // namespace twinpick::workflows
