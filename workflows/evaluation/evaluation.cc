#include "workflows/evaluation/evaluation.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <numeric>
#include <sstream>

#include "planner/learning/grasp_networks.h"
#include "planner/parallel/parallel_for.h"
#include "workflows/report/histogram_image.h"
#include "workflows/report/provenance.h"
#include "workflows/evaluation/scene_planning.h"
#include "twin/atomic_file.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/judge.h"
#include "twin/pose_estimate.h"
#include "twin/render/depth_noise.h"
#include "twin/object_catalog.h"

namespace twinpick::workflows {
namespace {

// A threshold as the user would type it ("0.7", "0.85").
std::string ThresholdText(double value) {
  std::ostringstream os;
  os << value;
  return os.str();
}

namespace fs = std::filesystem;

constexpr const char* kCheckpointSchema = "twinpick.eval_checkpoint";
constexpr int kCheckpointVersion = 2;

nlohmann::json PoseJson(const twin::PoseWxyz& p) { return {{"p_m", p.p_m}, {"quat_wxyz", p.quat_wxyz}}; }

twin::PoseWxyz PoseFromJson(const nlohmann::json& j) {
  twin::PoseWxyz p;
  p.p_m = j.at("p_m").get<std::array<double, 3>>();
  p.quat_wxyz = j.at("quat_wxyz").get<std::array<double, 4>>();
  return p;
}

// The first field where two identities differ ("" when equal).
std::string FirstDifference(const nlohmann::json& a, const nlohmann::json& b) {
  for (const auto& [k, v] : a.items())
    if (!b.contains(k) || b.at(k) != v) return k;
  for (const auto& [k, v] : b.items())
    if (!a.contains(k)) return k;
  return "";
}

// The checkpoint's earlier trials of this configuration; rewrites the file without a torn last
// line. Throws InputError naming the differing field for another configuration.
std::vector<TrialRecord> LoadCheckpoint(const std::string& path, const EvaluationConfig& config) {
  std::ifstream in(path);
  std::string line;
  std::getline(in, line);
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(line);
  } catch (const std::exception&) {
    throw twinpick::InputError(path, "header", "not an evaluation checkpoint; use another --out");
  }
  if (header.value("schema", "") != kCheckpointSchema || header.value("version", 0) != kCheckpointVersion)
    throw twinpick::InputError(path, "schema", "not a version-2 evaluation checkpoint; use another --out");
  const nlohmann::json want = config.Identity();
  const std::string diff = FirstDifference(header.at("config"), want);
  if (!diff.empty())
    throw twinpick::InputError(path, diff,
                           "the folder holds an evaluation with " + diff + " = " +
                               (header.at("config").contains(diff) ? header.at("config").at(diff).dump() : "(unset)") +
                               ", this command has " + (want.contains(diff) ? want.at(diff).dump() : "(unset)") +
                               "; re-run with the same flags to resume, or use another --out");
  RequireCheckpointProvenance(header, config.Provenance(), path);
  std::vector<TrialRecord> trials;
  std::string good = line + "\n";
  while (std::getline(in, line)) {
    if (line.empty()) continue;
    try {
      trials.push_back(TrialFromJson(nlohmann::json::parse(line)));
      good += line + "\n";
    } catch (const std::exception&) {
      break;  // a torn last line from an interrupted run: that trial is redone
    }
  }
  in.close();
  twin::WriteFileAtomic(path, good);
  return trials;
}

// The perception planners' options of the configuration: weights, ablations, sensors.
PlanSceneOptions EvalPlanOptions(const EvaluationConfig& config) {
  PlanSceneOptions options;
  options.weights_path = config.weights;
  options.planner.ablations.grs_sorting = !config.no_grs_sort;
  options.planner.ablations.validness_mask = !config.no_valid_mask;
  options.planner.ablations.pose_critic = !config.no_pose_critic;
  options.planner.ablations.bin_conditioning = !config.no_bin_conditioning;
  options.planner.ablations.hand_region_order = !config.no_hand_region_order;
  options.planner.ablations.pad_overlap_order = !config.no_pad_overlap_order;
  options.planner.ablations.hand_region_defer = !config.no_hand_region_defer;
  if (config.ff_threshold >= 0.0) options.planner.ff_quality_threshold = config.ff_threshold;
  if (config.critic_threshold >= 0.0) options.planner.critic_threshold = config.critic_threshold;
  if (config.denoising_steps > 0) options.planner.denoising_steps = config.denoising_steps;
  options.sensors.depth_noise = config.depth_noise;
  options.sensors.pose_error = twin::ParsePoseErrorModel(config.pose_error);
  options.planner.threads = config.threads;
  options.validation.enabled = config.validate_trials > 0;
  options.validation.monte_carlo.trials = std::max(1, config.validate_trials);
  options.validation.monte_carlo.min_success = config.validate_min_success;
  options.validation.monte_carlo.seed = config.seed;
  options.validation.max_candidates = config.validate_max_plans;
  return options;
}

// The planner the evaluation runs, with the configuration's options and each trial's own seeds:
// the planner's random draws and the camera's noise come from the scene's seed and the trial's
// index (TrialSeed), so every trial draws afresh (one fixed planner seed reused the same draws in
// every trial: the whole evaluation's SR then moved with that one seed, docs/results.md) and a
// trial is the same whatever --seed, --scenes or --shard ran it.
TrialPlanner MakeEvalPlanner(const EvaluationConfig& config, const PlanSceneOptions& options) {
  return [planner = config.planner, options](const twin::Scene& scene, int trial) {
    PlanSceneOptions o = options;
    o.planner.seed = TrialSeed(scene.seed, trial, 1);
    o.sensors.seed = TrialSeed(scene.seed, trial, 2);
    return PlanScene(planner, scene, o);
  };
}

std::string Percent(double ratio) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(1) << 100.0 * ratio;
  return s.str();
}

}  // namespace

void ParseShardText(const std::string& text, int* index, int* count) {
  const auto bad = [&text]() {
    return twinpick::InputError("--shard", "shard", "'" + text + "' must be i/N with 0 <= i < N <= 1000, e.g. 0/4");
  };
  const size_t slash = text.find('/');
  if (slash == std::string::npos || slash == 0 || slash + 1 >= text.size()) throw bad();
  const std::string a = text.substr(0, slash), b = text.substr(slash + 1);
  if (a.find_first_not_of("0123456789") != std::string::npos || b.find_first_not_of("0123456789") != std::string::npos ||
      a.size() > 4 || b.size() > 4)
    throw bad();
  const int i = std::stoi(a), n = std::stoi(b);
  if (n < 1 || n > 1000 || i >= n) throw bad();
  *index = i;
  *count = n;
}

void ParseShard(const std::string& text, EvaluationConfig* config) {
  ParseShardText(text, &config->shard_index, &config->shard_count);
}

void EvaluationConfig::Validate() const {
  CheckPlannerName(planner);
  if (scenario < 1 || scenario > 3) throw twinpick::InputError("--scenario", "scenario", "must be 1, 2 or 3");
  if (scenes < 1 || scenes > 100000) throw twinpick::InputError("--scenes", "scenes", "must be in [1, 100000]");
  if (threads < 0 || threads > 64) throw twinpick::InputError("--threads", "threads", "must be in [0, 64] (0 = all cores)");
  if (min_objects < 1 || min_objects > 5) throw twinpick::InputError("--min-objects", "min_objects", "must be in [1, 5]");
  if (max_objects < min_objects || max_objects > 5)
    throw twinpick::InputError("--max-objects", "max_objects", "must be in [--min-objects, 5]");
  if (shard_count < 1 || shard_count > 1000 || shard_index < 0 || shard_index >= shard_count)
    throw twinpick::InputError("--shard", "shard", "must be i/N with 0 <= i < N <= 1000");
  if (out_dir.empty()) throw twinpick::InputError("--out", "out", "must name a folder");
  const std::pair<bool, const char*> ablations[] = {
      {no_grs_sort, "--no-grs-sort"}, {no_valid_mask, "--no-valid-mask"}, {no_pose_critic, "--no-pose-critic"}, {no_bin_conditioning, "--no-bin-conditioning"},
      {no_hand_region_order, "--no-hand-region-order"}, {no_pad_overlap_order, "--no-pad-overlap-order"},
      {no_hand_region_defer, "--no-hand-region-defer"}};
  for (const auto& [on, flag] : ablations)
    if (on && planner != "diffusion")
      throw twinpick::InputError(flag, "planner", "is an ablation of --planner diffusion only (got " + planner + ")");
  if (!weights.empty()) {
    if (planner != "diffusion" && planner != "baseline")
      throw twinpick::InputError("--weights", "planner", "applies to --planner diffusion or baseline only (got " + planner + ")");
    if (!fs::is_regular_file(weights)) throw twinpick::InputError("--weights", "weights", "no such file: " + weights);
  }
  render::DepthNoiseByName(depth_noise);
  twin::ParsePoseErrorModel(pose_error);
  if (validate_trials != 0) {
    if (planner != "diffusion" && planner != "baseline")
      throw twinpick::InputError("--validate-trials", "planner", "validates the perception planners' plans (diffusion, baseline), got " + planner);
    EvalPlanOptions(*this).validation.Validate();
  }
  if (ff_threshold != -1.0) {
    if (planner != "baseline")
      throw twinpick::InputError("--ff-threshold", "planner", "applies to --planner baseline only (got " + planner + ")");
    if (!(ff_threshold >= 0.0 && ff_threshold <= 1.0))
      throw twinpick::InputError("--ff-threshold", "ff_threshold", "must be in [0, 1]");
  }
  if (critic_threshold != -1.0) {
    if (planner != "diffusion")
      throw twinpick::InputError("--critic-threshold", "planner", "applies to --planner diffusion only (got " + planner + ")");
    if (no_pose_critic)
      throw twinpick::InputError("--critic-threshold", "no_pose_critic", "cannot be combined with --no-pose-critic");
    if (!(critic_threshold >= 0.0 && critic_threshold <= 1.0))
      throw twinpick::InputError("--critic-threshold", "critic_threshold", "must be in [0, 1]");
  }
  CheckDenoisingStepsFlag(planner, denoising_steps);
  if (preplace_refine && record)
    throw twinpick::InputError("--preplace-refine", "record", "cannot be combined with --record (no video of a split execution)");
  if (!catalog.empty() && twin::LoadObjectsArgument(catalog).eval.empty())
    throw twinpick::InputError(catalog, "eval", "must list at least one object (the evaluation's objects)");
}

nlohmann::json EvaluationConfig::GroupIdentity() const {
  nlohmann::json j = {{"planner", planner},         {"scenario", scenario},
          {"scenes", scenes},           {"seed", seed},
          {"min_objects", min_objects}, {"max_objects", max_objects},
          {"no_grs_sort", no_grs_sort}, {"no_valid_mask", no_valid_mask}, {"no_pose_critic", no_pose_critic},
          {"no_bin_conditioning", no_bin_conditioning}, {"weights", weights},
          {"preplace_refine", preplace_refine}, {"depth_noise", depth_noise},
          {"pose_error", pose_error}};
  // Only when set, so checkpoints of the shipped objects keep their identity.
  if (no_hand_region_order) j["no_hand_region_order"] = true;
  if (no_pad_overlap_order) j["no_pad_overlap_order"] = true;
  if (no_hand_region_defer) j["no_hand_region_defer"] = true;
  if (!catalog.empty()) j["catalog"] = catalog;
  if (ff_threshold >= 0.0) j["ff_threshold"] = ff_threshold;
  if (critic_threshold >= 0.0) j["critic_threshold"] = critic_threshold;
  if (denoising_steps > 0) j["denoising_steps"] = denoising_steps;
  if (validate_trials > 0)
    j["validate"] = {{"trials", validate_trials}, {"min_success", validate_min_success}, {"max_plans", validate_max_plans}};
  return j;
}

std::string EvaluationConfig::WeightsUsed() const {
  if (planner == "oracle" || planner == "scripted") return "";
  return weights.empty() ? planner::learning::DefaultWeightsPath() : weights;
}

nlohmann::json EvaluationConfig::Provenance() const {
  ProvenanceInputs inputs;
  inputs.command = Command();
  inputs.weights_path = WeightsUsed();
  inputs.catalog_arg = catalog;
  inputs.threads = planner == "diffusion" ? planner::parallel::ResolveThreads(threads) : 1;
  return MakeProvenance(inputs);
}

nlohmann::json EvaluationConfig::Identity() const {
  nlohmann::json j = GroupIdentity();
  j["shard"] = std::to_string(shard_index) + "/" + std::to_string(shard_count);
  return j;
}

std::string EvaluationConfig::Label() const {
  std::string s = planner + ", scenario " + std::to_string(scenario);
  if (no_grs_sort) s += ", no GRS sorting";
  if (no_valid_mask) s += ", no validness mask";
  if (no_pose_critic) s += ", no pose critic";
  if (no_bin_conditioning) s += ", no bin conditioning";
  if (no_hand_region_order) s += ", no hand-region order";
  if (no_pad_overlap_order) s += ", no pad-overlap order";
  if (no_hand_region_defer) s += ", no hand-region defer";
  if (ff_threshold >= 0.0) s += ", FF threshold " + ThresholdText(ff_threshold);
  if (critic_threshold >= 0.0) s += ", critic threshold " + ThresholdText(critic_threshold);
  if (denoising_steps > 0) s += ", " + std::to_string(denoising_steps) + " denoising steps";
  if (!weights.empty()) s += ", weights " + fs::path(weights).filename().string();
  if (preplace_refine) s += ", pre-place refinement";
  if (validate_trials > 0) s += ", validated before execution (" + std::to_string(validate_trials) + " runs)";
  if (!catalog.empty()) s += ", objects " + fs::path(catalog).filename().string();
  if (planner == "oracle" || planner == "scripted")
    s += ", ground truth";
  else if (depth_noise.empty())
    s += ", ground-truth world (before issue 10)";
  else
    s += ", sensors: depth " + depth_noise + ", pose error " + twin::ParsePoseErrorModel(pose_error).ToString();
  return s;
}

std::string EvaluationConfig::Command() const {
  std::ostringstream c;
  c << "twinpick eval --planner " << planner << " --scenario " << scenario << " --scenes " << scenes << " --seed "
    << seed;
  if (min_objects != 1) c << " --min-objects " << min_objects;
  if (max_objects != 5) c << " --max-objects " << max_objects;
  if (shard_count > 1) c << " --shard " << shard_index << "/" << shard_count;
  if (no_grs_sort) c << " --no-grs-sort";
  if (no_valid_mask) c << " --no-valid-mask";
  if (no_pose_critic) c << " --no-pose-critic";
  if (no_bin_conditioning) c << " --no-bin-conditioning";
  if (no_hand_region_order) c << " --no-hand-region-order";
  if (no_pad_overlap_order) c << " --no-pad-overlap-order";
  if (no_hand_region_defer) c << " --no-hand-region-defer";
  if (!weights.empty()) c << " --weights " << weights;
  if (preplace_refine) c << " --preplace-refine";
  if (!depth_noise.empty() && depth_noise != "kinect") c << " --depth-noise " << depth_noise;
  if (!pose_error.empty() && pose_error != "default") c << " --pose-error " << pose_error;
  if (!catalog.empty()) c << " --objects " << catalog;
  if (ff_threshold >= 0.0) c << " --ff-threshold " << ff_threshold;
  if (critic_threshold >= 0.0) c << " --critic-threshold " << critic_threshold;
  if (denoising_steps > 0) c << " --denoising-steps " << denoising_steps;
  if (validate_trials > 0)
    c << " --validate-trials " << validate_trials << " --validate-min-success " << validate_min_success << " --max-validations "
      << validate_max_plans;
  return c.str();
}

EvaluationConfig ConfigFromJson(const nlohmann::json& j, const std::string& source) {
  EvaluationConfig c;
  try {
    c.planner = j.at("planner").get<std::string>();
    c.scenario = j.at("scenario").get<int>();
    c.scenes = j.at("scenes").get<int>();
    c.seed = j.at("seed").get<unsigned long long>();
    c.min_objects = j.at("min_objects").get<int>();
    c.max_objects = j.at("max_objects").get<int>();
    c.no_grs_sort = j.at("no_grs_sort").get<bool>();
    c.no_valid_mask = j.at("no_valid_mask").get<bool>();
    c.no_pose_critic = j.value("no_pose_critic", false);
    c.no_bin_conditioning = j.at("no_bin_conditioning").get<bool>();
    c.no_hand_region_order = j.value("no_hand_region_order", false);
    c.no_pad_overlap_order = j.value("no_pad_overlap_order", false);
    c.no_hand_region_defer = j.value("no_hand_region_defer", false);
    c.weights = j.at("weights").get<std::string>();
    c.preplace_refine = j.at("preplace_refine").get<bool>();
    // Results from before issue 10 planned against the ground-truth world and name no sensors:
    // "" marks them (Label says so).
    c.depth_noise = j.value("depth_noise", std::string());
    c.pose_error = j.value("pose_error", std::string());
    c.catalog = j.value("catalog", std::string());
    c.ff_threshold = j.value("ff_threshold", -1.0);
    c.critic_threshold = j.value("critic_threshold", -1.0);
    c.denoising_steps = j.value("denoising_steps", 0);
    if (j.contains("validate")) {
      c.validate_trials = j.at("validate").at("trials").get<int>();
      c.validate_min_success = j.at("validate").at("min_success").get<double>();
      c.validate_max_plans = j.at("validate").at("max_plans").get<int>();
    }
    if (j.contains("shard")) ParseShard(j.at("shard").get<std::string>(), &c);
  } catch (const twinpick::InputError&) {
    throw;
  } catch (const std::exception& e) {
    throw twinpick::InputError(source, "config", std::string("malformed evaluation configuration: ") + e.what());
  }
  return c;
}

nlohmann::json ToJson(const TrialRecord& t) {
  nlohmann::json j = {{"scene_index", t.scene_index},
                      {"scene_seed", t.scene_seed},
                      {"trial", t.trial},
                      {"scene_objects", t.scene_objects},
                      {"objects_left", t.objects_left},
                      {"target", t.target},
                      {"target_original_index", t.target_original_index},
                      {"outcome", t.outcome},
                      {"message", t.message},
                      {"plan_message", t.plan_message},
                      {"plan_s", t.plan_s},
                      {"motion_s", t.motion_s},
                      {"tracking_max_rad", t.tracking_max_rad},
                      {"pick_trajectory_solves", t.pick_trajectory_solves},
                      {"place_trajectory_solves", t.place_trajectory_solves},
                      {"trajectory_ik_s", t.trajectory_ik_s},
                      {"grs_bin_used", t.grs_bin_used},
                      {"consecutive_failures", t.consecutive_failures},
                      {"scene_done", t.scene_done},
                      {"run_dir", t.run_dir},
                      {"networks", t.networks}};
  j["stage_s"] = nlohmann::json::object();
  for (const auto& [k, v] : t.stage_s) j["stage_s"][k] = v;
  if (t.explained) j["in_hand"] = ToJson(t.explanation);
  j["left_after"] = nlohmann::json::array();
  for (const auto& o : t.left_after) j["left_after"].push_back({{"index", o.original_index}, {"X_WO", PoseJson(o.X_WO)}});
  return j;
}

TrialRecord TrialFromJson(const nlohmann::json& j) {
  TrialRecord t;
  t.scene_index = j.at("scene_index").get<int>();
  t.scene_seed = j.at("scene_seed").get<unsigned long long>();
  t.trial = j.at("trial").get<int>();
  t.scene_objects = j.at("scene_objects").get<int>();
  t.objects_left = j.at("objects_left").get<int>();
  t.target = j.at("target").get<std::string>();
  t.target_original_index = j.at("target_original_index").get<int>();
  t.outcome = j.at("outcome").get<std::string>();
  t.message = j.at("message").get<std::string>();
  t.plan_message = j.value("plan_message", "");  // absent before 2026-12-21
  t.plan_s = j.at("plan_s").get<double>();
  t.motion_s = j.at("motion_s").get<double>();
  t.tracking_max_rad = j.value("tracking_max_rad", -1.0);  // absent before issue 11
  t.pick_trajectory_solves = j.at("pick_trajectory_solves").get<int>();
  t.place_trajectory_solves = j.at("place_trajectory_solves").get<int>();
  t.trajectory_ik_s = j.at("trajectory_ik_s").get<double>();
  t.grs_bin_used = j.value("grs_bin_used", -1);  // absent before 2026-12-20
  t.consecutive_failures = j.at("consecutive_failures").get<int>();
  t.scene_done = j.at("scene_done").get<bool>();
  t.run_dir = j.value("run_dir", "");
  t.networks = j.value("networks", "");
  for (const auto& [k, v] : j.at("stage_s").items()) t.stage_s.emplace_back(k, v.get<double>());
  if (j.contains("in_hand")) {
    t.explained = true;
    t.explanation = DropExplanationFromJson(j.at("in_hand"));
  }
  for (const auto& o : j.at("left_after")) t.left_after.push_back({o.at("index").get<int>(), PoseFromJson(o.at("X_WO"))});
  return t;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

EvaluationSummary Summarise(const std::vector<TrialRecord>& trials) {
  EvaluationSummary s;
  std::map<int, int> scene_objects;  // scene index -> objects as generated
  std::vector<double> times, tracking;
  const double tracking_limit_rad = twin::JudgeOptions{}.max_tracking_error_rad;
  for (const auto& t : trials) {
    if (t.tracking_max_rad >= 0.0) {
      tracking.push_back(t.tracking_max_rad);
      s.tracking_over_limit += t.tracking_max_rad > tracking_limit_rad;
    }
    scene_objects[t.scene_index] = t.scene_objects;
    s.successes += t.outcome == "success";
    ++s.outcomes[t.outcome];
    times.push_back(t.plan_s);
    s.pick_solves_mean += t.pick_trajectory_solves;
    s.place_solves_mean += t.place_trajectory_solves;
    s.trajectory_ik_mean_s += t.trajectory_ik_s;
  }
  s.trials = static_cast<int>(trials.size());
  s.scenes = static_cast<int>(scene_objects.size());
  for (const auto& [k, n] : scene_objects) s.objects += n;
  if (s.trials > 0) {
    s.success_ratio = static_cast<double>(s.successes) / s.trials;
    s.time_mean_s = std::accumulate(times.begin(), times.end(), 0.0) / s.trials;
    s.pick_solves_mean /= s.trials;
    s.place_solves_mean /= s.trials;
    s.trajectory_ik_mean_s /= s.trials;
  }
  if (s.objects > 0) s.clear_ratio = static_cast<double>(s.successes) / s.objects;
  s.time_median_s = Quantile(times, 0.5);
  s.time_p95_s = Quantile(times, 0.95);
  s.tracking_trials = static_cast<int>(tracking.size());
  s.tracking_median_rad = Quantile(tracking, 0.5);
  s.tracking_p95_rad = Quantile(tracking, 0.95);
  s.tracking_max_rad = tracking.empty() ? 0.0 : *std::max_element(tracking.begin(), tracking.end());
  return s;
}

std::pair<double, double> Wilson95(int successes, int trials) {
  if (trials <= 0) return {0.0, 1.0};
  const double z = 1.96, n = trials, p = static_cast<double>(successes) / n;
  const double centre = p + z * z / (2.0 * n);
  const double half = z * std::sqrt(p * (1.0 - p) / n + z * z / (4.0 * n * n));
  const double denom = 1.0 + z * z / n;
  return {std::max(0.0, (centre - half) / denom), std::min(1.0, (centre + half) / denom)};
}

nlohmann::json ToJson(const EvaluationSummary& s) {
  const auto [lo, hi] = Wilson95(s.successes, s.trials);
  const auto [cr_lo, cr_hi] = Wilson95(s.successes, s.objects);
  return {{"scenes", s.scenes},
          {"success_ratio_wilson95", {lo, hi}},
          {"clear_ratio_wilson95", {cr_lo, cr_hi}},
          {"trials", s.trials},
          {"objects", s.objects},
          {"successes", s.successes},
          {"success_ratio", s.success_ratio},
          {"clear_ratio", s.clear_ratio},
          {"time_mean_s", s.time_mean_s},
          {"time_median_s", s.time_median_s},
          {"time_p95_s", s.time_p95_s},
          {"pick_trajectory_solves_mean", s.pick_solves_mean},
          {"place_trajectory_solves_mean", s.place_solves_mean},
          {"trajectory_ik_mean_s", s.trajectory_ik_mean_s},
          {"outcomes", s.outcomes},
          {"tracking", {{"trials", s.tracking_trials},
                        {"median_rad", s.tracking_median_rad},
                        {"p95_rad", s.tracking_p95_rad},
                        {"max_rad", s.tracking_max_rad},
                        {"over_limit", s.tracking_over_limit}}}};
}

std::string SummaryTableHeader() {
  return "| evaluation | scenes | trials | objects | successes | SR % | SR 95 % interval | CR % | CR 95 % interval | "
         "time mean s | median s | p95 s | pick traj solves | place traj solves | traj IK s |\n"
         "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
}

std::string SummaryTableRow(const std::string& label, const EvaluationSummary& s) {
  const auto [sr_lo, sr_hi] = Wilson95(s.successes, s.trials);
  const auto [cr_lo, cr_hi] = Wilson95(s.successes, s.objects);
  std::ostringstream r;
  r << "| " << label << " | " << s.scenes << " | " << s.trials << " | " << s.objects << " | " << s.successes << " | "
    << Percent(s.success_ratio) << " | " << Percent(sr_lo) << "-" << Percent(sr_hi) << " | " << Percent(s.clear_ratio)
    << " | " << Percent(cr_lo) << "-" << Percent(cr_hi) << " | "
    << std::fixed << std::setprecision(3)
    << s.time_mean_s << " | " << s.time_median_s << " | " << s.time_p95_s << " | " << std::setprecision(1)
    << s.pick_solves_mean << " | " << s.place_solves_mean << " | " << std::setprecision(3) << s.trajectory_ik_mean_s
    << " |\n";
  return r.str();
}

std::string SummaryMarkdown(const EvaluationConfig& config, const std::vector<TrialRecord>& trials,
                            const nlohmann::json& provenance) {
  const EvaluationSummary s = Summarise(trials);
  std::ostringstream md;
  md << "# Evaluation: " << config.Label() << "\n\n";
  md << "Command: `" << config.Command() << "`\n\n" << ProvenanceMarkdown(provenance) << "\n";
  md << "Clutter protocol: " << config.min_objects << "-" << config.max_objects
     << " held-out objects per scene, target = highest centroid, a placed object is removed, 2 consecutive failures "
        "end a scene. SR = successes / trials, CR = successes / objects.\n\n";
  for (const auto& t : trials)
    if (!t.networks.empty()) {
      md << "Networks: " << t.networks << "\n\n";
      break;
    }
  md << SummaryTableHeader() << SummaryTableRow(config.Label(), s) << "\n";
  // Outcome classes, in the documented order.
  md << "| outcome | trials | share |\n|---|---|---|\n";
  std::vector<std::string> order = {"success"};
  for (const auto& c : FailureClasses()) order.push_back(c);
  for (const auto& [k, n] : s.outcomes)
    if (std::find(order.begin(), order.end(), k) == order.end()) order.push_back(k);
  for (const auto& k : order) {
    const auto it = s.outcomes.find(k);
    if (it == s.outcomes.end()) continue;
    md << "| " << k << " | " << it->second << " | " << Percent(static_cast<double>(it->second) / s.trials) << " % |\n";
  }
  // Drops and tips explained: counts per (class, in-hand mode, cause), then every case.
  std::map<std::string, int> explained;
  for (const auto& t : trials)
    if (t.explained) ++explained[t.outcome + " | " + t.explanation.motion.mode + " | " + t.explanation.cause];
  if (!explained.empty()) {
    md << "\n| failure | in the hand | cause | trials |\n|---|---|---|---|\n";
    for (const auto& [k, n] : explained) md << "| " << k << " | " << n << " |\n";
    md << "\n| scene | trial | target | failure | what happened |\n|---|---|---|---|---|\n";
    for (const auto& t : trials)
      if (t.explained)
        md << "| " << t.scene_index << " | " << t.trial << " | " << t.target << " | " << t.outcome << " | "
           << t.explanation.line << " |\n";
  }
  // Joint tracking of the executed plans.
  if (s.tracking_trials > 0)
    md << "\nJoint tracking of the " << s.tracking_trials << " executed plans (per plan: the largest joint error "
       << "against the plan): median " << std::fixed << std::setprecision(2) << s.tracking_median_rad * 1000.0
       << " mrad, p95 " << s.tracking_p95_rad * 1000.0 << " mrad, max " << s.tracking_max_rad * 1000.0 << " mrad; "
       << s.tracking_over_limit << " above the " << twin::JudgeOptions{}.max_tracking_error_rad * 1000.0
       << " mrad limit.\n";
  // Planning time per stage.
  std::map<std::string, std::vector<double>> stages;
  for (const auto& t : trials)
    for (const auto& [k, v] : t.stage_s) stages[k].push_back(v);
  md << "\n| planning stage | median s | p95 s | trials |\n|---|---|---|---|\n";
  for (const auto& [k, v] : stages)
    md << "| " << k << " | " << std::fixed << std::setprecision(4) << Quantile(v, 0.5) << " | " << Quantile(v, 0.95)
       << " | " << v.size() << " |\n";
  // Per scene: seed, objects, successes, trials' outcomes.
  md << "\n| scene | seed | objects | placed | trials (outcome, target) |\n|---|---|---|---|---|\n";
  std::map<int, std::vector<const TrialRecord*>> by_scene;
  for (const auto& t : trials) by_scene[t.scene_index].push_back(&t);
  for (const auto& [k, ts] : by_scene) {
    int placed = 0;
    std::string list;
    for (const TrialRecord* t : ts) {
      placed += t->outcome == "success";
      list += (list.empty() ? "" : "; ") + t->outcome + " (" + t->target + ")";
    }
    md << "| " << k << " | " << ts.front()->scene_seed << " | " << ts.front()->scene_objects << " | " << placed << " | "
       << list << " |\n";
  }
  return md.str();
}

nlohmann::json ResultsJson(const EvaluationConfig& config, const std::vector<TrialRecord>& trials,
                           const nlohmann::json& provenance) {
  nlohmann::json j = {{"schema", "twinpick.eval_results"}, {"version", 2}, {"config", config.Identity()},
                      {"label", config.Label()},         {"command", config.Command()}};
  j["provenance"] = provenance;
  j["summary"] = ToJson(Summarise(trials));
  j["trials"] = nlohmann::json::array();
  for (const auto& t : trials) j["trials"].push_back(ToJson(t));
  return j;
}

void WriteResults(const std::string& dir, const EvaluationConfig& config, const std::vector<TrialRecord>& trials) {
  const nlohmann::json provenance = config.Provenance();
  twin::WriteFileAtomic(dir + "/results.json", ResultsJson(config, trials, provenance).dump(2));
  twin::WriteFileAtomic(dir + "/results.md", SummaryMarkdown(config, trials, provenance));
  HistogramSeries series;
  series.label = config.Label();
  for (const auto& t : trials) series.values_s.push_back(t.plan_s);
  HistogramOptions options;
  options.title = "Planning time per trial: " + config.Label();
  WriteHistogramPng(dir + "/time_histogram.png", {series}, options);
}

std::vector<TrialRecord> RunEvaluation(const EvaluationConfig& config, std::ostream& progress) {
  config.Validate();
  fs::create_directories(config.out_dir);
  const std::string checkpoint = config.out_dir + "/checkpoint.jsonl";

  // Resume: earlier trials of the same configuration are kept, another configuration is refused.
  std::map<int, std::vector<TrialRecord>> done;  // scene index -> its trials so far
  if (fs::exists(checkpoint)) {
    const std::vector<TrialRecord> earlier = LoadCheckpoint(checkpoint, config);
    for (const auto& t : earlier) done[t.scene_index].push_back(t);
    progress << "twinpick eval: resuming, " << earlier.size() << " trial(s) already in " << checkpoint << "\n";
  } else {
    const nlohmann::json header = {{"schema", kCheckpointSchema}, {"version", kCheckpointVersion},
                                   {"config", config.Identity()}, {"provenance", config.Provenance()}};
    twin::WriteFileAtomic(checkpoint, header.dump() + "\n");
  }

  // This shard's scenes, in order; every finished trial is appended to the checkpoint at once.
  std::vector<int> mine;
  for (int k = 0; k < config.scenes; ++k)
    if (config.OwnsScene(k)) mine.push_back(k);
  const auto catalog = twin::LoadObjectsArgument(config.catalog);
  twin::SceneOptions scene_options;
  scene_options.object_set = "eval";
  scene_options.min_objects = config.min_objects;
  scene_options.max_objects = config.max_objects;
  ClutterOptions clutter;
  clutter.preplace_refine = config.preplace_refine;
  clutter.perception = EvalPlanOptions(config);
  if (config.record) clutter.record_dir = config.out_dir + "/runs";
  const TrialPlanner planner = MakeEvalPlanner(config, clutter.perception);

  std::ofstream out(checkpoint, std::ios::app);
  std::vector<TrialRecord> trials;
  int successes = 0, objects = 0;
  for (size_t n = 0; n < mine.size(); ++n) {
    const int k = mine[n];
    const unsigned long long seed = config.seed + static_cast<unsigned long long>(k);
    const std::vector<TrialRecord>& earlier = done[k];
    for (const auto& t : earlier) {
      successes += t.outcome == "success";
      trials.push_back(t);
    }
    const std::string where = "  scene " + std::to_string(n + 1) + "/" + std::to_string(mine.size()) + " (#" +
                              std::to_string(k) + ", seed " + std::to_string(seed) + ")";
    if (!earlier.empty() && earlier.back().scene_done) {
      objects += earlier.front().scene_objects;
      progress << where << ": " << earlier.size() << " trial(s) from the checkpoint\n";
      continue;
    }
    // Generate the scene and run the protocol on it (continuing from the checkpoint's state).
    const twin::Scene scene = twin::GenerateScene(config.scenario, seed, catalog, twin::MjcfDir(), scene_options);
    objects += static_cast<int>(scene.objects.size());
    RunClutterScene(scene, k, planner, clutter, earlier, [&](const TrialRecord& t) {
      out << ToJson(t).dump() << "\n";
      out.flush();
      successes += t.outcome == "success";
      trials.push_back(t);
      progress << where << " trial " << t.trial + 1 << ": " << t.objects_left << " object(s) left, " << t.target
               << " -> " << t.outcome << std::fixed << std::setprecision(2) << " (plan " << t.plan_s
               << " s); running SR " << successes << "/" << trials.size() << " = "
               << Percent(static_cast<double>(successes) / trials.size()) << " %, CR " << successes << "/" << objects
               << " = " << Percent(static_cast<double>(successes) / objects) << " %" << std::endl;
    });
  }
  WriteResults(config.out_dir, config, trials);
  return trials;
}

}  // namespace twinpick::workflows
