#pragma once
// `twinpick eval`: the clutter protocol (app/clutter_protocol.h) over M scenes (seeds S .. S+M-1)
// with a named planner and its ablations, checkpointed per trial (a re-run of the same command
// resumes; another configuration in the same folder is refused naming the differing field),
// split into shards for several machines (eval_merge.h joins them), and summarised as
// results.md / results.json / time_histogram.png, written atomically.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "workflows/evaluation/clutter_protocol.h"

namespace twinpick::workflows {

struct EvaluationConfig {
  std::string planner = "oracle";
  int scenario = 1;
  int scenes = 50;
  unsigned long long seed = 0;
  int min_objects = 1;            // objects per scene as generated (the paper: 1-5)
  int max_objects = 5;
  int shard_index = 0;            // this run does the scenes k with k % shard_count == shard_index
  int shard_count = 1;
  std::string out_dir;            // results folder (checkpoint.jsonl, results.md/json, time_histogram.png)
  bool record = false;            // a run directory (log + video) per trial under out_dir/runs
  int threads = 0;                // perception planners' threads (0 = all cores); results do not depend on it
  // Ablations (diffusion only; FACTS §1 Table II) and the planner's weights.
  bool no_grs_sort = false;
  bool no_valid_mask = false;
  bool no_pose_critic = false;   // ablation (diffusion): weights with a pose critic, critic not applied
  bool no_bin_conditioning = false;
  bool no_hand_region_order = false;  // ablation (diffusion): survivors not ordered by the hand-region check
  bool no_pad_overlap_order = false;  // ablation (diffusion): the hand-region order ignores the pad overlap
  bool no_hand_region_defer = false;  // ablation (diffusion): failed-check survivors are tried before the next bin
  std::string weights;            // "" = the planner's default weights
  bool preplace_refine = false;   // re-estimate the in-hand pose at the rack camera before placing
  // What the perception planners' sensors do (issue 10; the oracle plans from ground truth and
  // ignores them): the depth-camera noise model and the pose estimator's error.
  std::string depth_noise = "kinect";   // none, kinect, d435
  std::string pose_error = "default";   // none, default (3 mm, 3 deg, 1 deg) or MM,DEG,DEG
  // The objects the scenes are made of: "" = the shipped catalog; else an object catalog file
  // (docs/objects_and_scenes.md), its "eval" list (e.g. assets/objects/ycb_shared.json).
  std::string catalog;
  // Validate before execute (issue 14; diffusion / baseline): each complete candidate plan runs
  // validate_trials times in the perceived twin of the trial's capture; the first with the 95 %
  // lower bound >= validate_min_success is executed (0 = off).
  int validate_trials = 0;
  double validate_min_success = 0.6;
  int validate_max_plans = 4;
  double ff_threshold = -1.0;      // baseline: the FF detector's quality threshold (-1: the planner's default)
  double critic_threshold = -1.0;  // diffusion: the pose critic's probability a survivor needs (-1: the planner's default)
  int denoising_steps = 0;         // diffusion: reverse steps over the K-step schedule, [1, K] (0: the planner's default)

  void Validate() const;          // throws twinpick::InputError naming the flag and the allowed range
  bool OwnsScene(int k) const { return k % shard_count == shard_index; }
  // The fields a checkpoint must agree on to resume (everything but out_dir and record).
  nlohmann::json Identity() const;
  // The same configuration without its shard (what shards of one evaluation share).
  nlohmann::json GroupIdentity() const;
  std::string Label() const;      // e.g. "diffusion, scenario 1, no GRS sorting"
  std::string Command() const;    // the twinpick command line that reproduces it
  std::string WeightsUsed() const;  // the weights file the planner loads ("" for oracle / scripted)
  // workflows/report/provenance.h: build, weights and catalogue hashes, threads, machine, command.
  nlohmann::json Provenance() const;
};

// Parses "--shard i/N" (0 <= i < N <= 1000); InputError("--shard", ...) otherwise. Shared by eval,
// grasp-eval and datagen-style shard flags.
void ParseShardText(const std::string& text, int* index, int* count);
// The same into the config's shard fields.
void ParseShard(const std::string& text, EvaluationConfig* config);

// The configuration stored in a results.json / checkpoint (Identity()); InputError naming source.
EvaluationConfig ConfigFromJson(const nlohmann::json& j, const std::string& source);

nlohmann::json ToJson(const TrialRecord& t);
TrialRecord TrialFromJson(const nlohmann::json& j);  // throws on a malformed record

// The paper's metrics over a list of trials: SR = successes / trials, CR = successes / objects
// (the objects of every scene as generated), planning time per trial, planner counts.
struct EvaluationSummary {
  int scenes = 0;
  int trials = 0;
  int objects = 0;
  int successes = 0;
  double success_ratio = 0.0;     // SR
  double clear_ratio = 0.0;       // CR
  double time_mean_s = 0.0;       // planning time per trial
  double time_median_s = 0.0;
  double time_p95_s = 0.0;
  double pick_solves_mean = 0.0;  // pick trajectory solves per trial
  double place_solves_mean = 0.0;
  double trajectory_ik_mean_s = 0.0;
  std::map<std::string, int> outcomes;  // class -> trials
  // Joint tracking of the executed plans (per trial: max joint error against the plan) [rad].
  int tracking_trials = 0;
  double tracking_median_rad = 0.0, tracking_p95_rad = 0.0, tracking_max_rad = 0.0;
  int tracking_over_limit = 0;          // trials above twin::JudgeOptions::max_tracking_error_rad
};
EvaluationSummary Summarise(const std::vector<TrialRecord>& trials);
nlohmann::json ToJson(const EvaluationSummary& s);

// Wilson score interval (95 %, z = 1.96) of successes / trials: {lo, hi} in [0, 1]; {0, 1} for
// no trials.
std::pair<double, double> Wilson95(int successes, int trials);

// Linear-interpolated quantile q in [0, 1] of v (0 for an empty v).
double Quantile(std::vector<double> v, double q);

// Runs (or resumes) the evaluation of this shard; returns its trials in (scene, trial) order and
// writes the results into config.out_dir.
std::vector<TrialRecord> RunEvaluation(const EvaluationConfig& config, std::ostream& progress);

// Markdown: the provenance, the summary row, failure classes, time per stage, the scenes.
std::string SummaryMarkdown(const EvaluationConfig& config, const std::vector<TrialRecord>& trials,
                            const nlohmann::json& provenance);

// results.json: config, provenance (config.Provenance() for a fresh run), summary, trials.
nlohmann::json ResultsJson(const EvaluationConfig& config, const std::vector<TrialRecord>& trials,
                           const nlohmann::json& provenance);

// results.md, results.json and time_histogram.png into dir, each atomically.
void WriteResults(const std::string& dir, const EvaluationConfig& config, const std::vector<TrialRecord>& trials);

// The header and one row of the results table (shared with eval_merge).
std::string SummaryTableHeader();
std::string SummaryTableRow(const std::string& label, const EvaluationSummary& s);

}  // namespace twinpick::workflows
