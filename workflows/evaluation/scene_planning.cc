#include "workflows/evaluation/scene_planning.h"

#include <algorithm>
#include <sstream>
#include <iomanip>
#include <chrono>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>

#include "workflows/validation/perception_frame.h"
#include "workflows/validation/sensor_capture.h"
#include "workflows/validation/temp_folder.h"
#include "workflows/validation/perceived_twin.h"
#include "planner/learning/grasp_networks.h"
#include "planner/pickplace/oracle_planner.h"
#include "planner/scripted/scripted_pick_place.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "planner/pickplace/pick_place_planner.h"
#include "twin/render/frame_io.h"
#include "twin/render/offscreen_renderer.h"

namespace twinpick::workflows {
namespace {

// Validate before returning: each complete candidate plan is run in the perceived twin; the
// first whose P(success) lower bound reaches min_success is accepted (at most max_candidates tried).
struct CandidateValidator {
  const PlanValidationOptions& options;
  const PerceivedTwin& twin;
  std::ostream& log;
  int validated = 0;
  std::string accepted;
  bool operator()(const twinpick::JointTrajectory& plan, std::string* why) {
    if (validated >= options.max_candidates) {
      *why = "validation budget spent (" + std::to_string(options.max_candidates) + " plans)";
      return false;
    }
    ++validated;
    std::ostringstream sink;
    const MonteCarloReport mc = RunMonteCarlo(twin.scene, plan, twin.scene.target_object, options.monte_carlo, sink);
    std::ostringstream line;
    line << mc.successes << "/" << mc.options.trials << " perturbed runs in the perceived twin, P lower bound " << std::fixed
         << std::setprecision(1) << 100.0 * mc.interval_lo << " % (needed " << 100.0 * mc.options.min_success << " %)";
    log << "  validate candidate plan " << validated << ": " << line.str() << (mc.approved ? ": accepted" : ": turned down") << "\n";
    if (mc.approved) accepted = line.str();
    *why = line.str();
    return mc.approved;
  }
  // The plan's meta.validation line.
  std::string Summary(bool ok, int rejections, const std::string& where) const {
    return ok ? "perceived twin of " + where + ": plan " + std::to_string(validated) + " validated, " + accepted + "; " +
                    std::to_string(rejections) + " turned down before it"
              : "perceived twin of " + where + ": none of " + std::to_string(validated) + " plans passed";
  }
};

// Validate-before-execute attached to one planning request: the perceived twin (its meshes in a
// private folder, removed with the hook) and the validator the planner calls for each candidate.
class ValidationHook {
 public:
  const std::string& MeshFolder() const { return meshes_.path; }
  void Attach(PerceivedTwin twin, const PlanValidationOptions& options, std::ostream& log,
              planner::pickplace::PickPlaceRequest* request) {
    twin_ = std::make_unique<PerceivedTwin>(std::move(twin));
    validator_ = std::make_unique<CandidateValidator>(CandidateValidator{options, *twin_, log, 0, std::string()});
    request->accept_plan = [this](const twinpick::JointTrajectory& plan, std::string* why) { return (*validator_)(plan, why); };
  }
  // meta.validation ("" when no validator was attached).
  std::string Summary(bool ok, int rejections, const std::string& where) const {
    return validator_ ? validator_->Summary(ok, rejections, where) : "";
  }

 private:
  TempFolder meshes_{"twinpick-perceived"};
  std::unique_ptr<PerceivedTwin> twin_;
  std::unique_ptr<CandidateValidator> validator_;
};

}  // namespace

namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Networks loaded once per process, keyed by weights path (or the untrained seed).
struct LoadedNetworks {
  std::shared_ptr<const planner::learning::GraspNetworks> nets;
  std::string label;
};

}  // namespace

std::shared_ptr<const planner::learning::GraspNetworks> LoadPlannerNetworks(const PlanSceneOptions& o, double* load_s,
                                                                            std::string* label) {
  static std::mutex mutex;
  static std::map<std::string, LoadedNetworks> cache;
  const std::string path =
      o.untrained ? std::string() : (o.weights_path.empty() ? planner::learning::DefaultWeightsPath() : o.weights_path);
  const std::string key = o.untrained ? "untrained:" + std::to_string(o.untrained_seed) : path;
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key);
  *load_s = 0.0;
  if (it == cache.end()) {
    const auto t0 = Clock::now();
    LoadedNetworks n;
    if (o.untrained) {
      n.nets = planner::learning::GraspNetworks::CreateUntrained(o.untrained_seed);
      n.label = "untrained (seed " + std::to_string(o.untrained_seed) + ")";
    } else {
      n.nets = planner::learning::GraspNetworks::Load(path);
      n.label = "weights " + path;
    }
    *load_s = Since(t0);
    it = cache.emplace(key, n).first;
  }
  if (label) *label = it->second.label;
  return it->second.nets;
}

void FillFromPlannerResult(const planner::pickplace::PickPlaceResult& r, ScenePlan* out) {
  out->ok = r.ok;
  out->failure = r.ok ? "" : planner::pickplace::ToString(r.failure);
  out->message = r.message;
  out->plan.planned = r.plan;
  out->candidates = r.candidates;
  out->survivors = r.survivors;
  out->pick_trajectory_solves = r.pick_trajectory_solves;
  out->place_trajectory_solves = r.place_trajectory_solves;
  out->trajectory_ik_s = r.trajectory_ik_s;
  out->grs_bin_used = r.grs_bin_used;
  out->configs = r.chosen.configs;
  for (const auto& [k, v] : r.timings_s) out->plan.meta.timings_s["plan_" + k] = v;
}

planner::pickplace::PickPlaceRequest MakeSensorRequest(const std::vector<planner::perception::DepthImage>& frames,
                                                       const planner::pickplace::TargetPoseEstimate& target,
                                                       const twin::StaticCell& cell,
                                                       const planner::learning::GraspNetworks* networks,
                                                       const planner::pickplace::PlannerOptions& options) {
  planner::pickplace::PickPlaceRequest request;
  request.frames = frames;
  request.target_label = 1;
  request.target = target;
  request.cell = &cell;
  request.networks = networks;
  request.options = options;
  return request;
}

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> names = {"oracle", "scripted", "diffusion", "baseline"};
  return names;
}

void CheckPlannerName(const std::string& name) {
  const auto& names = PlannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw twinpick::InputError("--planner", "planner",
                           "unknown planner '" + name + "'; use oracle, scripted, diffusion or baseline");
}

ScenePlan PlanScene(const std::string& planner, const twin::Scene& scene) {
  static const PlanSceneOptions defaults;  // a named object: GCC 12 misreports a temporary of it
  return PlanScene(planner, scene, defaults);
}

ScenePlan PlanScene(const std::string& planner, const twin::Scene& scene, const PlanSceneOptions& options) {
  CheckPlannerName(planner);
  // The scene's model in its rest state, the arm at ready.
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  twin::DataPtr data = twin::MakeData(*model);
  twin::SetReadyPose(*model, *data, idx);

  ScenePlan out;
  twin::LogMetadata& meta = out.plan.meta;
  meta.planner = planner;
  meta.planner_version = TWINPICK_VERSION;
  meta.model_hash = twin::ModelHash(*model);
  meta.seed = scene.seed;
  meta.scenario = scene.scenario;
  meta.target_object = scene.target_object;
  meta.world = planner == "oracle" || planner == "scripted" ? "ground truth (" + planner + ")"
                                                             : "sensors: " + options.sensors.Describe();
  if (planner == "oracle") {
    static const planner::pickplace::OracleOptions oracle_defaults;
    const auto r = planner::pickplace::PlanOracle(*model, *data, idx, scene, oracle_defaults);
    out.ok = r.ok;
    out.failure = r.ok ? "" : planner::pickplace::ToString(r.failure);
    out.message = r.message;
    out.plan.planned = r.plan;
    for (const auto& [k, v] : r.timings_s) meta.timings_s["plan_" + k] = v;
  } else if (planner == "scripted") {
    const auto r = planner::PlanScriptedPickPlace(*model, *data, idx, scene.target_object, scene.place_target_W_m);
    out.ok = r.ok;
    out.failure = r.ok ? "" : (r.grasp_width_m > 0.08 ? "no grasp" : "IK");
    out.message = r.message;
    out.plan.planned = r.plan;
    for (const auto& [k, v] : r.timings_s) meta.timings_s["plan_" + k] = v;
  } else {
    // Perception planners: networks (cached), the twin's sensors, the static cell, plan.
    double load_s = 0.0;
    const auto networks = LoadPlannerNetworks(options, &load_s, &out.networks);
    meta.timings_s["networks_load"] = load_s;
    mj_forward(model.get(), data.get());
    auto t0 = Clock::now();
    render::OffscreenRenderer renderer(*model, options.render_width_px, options.render_height_px);
    const twin::StaticCell& cell = CachedStaticCell(scene);
    meta.timings_s["renderer_setup"] = Since(t0);
    t0 = Clock::now();
    SensorCapture capture = CaptureSensors(renderer, *model, *data, scene, scene.target_object, options.sensors);
    const double perception_s = Since(t0);
    meta.timings_s["perception"] = perception_s;
    planner::pickplace::PickPlaceRequest request =
        MakeSensorRequest(capture.frames, capture.target, cell, networks.get(), options.planner);
    // A target the sensors hardly see, or estimate outside the pick region (an object left near
    // its edge, the estimate's error beyond it): no plan for this trial, not bad input (the twin
    // made the request).
    const planner::pickplace::RequestTargetProblem problem = planner::pickplace::SeenTargetProblem(request);
    if (!problem.field.empty()) {
      out.failure = planner::pickplace::ToString(planner::pickplace::FailureClass::kNoCandidate);
      out.message = "no plan for this target (" + problem.field + "): " + problem.message;
      out.frames = std::move(capture.frames);
      out.target = capture.target;
      meta.timings_s["pipeline_total"] = perception_s;
      return out;
    }
    // Validate before returning: the perceived twin of this very capture.
    std::unique_ptr<ValidationHook> hook;
    std::ostringstream quiet;
    if (options.validation.enabled) {
      t0 = Clock::now();
      render::TargetSpec spec;
      spec.mask_label = capture.target_label;
      spec.X_WO = capture.target.X_WO;
      spec.upright_axis_O = capture.target.upright_axis_O;
      hook = std::make_unique<ValidationHook>();
      hook->Attach(BuildPerceivedTwinFromFrame(capture.labelled_frame, spec, cell, hook->MeshFolder(), "the cam_pick capture"),
                   options.validation, quiet, &request);
      meta.timings_s["perceived_twin"] = Since(t0);
    }
    const auto r = planner::pickplace::MakePickPlacePlanner(planner)->Plan(request);
    if (hook) meta.validation = hook->Summary(r.ok, r.validation_rejections, "the cam_pick capture");
    FillFromPlannerResult(r, &out);
    out.frames = std::move(capture.frames);
    out.target = capture.target;
    meta.timings_s["pipeline_total"] = perception_s + r.timings_s.at("total");
  }
  return out;
}

// Plan from a frames folder (docs/frames_format.md): no scene, no ground truth.
void PlanValidationOptions::Validate() const {
  if (!enabled) return;
  if (monte_carlo.trials < 1 || monte_carlo.trials > 10000)
    throw twinpick::InputError("--validate-trials", "validate_trials", "must be in [1, 10000]");
  if (max_candidates < 1 || max_candidates > 64)
    throw twinpick::InputError("--max-validations", "max_validations", "must be in [1, 64]");
  monte_carlo.Validate();
}

void CheckDenoisingStepsFlag(const std::string& planner_name, int denoising_steps) {
  if (denoising_steps == 0) return;
  if (planner_name != "diffusion")
    throw twinpick::InputError("--denoising-steps", "planner",
                               "applies to --planner diffusion only (got " + planner_name + ")");
  if (denoising_steps < 1 || denoising_steps > planner::learning::kDiffusionSteps)
    throw twinpick::InputError("--denoising-steps", "denoising_steps",
                               "must be in [1, " + std::to_string(planner::learning::kDiffusionSteps) + "], got " +
                                   std::to_string(denoising_steps));
}

ScenePlan PlanFromFrames(const std::string& planner_name, int scenario, const std::string& frames_dir,
                         const planner::pickplace::PlannerOptions& planner_options,
                         const PlanValidationOptions& validation, std::ostream* progress) {
  validation.Validate();
  if (planner_name != "diffusion" && planner_name != "baseline")
    throw twinpick::InputError("--planner", "planner",
                           "--frames plans with a perception planner (diffusion or baseline); '" + planner_name +
                               "' plans from ground truth, which a frames folder does not hold");
  if (scenario < 1 || scenario > 3)
    throw twinpick::InputError("--scenario", "scenario", "must be 1, 2 or 3 (the cell's static layout), got " +
                                                         std::to_string(scenario));
  // Read and check everything before planning.
  const render::TargetSpec target = render::ReadTargetSpec(frames_dir);
  const render::SensorFrame frame = render::ReadSensorFrameFiles(frames_dir, target.camera);
  render::CheckTargetVisible(frame, target, frames_dir);
  PlanSceneOptions options;
  options.planner = planner_options;
  options.planner.Validate();
  double load_s = 0.0;
  ScenePlan out;
  const auto networks = LoadPlannerNetworks(options, &load_s, &out.networks);
  const twin::StaticCell& cell = CachedStaticCell(scenario);
  std::vector<planner::perception::DepthImage> frames = {TargetOnlyImage(frame, target.mask_label)};
  planner::pickplace::TargetPoseEstimate estimate{target.X_WO, target.upright_axis_O};
  auto request = MakeSensorRequest(frames, estimate, cell, networks.get(), options.planner);
  // Validate before returning: the perceived twin of the same frames, built once.
  std::unique_ptr<ValidationHook> hook;
  std::ostringstream quiet;
  if (validation.enabled) {
    hook = std::make_unique<ValidationHook>();
    hook->Attach(BuildPerceivedTwin(frames_dir, scenario, hook->MeshFolder()), validation, progress ? *progress : quiet,
                 &request);
  }
  const auto r = planner::pickplace::MakePickPlacePlanner(planner_name)->Plan(request);
  // The plan file: no scene model is known (model_hash empty; replay it with --scene).
  twin::LogMetadata& meta = out.plan.meta;
  meta.planner = planner_name;
  meta.planner_version = TWINPICK_VERSION;
  meta.scenario = scenario;
  meta.target_object = static_cast<int>(target.mask_label) - 1;
  meta.world = "sensors: frames " + frames_dir;
  meta.timings_s["networks_load"] = load_s;
  if (hook) meta.validation = hook->Summary(r.ok, r.validation_rejections, frames_dir);
  FillFromPlannerResult(r, &out);
  return out;
}


}  // namespace twinpick::workflows
