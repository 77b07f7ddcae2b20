// The floating-hand grasp evaluation: configuration, the per-scene pipeline (scene -> cam_pick ->
// TSDF -> Detect -> one grasp -> floating trial), the checkpoint, the summary and the results files.
#include "workflows/evaluation/grasp_evaluation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>

#include "workflows/evaluation/diffusion_grasp_choice.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/report/provenance.h"
#include "workflows/validation/perception_frame.h"
#include "planner/grasp/ff_detection.h"
#include "planner/grasp/grasp_dataset.h"
#include "twin/atomic_file.h"
#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/floating_hand.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "planner/perception/depth_holes.h"
#include "twin/render/depth_noise.h"
#include "twin/object_catalog.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
constexpr const char* kCheckpointSchema = "twinpick.grasp_eval_checkpoint";
constexpr const char* kResultsSchema = "twinpick.grasp_eval";
constexpr int kSchemaVersion = 1;
constexpr int kScenario = 1;  // the protocol's layout: the centre pick square

double SecondsSince(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

nlohmann::json PoseJson(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  return {{"p_m", {X.translation().x(), X.translation().y(), X.translation().z()}}, {"q_wxyz", {q.w(), q.x(), q.y(), q.z()}}};
}

Eigen::Isometry3d PoseFromJson(const nlohmann::json& j) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const auto& p = j.at("p_m");
  const auto& q = j.at("q_wxyz");
  X.translation() = Eigen::Vector3d(p.at(0).get<double>(), p.at(1).get<double>(), p.at(2).get<double>());
  X.linear() = Eigen::Quaterniond(q.at(0).get<double>(), q.at(1).get<double>(), q.at(2).get<double>(), q.at(3).get<double>())
                   .normalized()
                   .toRotationMatrix();
  return X;
}

const char* OutcomeName(twin::FloatingTrialOutcome outcome) {
  switch (outcome) {
    case twin::FloatingTrialOutcome::kSuccess: return "success";
    case twin::FloatingTrialOutcome::kCollision: return "collision";
    case twin::FloatingTrialOutcome::kSlipped: return "slipped";
    case twin::FloatingTrialOutcome::kNoGrasp: return "no_grasp";
  }
  return "unknown";
}

// The earlier trials of this configuration in the checkpoint (a torn last line is dropped and
// the file rewritten without it). InputError when another configuration wrote it.
std::vector<GraspTrialRecord> LoadCheckpoint(const std::string& path, const GraspEvalConfig& config) {
  std::ifstream in(path);
  std::string line;
  if (!std::getline(in, line)) throw twinpick::InputError(path, "header", "empty checkpoint; delete it or use another --out");
  nlohmann::json header;
  try {
    header = nlohmann::json::parse(line);
  } catch (const std::exception&) {
    throw twinpick::InputError(path, "header", "not a grasp-eval checkpoint; use another --out");
  }
  if (header.value("schema", "") != kCheckpointSchema || header.value("version", 0) != kSchemaVersion) {
    throw twinpick::InputError(path, "schema", std::string("not a version-1 ") + kCheckpointSchema + "; use another --out");
  }
  const nlohmann::json identity = config.Identity();
  for (const auto& [key, value] : identity.items()) {
    if (!header.contains("config") || header["config"].value(key, nlohmann::json()) != value) {
      throw twinpick::InputError(path, "config." + key,
                             "the checkpoint was made with " + (header.contains("config") ? header["config"].value(key, nlohmann::json()).dump() : std::string("?")) +
                                 ", this run has " + value.dump() + "; use another --out");
    }
  }
  RequireCheckpointProvenance(header, config.Provenance(), path);
  std::vector<GraspTrialRecord> trials;
  std::string kept = line + "\n";
  while (std::getline(in, line)) {
    try {
      trials.push_back(GraspTrialFromJson(nlohmann::json::parse(line)));
      kept += line + "\n";
    } catch (const std::exception&) {
      break;  // torn last line of an interrupted run
    }
  }
  in.close();
  twin::WriteFileAtomic(path, kept);
  return trials;
}

// Entry idx of a volume as double (idx checked by the caller).
double At(const std::vector<float>& v, int idx) { return static_cast<double>(v[idx]); }

std::string Fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

// results.md: the summary table, the outcome counts, the stage times and the per-scene rows.
std::string ResultsMarkdown(const GraspEvalConfig& config, const std::string& networks_label,
                            const std::vector<GraspTrialRecord>& trials, const GraspEvalSummary& s, bool complete,
                            const nlohmann::json& provenance, const std::vector<std::string>& merged_from) {
  std::ostringstream md;
  md << "# Floating-hand grasp evaluation: " << config.detector << " detector\n\n";
  if (config.Untrained()) {
    md << "> **UNTRAINED NETWORKS** (CreateUntrained, seed " << config.untrained_seed
       << "): these figures test the pipeline only and say nothing about the method.\n\n";
  }
  if (!complete) md << "> **INCOMPLETE**: " << trials.size() << " of " << config.scenes << " scenes.\n\n";
  if (!merged_from.empty()) {
    md << "Merged from " << merged_from.size() << " shard folder(s):";
    for (const auto& d : merged_from) md << " `" << d << "`";
    md << "\n\n";
  }
  md << ProvenanceMarkdown(provenance) << "\n";
  md << "Command: `" << config.Command() << "`  \nDepth noise: " << config.depth_noise << "  \nNetworks: " << networks_label << "  \n"
     << "Protocol: docs/grasp_eval.md (scenario-1 layout, 1-5 objects of the eval set, one trial per scene).\n\n";
  const auto [lo, hi] = Wilson95(s.successes, s.trials);
  const auto [lo_x, hi_x] = Wilson95(s.successes, s.executed);
  md << "| detector | scenes | successes | success rate | 95 % interval | executed | success rate (executed) | 95 % interval |\n"
        "|---|---|---|---|---|---|---|---|\n";
  md << "| " << config.detector << " | " << s.trials << " | " << s.successes << " | " << Fixed(100.0 * s.success_rate, 1)
     << " % | " << Fixed(100.0 * lo, 1) << "-" << Fixed(100.0 * hi, 1) << " % | " << s.executed << " | "
     << Fixed(100.0 * s.success_rate_executed, 1) << " % | " << Fixed(100.0 * lo_x, 1) << "-" << Fixed(100.0 * hi_x, 1)
     << " % |\n\n";
  md << "| outcome | trials |\n|---|---|\n";
  for (const auto& [name, n] : s.outcomes) md << "| " << name << " | " << n << " |\n";
  md << "\n| stage | mean per scene |\n|---|---|\n"
     << "| scene generation + settling | " << Fixed(1e3 * s.scene_mean_s, 1) << " ms |\n"
     << "| renderer set-up + cam_pick render + 2 TSDF volumes | " << Fixed(1e3 * s.perception_mean_s, 1) << " ms |\n"
     << "| of which: 2 TSDF volumes + target cloud | " << Fixed(1e3 * s.tsdf_mean_s, 1) << " ms |\n"
     << "| Detect (encoder + heads) | " << Fixed(1e3 * s.detect_mean_s, 1) << " ms |\n"
     << "| grasp selection (" << (config.detector == "ff" ? "FF detection" : "diffusion sampling + mask") << ") | "
     << Fixed(1e3 * s.select_mean_s, 1) << " ms |\n"
     << "| floating-hand trial | " << Fixed(1e3 * s.trial_mean_s, 1) << " ms |\n";
  if (config.detector == "diffusion") {
    md << "\nDiffusion samples: " << s.samples_drawn << " drawn, " << s.samples_in_mask << " passed the validness mask (>= "
       << config.validness_mask << ")" << (config.pose_critic ? " and the pose critic (>= 0.5, when the weights hold one)" : "")
       << ".\n";
    if (s.mask_tried > 0) {
      // Precision = lifted among the passed; recall = passed among the lifted.
      auto pct = [](double a, double b) { return b > 0 ? Fixed(100.0 * a / b, 1) + " %" : std::string("-"); };
      md << "\nMasks on " << s.mask_tried << " unmasked top-bin samples tried in the floating hand (--mask-stats), "
         << s.mask_successes << " lifted (" << pct(s.mask_successes, s.mask_tried) << "):\n\n"
         << "| mask | passed | precision | recall |\n|---|---|---|---|\n"
         << "| validness at the TCP voxel | " << s.validness_pass << " | " << pct(s.validness_pass_success, s.validness_pass)
         << " | " << pct(s.validness_pass_success, s.mask_successes) << " |\n"
         << "| pose critic | " << s.critic_pass << " | " << pct(s.critic_pass_success, s.critic_pass) << " | "
         << pct(s.critic_pass_success, s.mask_successes) << " |\n";
    }
  }
  md << "\n| scene | seed | objects | target | outcome | validness | GRS [N] | lift [mm] |\n|---|---|---|---|---|---|---|---|\n";
  for (const auto& t : trials) {
    md << "| " << t.scene_index << " | " << t.scene_seed << " | " << t.objects << " | " << t.target_name << " | " << t.outcome
       << " | " << (t.has_grasp ? Fixed(t.predicted_validness, 3) : "-") << " | " << (t.has_grasp ? Fixed(t.predicted_grs_N, 1) : "-")
       << " | " << Fixed(1e3 * t.target_lift_m, 1) << " |\n";
  }
  return md.str();
}

// What ran: the label and the weights' training information.
nlohmann::json NetworksJson(const GraspEvalConfig& config, const std::string& networks_label,
                            const planner::learning::GraspNetworks& nets) {
  const auto& info = nets.info();
  return {{"label", networks_label},
          {"untrained", config.Untrained()},
          {"weights", config.Untrained() ? std::string() : config.WeightsPath()},
          {"format_version", info.format_version},
          {"joint_training", info.joint_training},
          {"bin_conditioning", info.bin_conditioning},
          {"epochs", info.epochs},
          {"training_samples", info.training_samples},
          {"dataset", info.dataset}};
}

// One scene: generate, perceive, detect, choose, try.
GraspTrialRecord RunScene(const GraspEvalConfig& config, const planner::learning::GraspNetworks& nets,
                          const twin::ObjectCatalog& catalog, int k) {
  GraspTrialRecord t;
  t.scene_index = k;
  t.scene_seed = config.seed + static_cast<unsigned long long>(k);
  const std::string mjcf_dir = twin::MjcfDir();

  // Scene: 1-5 held-out objects in the scenario-1 square, arm at ready (out of cam_pick's view).
  Clock::time_point t0 = Clock::now();
  twin::SceneOptions scene_options;
  scene_options.object_set = "eval";
  scene_options.min_objects = 1;
  scene_options.max_objects = 5;
  const twin::Scene scene = twin::GenerateScene(kScenario, t.scene_seed, catalog, mjcf_dir, scene_options);
  twin::ModelPtr model = twin::LoadSceneModel(scene, mjcf_dir);
  twin::DataPtr data = twin::MakeData(*model);
  twin::SetReadyPose(*model, *data, twin::CellIndex::Resolve(*model));
  t.objects = static_cast<int>(scene.objects.size());
  t.target_object = scene.target_object;
  t.target_name = scene.objects.at(scene.target_object).descriptor.name;
  t.scene_s = SecondsSince(t0);

  // Perception: cam_pick at 640 x 480 (f = 540 px), both volumes around the target.
  t0 = Clock::now();
  render::OffscreenRenderer renderer(*model, 640, 480);
  render::SensorFrame frame = render::CaptureSensorFrame(renderer, *data, twin::names::kPickCamera);
  render::ApplyDepthNoise(render::DepthNoiseByName(config.depth_noise), t.scene_seed, frame.intrinsics.fx_px,
                          &frame.depth_m, &frame.mask);
  const Clock::time_point t_tsdf = Clock::now();
  // The planners' preprocessing: depth holes filled before the TSDF (the diffusion checks read the same image).
  const planner::perception::DepthImage filled =
      planner::perception::FillDepthHoles(ToDepthImage(frame), planner::perception::kPlannerFillDepthHolesPx);
  const planner::perception::PerceptionInput input = PerceiveTarget(frame, filled, scene.target_object);
  t.tsdf_s = SecondsSince(t_tsdf);
  t.perception_s = SecondsSince(t0);

  t0 = Clock::now();
  const planner::learning::DetectorVolumes volumes = nets.Detect(input.scene, input.target);
  t.detect_s = SecondsSince(t0);

  // The detector's one grasp.
  t0 = Clock::now();
  if (config.detector == "ff") {
    planner::grasp::FfDetectionOptions ff;
    ff.order = planner::grasp::FfOrder::kQuality;
    ff.quality_threshold = config.quality_threshold;
    const auto grasps = planner::grasp::DetectFfGrasps(volumes, ff);
    t.detections = static_cast<int>(grasps.size());
    if (!grasps.empty()) {
      t.has_grasp = true;
      t.X_WH = grasps.front().X_WH;
      t.predicted_validness = grasps.front().quality;
      t.predicted_grs_N = grasps.front().grs_N;
    }
  } else {
    std::mt19937_64 rng(t.scene_seed * 0x9E3779B97F4A7C15ull + 1);
    const bool critic = config.pose_critic && nets.info().pose_critic;
    DiffusionSelection selection;
    selection.order = DiffusionOrderByName(config.selection);
    selection.target_cloud_W_m = input.target_cloud_W_m;
    selection.scene_cloud_W_m = SceneCloudInCube(filled, volumes);
    const DiffusionChoice c =
        ChooseDiffusionGrasp(nets, volumes, config.samples, config.validness_mask, rng, critic ? 0.5 : -1.0, selection);
    // --mask-stats: the first unmasked samples of the top bin, each tried in the floating hand.
    const int n_stats = std::min<int>(config.mask_stats, static_cast<int>(c.top_bin_poses.size()));
    if (n_stats > 0) {
      const std::vector<Eigen::Isometry3d> tried(c.top_bin_poses.begin(), c.top_bin_poses.begin() + n_stats);
      const std::vector<float> p = nets.info().pose_critic ? nets.PoseValidness(volumes, tried) : std::vector<float>();
      for (int i = 0; i < n_stats; ++i) {
        GraspTrialRecord::MaskSample m;
        const int idx = DetectorVoxelOf(volumes, tried[i].translation());
        m.validness_pass = idx >= 0 && At(volumes.validness, idx) >= config.validness_mask;
        m.validness = idx >= 0 ? At(volumes.validness, idx) : -1.0;
        m.grs_N = idx >= 0 ? At(volumes.grs_N, idx) : 0.0;
        m.critic = p.empty() ? -1.0 : p[i];
        const planner::pickplace::HandRegionCheck h = HandRegionOfPose(tried[i], input.target_cloud_W_m);
        m.hand_rank = h.Rank();
        m.pad_overlap_m = h.pad_overlap_m;
        m.scene_sweep_points = SceneSweepPoints(tried[i], selection.scene_cloud_W_m);
        m.sweep_points = h.sweep_points;
        m.region_points = h.region_points;
        const twin::FloatingTrialOutcome o = twin::RunFloatingGraspTrial(scene, scene.target_object, tried[i], mjcf_dir).outcome;
        m.success = o == twin::FloatingTrialOutcome::kSuccess;
        m.outcome = OutcomeName(o);
        t.mask_samples.push_back(m);
      }
    }
    t.samples_drawn = c.samples_drawn;
    t.samples_in_mask = c.samples_in_mask;
    t.grs_bin = c.grs_bin;
    t.hand_rank = c.hand_rank;
    t.approach_clear = c.approach_clear;
    if (c.found) {
      t.has_grasp = true;
      t.X_WH = c.X_WH;
      t.predicted_validness = c.validness;
      t.predicted_grs_N = c.grs_N;
    }
  }
  t.select_s = SecondsSince(t0);

  // The floating-hand trial (the hand closes fully: the predicted width plays no part).
  if (!t.has_grasp) {
    t.outcome = "no_detection";
    t.message = config.detector == "ff" ? "no voxel above the quality threshold after NMS"
                                        : "no diffusion sample passed the validness mask in any GRS bin";
    return t;
  }
  t0 = Clock::now();
  const twin::FloatingTrialResult r = twin::RunFloatingGraspTrial(scene, scene.target_object, t.X_WH, mjcf_dir);
  t.trial_s = SecondsSince(t0);
  t.outcome = OutcomeName(r.outcome);
  t.message = r.message;
  t.target_lift_m = r.target_lift_m;
  return t;
}

}  // namespace

void GraspEvalConfig::Validate() const {
  if (detector != "ff" && detector != "diffusion") {
    throw twinpick::InputError("--detector", "detector", "'" + detector + "' is not one of: ff, diffusion");
  }
  if (scenes < 1 || scenes > 100000) throw twinpick::InputError("--scenes", "scenes", std::to_string(scenes) + " outside [1, 100000]");
  if (shard_count < 1 || shard_count > 1000 || shard_index < 0 || shard_index >= shard_count)
    throw twinpick::InputError("--shard", "shard", std::to_string(shard_index) + "/" + std::to_string(shard_count) +
                                                       ": needs 0 <= i < N <= 1000");
  render::DepthNoiseByName(depth_noise);
  if (!(quality_threshold >= 0.0 && quality_threshold <= 1.0))
    throw twinpick::InputError("--quality-threshold", "quality_threshold", std::to_string(quality_threshold) + " outside [0, 1]");
  DiffusionOrderByName(selection);
  if (samples < 1 || samples > 4096) throw twinpick::InputError("--samples", "samples", std::to_string(samples) + " outside [1, 4096]");
  if (mask_stats < 0 || mask_stats > 64)
    throw twinpick::InputError("--mask-stats", "mask_stats", std::to_string(mask_stats) + " outside [0, 64]");
  if (!objects.empty()) twin::LoadObjectsArgument(objects);
  if (!(validness_mask >= 0.0 && validness_mask <= 1.0)) {
    throw twinpick::InputError("--validness-mask", "validness_mask", std::to_string(validness_mask) + " outside [0, 1]");
  }
  if (!Untrained() && !fs::is_regular_file(WeightsPath())) {
    throw twinpick::InputError(WeightsPath(), "--weights",
                           "weights file not found (train networks with `twinpick train`, or pass --weights PATH)");
  }
}

std::string GraspEvalConfig::WeightsPath() const {
  return weights.empty() ? planner::learning::DefaultWeightsPath() : weights;
}

nlohmann::json GraspEvalConfig::Identity() const {
  nlohmann::json j = GroupIdentity();
  j["shard"] = std::to_string(shard_index) + "/" + std::to_string(shard_count);
  return j;
}

nlohmann::json GraspEvalConfig::Provenance() const {
  ProvenanceInputs inputs;
  inputs.command = Command();
  inputs.weights_path = Untrained() ? std::string() : WeightsPath();
  inputs.catalog_arg = objects;
  inputs.threads = 1;
  return MakeProvenance(inputs);
}

GraspEvalConfig GraspEvalConfigFromJson(const nlohmann::json& j, const std::string& source) {
  GraspEvalConfig c;
  try {
    c.detector = j.at("detector").get<std::string>();
    c.scenes = j.at("scenes").get<int>();
    c.seed = j.at("seed").get<unsigned long long>();
    c.weights = j.at("weights").get<std::string>();
    c.untrained_seed = j.at("untrained_seed").get<long long>();
    c.samples = j.at("samples").get<int>();
    c.validness_mask = j.at("validness_mask").get<double>();
    c.depth_noise = j.at("depth_noise").get<std::string>();
    c.objects = j.at("objects").get<std::string>();
    c.pose_critic = j.at("pose_critic").get<bool>();
    c.mask_stats = j.at("mask_stats").get<int>();
    // Results written before these options chose by GRS and used VGN's 0.9.
    c.selection = j.value("selection", std::string("grs"));
    c.quality_threshold = j.value("quality_threshold", 0.9);
    try {
      ParseShardText(j.value("shard", std::string("0/1")), &c.shard_index, &c.shard_count);
    } catch (const twinpick::InputError& e) {
      throw twinpick::InputError(source, "config.shard", e.what());
    }
  } catch (const nlohmann::json::exception& e) {
    throw twinpick::InputError(source, "config", std::string("malformed grasp-eval configuration: ") + e.what());
  }
  return c;
}

nlohmann::json GraspEvalConfig::GroupIdentity() const {
  return {{"detector", detector},
          {"scenes", scenes},
          {"seed", seed},
          {"weights", Untrained() ? std::string() : WeightsPath()},
          {"untrained_seed", untrained_seed},
          {"samples", samples},
          {"validness_mask", validness_mask},
          {"depth_noise", depth_noise},
          {"objects", objects},
          {"pose_critic", pose_critic},
          {"mask_stats", mask_stats},
          {"selection", selection},
          {"quality_threshold", quality_threshold},
          {"scenario", kScenario},
          {"object_set", "eval"}};
}

std::string GraspEvalConfig::Command() const {
  std::ostringstream c;
  c << "twinpick grasp-eval --detector " << detector << " --scenes " << scenes << " --seed " << seed;
  if (Untrained()) {
    c << " --untrained-seed " << untrained_seed;
  } else if (!weights.empty()) {
    c << " --weights " << weights;
  }
  if (detector == "diffusion") c << " --samples " << samples;
  if (depth_noise != "kinect") c << " --depth-noise " << depth_noise;
  if (!objects.empty()) c << " --objects " << objects;
  if (!pose_critic) c << " --no-pose-critic";
  if (detector == "diffusion" && selection != GraspEvalConfig{}.selection) c << " --selection " << selection;
  if (detector == "ff" && quality_threshold != GraspEvalConfig{}.quality_threshold)
    c << " --quality-threshold " << quality_threshold;
  if (mask_stats > 0) c << " --mask-stats " << mask_stats;
  if (shard_count > 1) c << " --shard " << shard_index << "/" << shard_count;
  if (!out_dir.empty()) c << " --out " << out_dir;
  return c.str();
}

nlohmann::json MaskSamplesJson(const std::vector<GraspTrialRecord::MaskSample>& samples) {
  nlohmann::json a = nlohmann::json::array();
  for (const auto& m : samples)
    a.push_back({{"validness_pass", m.validness_pass}, {"critic", m.critic}, {"success", m.success}, {"outcome", m.outcome},
                 {"validness", m.validness}, {"grs_N", m.grs_N}, {"hand_rank", m.hand_rank},
                 {"pad_overlap_m", m.pad_overlap_m}, {"sweep_points", m.sweep_points},
                 {"region_points", m.region_points}, {"scene_sweep_points", m.scene_sweep_points}});
  return a;
}

nlohmann::json ToJson(const GraspTrialRecord& t) {
  return {{"scene_index", t.scene_index},
          {"scene_seed", t.scene_seed},
          {"objects", t.objects},
          {"target_object", t.target_object},
          {"target_name", t.target_name},
          {"outcome", t.outcome},
          {"message", t.message},
          {"target_lift_m", t.target_lift_m},
          {"has_grasp", t.has_grasp},
          {"X_WH", PoseJson(t.X_WH)},
          {"predicted_validness", t.predicted_validness},
          {"predicted_grs_N", t.predicted_grs_N},
          {"detections", t.detections},
          {"grs_bin", t.grs_bin},
          {"hand_rank", t.hand_rank},
          {"approach_clear", t.approach_clear},
          {"samples_drawn", t.samples_drawn},
          {"samples_in_mask", t.samples_in_mask},
          {"mask_samples", MaskSamplesJson(t.mask_samples)},
          {"time_s", {{"scene", t.scene_s}, {"perception", t.perception_s}, {"tsdf", t.tsdf_s},
                      {"detect", t.detect_s}, {"select", t.select_s}, {"trial", t.trial_s}}}};
}

GraspTrialRecord GraspTrialFromJson(const nlohmann::json& j) {
  GraspTrialRecord t;
  t.scene_index = j.at("scene_index").get<int>();
  t.scene_seed = j.at("scene_seed").get<unsigned long long>();
  t.objects = j.at("objects").get<int>();
  t.target_object = j.at("target_object").get<int>();
  t.target_name = j.at("target_name").get<std::string>();
  t.outcome = j.at("outcome").get<std::string>();
  t.message = j.at("message").get<std::string>();
  t.target_lift_m = j.at("target_lift_m").get<double>();
  t.has_grasp = j.at("has_grasp").get<bool>();
  t.X_WH = PoseFromJson(j.at("X_WH"));
  t.predicted_validness = j.at("predicted_validness").get<double>();
  t.predicted_grs_N = j.at("predicted_grs_N").get<double>();
  t.detections = j.at("detections").get<int>();
  t.grs_bin = j.at("grs_bin").get<int>();
  t.hand_rank = j.value("hand_rank", -1);
  t.approach_clear = j.value("approach_clear", false);
  t.samples_drawn = j.at("samples_drawn").get<int>();
  t.samples_in_mask = j.at("samples_in_mask").get<int>();
  for (const auto& m : j.value("mask_samples", nlohmann::json::array())) {
    GraspTrialRecord::MaskSample s;
    s.validness_pass = m.at("validness_pass").get<bool>();
    s.critic = m.at("critic").get<double>();
    s.success = m.at("success").get<bool>();
    s.outcome = m.value("outcome", std::string());
    s.validness = m.value("validness", -1.0);
    s.grs_N = m.value("grs_N", 0.0);
    s.hand_rank = m.value("hand_rank", -1);
    s.pad_overlap_m = m.value("pad_overlap_m", -1.0);
    s.sweep_points = m.value("sweep_points", -1);
    s.region_points = m.value("region_points", -1);
    s.scene_sweep_points = m.value("scene_sweep_points", -1);
    t.mask_samples.push_back(s);
  }
  const auto& time = j.at("time_s");
  t.scene_s = time.at("scene").get<double>();
  t.perception_s = time.at("perception").get<double>();
  t.tsdf_s = time.at("tsdf").get<double>();
  t.detect_s = time.at("detect").get<double>();
  t.select_s = time.at("select").get<double>();
  t.trial_s = time.at("trial").get<double>();
  return t;
}

GraspEvalSummary SummariseGraspTrials(const std::vector<GraspTrialRecord>& trials) {
  GraspEvalSummary s;
  s.trials = static_cast<int>(trials.size());
  for (const auto& t : trials) {
    s.successes += t.outcome == "success";
    s.executed += t.has_grasp;
    ++s.outcomes[t.outcome];
    s.samples_drawn += t.samples_drawn;
    s.samples_in_mask += t.samples_in_mask;
    for (const auto& m : t.mask_samples) {
      const bool critic_pass = m.critic >= 0.5;
      ++s.mask_tried;
      s.mask_successes += m.success;
      s.validness_pass += m.validness_pass;
      s.validness_pass_success += m.validness_pass && m.success;
      s.critic_pass += critic_pass;
      s.critic_pass_success += critic_pass && m.success;
    }
    s.scene_mean_s += t.scene_s;
    s.perception_mean_s += t.perception_s;
    s.tsdf_mean_s += t.tsdf_s;
    s.detect_mean_s += t.detect_s;
    s.select_mean_s += t.select_s;
    s.trial_mean_s += t.trial_s;
  }
  if (s.trials > 0) {
    s.success_rate = static_cast<double>(s.successes) / s.trials;
    for (double* m : {&s.scene_mean_s, &s.perception_mean_s, &s.tsdf_mean_s, &s.detect_mean_s, &s.select_mean_s}) *m /= s.trials;
  }
  // The trial stage only runs when there is a grasp.
  if (s.executed > 0) {
    s.success_rate_executed = static_cast<double>(s.successes) / s.executed;
    s.trial_mean_s /= s.executed;
  }
  return s;
}

nlohmann::json ToJson(const GraspEvalSummary& s) {
  return {{"trials", s.trials},
          {"successes", s.successes},
          {"executed", s.executed},
          {"success_rate", s.success_rate},
          {"success_rate_executed", s.success_rate_executed},
          {"outcomes", s.outcomes},
          {"samples_drawn", s.samples_drawn},
          {"samples_in_mask", s.samples_in_mask},
          {"mask_stats", {{"tried", s.mask_tried}, {"successes", s.mask_successes},
                          {"validness_pass", s.validness_pass}, {"validness_pass_success", s.validness_pass_success},
                          {"critic_pass", s.critic_pass}, {"critic_pass_success", s.critic_pass_success}}},
          {"time_mean_s", {{"scene", s.scene_mean_s}, {"perception", s.perception_mean_s}, {"tsdf", s.tsdf_mean_s},
                           {"detect", s.detect_mean_s},
                           {"select", s.select_mean_s}, {"trial_executed", s.trial_mean_s}}}};
}

void WriteGraspEvalResults(const std::string& out_dir, const GraspEvalConfig& config, const nlohmann::json& networks,
                           const std::vector<GraspTrialRecord>& trials, bool complete, const nlohmann::json& provenance,
                           const std::vector<std::string>& merged_from) {
  const GraspEvalSummary s = SummariseGraspTrials(trials);
  nlohmann::json j;
  j["schema"] = kResultsSchema;
  j["version"] = kSchemaVersion;
  j["complete"] = complete;
  j["command"] = config.Command();
  j["config"] = config.Identity();
  j["provenance"] = provenance;
  j["networks"] = networks;
  if (!merged_from.empty()) j["merged_from"] = merged_from;
  j["summary"] = ToJson(s);
  j["trials"] = nlohmann::json::array();
  for (const auto& t : trials) j["trials"].push_back(ToJson(t));
  twin::WriteFileAtomic(out_dir + "/results.json", j.dump(2) + "\n");
  twin::WriteFileAtomic(out_dir + "/results.md", ResultsMarkdown(config, networks.value("label", std::string("?")), trials, s,
                                                                 complete, provenance, merged_from));
}

std::vector<GraspTrialRecord> RunGraspEvaluation(const GraspEvalConfig& config,
                                                 const planner::learning::GraspNetworks& nets,
                                                 const std::string& networks_label, std::ostream& progress) {
  config.Validate();
  fs::create_directories(config.out_dir);
  const std::string checkpoint = config.out_dir + "/checkpoint.jsonl";

  // Resume the same configuration, or start a fresh checkpoint.
  std::vector<GraspTrialRecord> trials;
  if (fs::exists(checkpoint)) {
    trials = LoadCheckpoint(checkpoint, config);
    progress << "twinpick grasp-eval: resuming, " << trials.size() << " scene(s) already in " << checkpoint << "\n";
  } else {
    const nlohmann::json header = {{"schema", kCheckpointSchema}, {"version", kSchemaVersion}, {"config", config.Identity()},
                                   {"provenance", config.Provenance()}};
    twin::WriteFileAtomic(checkpoint, header.dump() + "\n");
  }
  std::vector<bool> done(config.scenes, false);
  for (const auto& t : trials) {
    if (t.scene_index >= 0 && t.scene_index < config.scenes) done[t.scene_index] = true;
  }

  const twin::ObjectCatalog catalog = twin::LoadObjectsArgument(config.objects);
  std::ofstream out(checkpoint, std::ios::app);
  int successes = 0;
  for (const auto& t : trials) successes += t.outcome == "success";
  const int owned = (config.scenes - config.shard_index + config.shard_count - 1) / config.shard_count;
  for (int k = 0; k < config.scenes; ++k) {
    if (done[k] || !config.OwnsScene(k)) continue;
    const GraspTrialRecord t = RunScene(config, nets, catalog, k);
    out << ToJson(t).dump() << "\n" << std::flush;
    trials.push_back(t);
    successes += t.outcome == "success";
    progress << "twinpick grasp-eval [" << config.detector << "]: scene " << trials.size() << "/" << owned << " (#" << k << ", seed "
             << t.scene_seed << ", " << t.objects << " object(s), target " << t.target_name << "): " << t.outcome
             << (t.has_grasp ? "" : " (no grasp)") << "; " << successes << "/" << trials.size() << " successes so far; "
             << Fixed(t.perception_s * 1e3, 0) << " ms perception (TSDF " << Fixed(t.tsdf_s * 1e3, 1) << "), " << Fixed(t.detect_s * 1e3, 0) << " ms detect, "
             << Fixed(t.select_s * 1e3, 0) << " ms select, " << Fixed(t.trial_s * 1e3, 0) << " ms trial\n";
  }
  out.close();
  std::sort(trials.begin(), trials.end(), [](const auto& a, const auto& b) { return a.scene_index < b.scene_index; });
  WriteGraspEvalResults(config.out_dir, config, NetworksJson(config, networks_label, nets), trials, true, config.Provenance());
  return trials;
}

}  // namespace twinpick::workflows
