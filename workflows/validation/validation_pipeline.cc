#include "workflows/validation/validation_pipeline.h"

#include <algorithm>
#include <chrono>
#include <memory>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "planner/validation/scene_geometry.h"
#include "twin/perturbed_execution.h"
#include "workflows/validation/run_recorder.h"
#include "workflows/validation/temp_folder.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/judge.h"
#include "twin/plan_validation.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;
namespace val = planner::validation;
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

val::CheckResult Skipped(const std::string& id, const std::string& title, const std::string& why) {
  val::CheckResult r;
  r.id = id;
  r.title = title;
  r.skipped = true;
  r.summary = "not run: " + why;
  return r;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  std::ostringstream ss;
  ss << f.rdbuf();
  return ss.str();
}

// The video and keyframes of a run directory, when it has them.
void ReadRunMedia(const std::string& run_dir, ValidationReport* rep) {
  if (fs::exists(run_dir + "/video.mp4")) rep->video_mp4 = ReadBytes(run_dir + "/video.mp4");
  if (!fs::is_directory(run_dir + "/keyframes")) return;
  std::vector<std::string> names;
  for (const auto& e : fs::directory_iterator(run_dir + "/keyframes"))
    if (e.path().extension() == ".png") names.push_back(e.path().string());
  std::sort(names.begin(), names.end());
  for (const auto& n : names) rep->keyframes_png.emplace_back(fs::path(n).stem().string(), ReadBytes(n));
}

// Scene identity: the plan's model hash (when it has one) against the scene's, the target index.
val::CheckResult SceneCheck(const PlanInput& input, const twin::Scene& scene, const std::string& hash, int target) {
  val::CheckResult r;
  r.id = "scene";
  r.title = "Plan recorded for this scene";
  r.limit_source = "meta.model_hash = ModelHash of the compiled scene (docs/log_schema.md)";
  const auto& meta = input.plan.meta;
  const int n = static_cast<int>(scene.objects.size());
  val::Violation v;
  v.where = "meta";
  if (target < 0 || target >= n) {
    v.message = "meta.target_object " + std::to_string(target) + " is not an object of this scene (it has " +
                std::to_string(n) + ")";
    r.violations.push_back(v);
  }
  if (!meta.model_hash.empty() && meta.model_hash != hash) {
    v.message = "the plan was recorded for another scene: model " + meta.model_hash + " (scenario " +
                std::to_string(meta.scenario) + ", seed " + std::to_string(meta.seed) +
                (meta.scene_file.empty() ? std::string() : ", scene file " + meta.scene_file) +
                "), but this scene (scenario " + std::to_string(scene.scenario) + ", seed " +
                std::to_string(scene.seed) + ") compiles to " + hash + "; re-plan for this scene";
    r.violations.push_back(v);
  }
  r.violation_count = static_cast<int>(r.violations.size());
  r.passed = r.violations.empty();
  if (!r.passed) r.summary = r.violations.front().message;
  else if (meta.model_hash.empty())
    r.summary = "ok, the " + std::string(ToString(input.format)) +
                " plan carries no model hash: checked against this scene by geometry and physics only";
  else r.summary = "ok, model hash " + hash + " matches";
  return r;
}

// The executed joints against the plan (the judge's tracking summary): the checks above hold
// for the planned motion, so the twin's execution must stay on it.
val::CheckResult TrackingCheck(const twin::TrackingError& tracking) {
  val::CheckResult c;
  c.id = "tracking";
  c.title = "Joint tracking in the twin";
  c.limit_source = "twin/judge.h max_tracking_error_rad (0.005 rad; the Panda's joint controller tracks within ~1 mrad)";
  const double limit_rad = twin::JudgeOptions{}.max_tracking_error_rad;
  if (!tracking.measured) {
    c.skipped = true;
    c.summary = "not measured";
    return c;
  }
  c.passed = tracking.max_rad <= limit_rad;
  c.summary = std::string(c.passed ? "ok, " : "") + "max " + val::Num(tracking.max_rad * 1000.0) + " mrad (joint " +
              std::to_string(tracking.worst_joint) + ", t=" + val::Num(tracking.t_at_max_s) + " s), median " +
              val::Num(tracking.median_rad * 1000.0) + " mrad, p95 " + val::Num(tracking.p95_rad * 1000.0) +
              " mrad (limit " + val::Num(limit_rad * 1000.0) + " mrad)";
  if (!c.passed) {
    val::Violation v;
    v.where = "panda_joint" + std::to_string(tracking.worst_joint);
    v.t_start_s = v.t_end_s = v.t_peak_s = tracking.t_at_max_s;
    v.value = tracking.max_rad;
    v.limit = limit_rad;
    v.excess = tracking.max_rad - limit_rad;
    v.unit = "rad";
    v.message = "executed joint " + std::to_string(tracking.worst_joint) + " is " + val::Num(tracking.max_rad) +
                " rad from the plan at t=" + val::Num(tracking.t_at_max_s) + " s" +
                (tracking.ref_speed_at_max_rad_s < 0.01 ? ", while the plan held the arm still: a contact pushed it"
                                                        : ", while moving");
    c.violations.push_back(v);
    c.violation_count = 1;
  }
  return c;
}

}  // namespace

void ValidationOptions::Validate() const {
  if (!(sweep.clearance_margin_m >= 0.0 && sweep.clearance_margin_m <= 0.1))
    throw twinpick::InputError("--margin", "margin", "clearance margin must be in [0, 0.1] m");
  if (!(sweep.self_margin_m >= 0.0 && sweep.self_margin_m <= 0.05))
    throw twinpick::InputError("--self-margin", "self_margin", "self-collision margin must be in [0, 0.05] m");
  if (!(sweep.max_step_m >= 1e-4 && sweep.max_step_m <= 0.001))
    throw twinpick::InputError("--max-step", "max_step", "sweep step must be in [0.0001, 0.001] m");
  video.Validate();
  if (run_monte_carlo) monte_carlo.Validate();
}

twin::Scene SceneForPlan(const PlanInput& input, const std::string& scene_flag) {
  if (scene_flag.empty() && input.format == PlanFormat::kCsv)
    throw twinpick::InputError("--scene", "scene",
                           "a CSV plan carries no scene; give the scene JSON it is meant for with --scene FILE");
  return ResolvePlanScene(input.plan, scene_flag);
}

ValidationReport RunValidation(const PlanInput& input, const twin::Scene& scene, const ValidationOptions& options,
                               std::ostream& progress) {
  options.Validate();
  const auto t_total = Clock::now();
  ValidationReport rep;
  rep.plan_source = input.source;
  rep.format = input.format;
  rep.plan_meta = input.plan.meta;
  rep.plan = input.plan.planned;
  rep.scene_label = "scenario " + std::to_string(scene.scenario) + ", seed " + std::to_string(scene.seed) + ", " +
                    std::to_string(scene.objects.size()) + " object(s)";
  // A CSV plan has no target of its own: the scene's.
  rep.target_object = input.plan.meta.model_hash.empty() && input.format == PlanFormat::kCsv ? scene.target_object
                                                                                              : input.plan.meta.target_object;
  progress << "twinpick validate: " << input.source << " (" << ToString(input.format) << ", " << rep.plan.size()
           << " knots, " << rep.plan.back().t_s << " s) against " << rep.scene_label << "\n";

  // The scene's model at rest.
  auto t0 = Clock::now();
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const mjModel& m = *model;
  const twin::CellIndex idx = twin::CellIndex::Resolve(m);
  twin::DataPtr data = twin::MakeData(m);
  mj_forward(&m, data.get());
  rep.scene_model_hash = twin::ModelHash(m);
  const twin::JointLimits jl = twin::ArmJointLimits(m, idx);
  rep.timings_s["load_scene"] = Since(t0);

  // 1. Scene identity.
  rep.checks.push_back(SceneCheck(input, scene, rep.scene_model_hash, rep.target_object));
  const bool scene_ok = rep.checks.back().passed;
  const bool target_ok = rep.target_object >= 0 && rep.target_object < static_cast<int>(scene.objects.size());

  // 2. Kinematic limits.
  progress << "  limits: position, velocity, acceleration, jerk\n";
  t0 = Clock::now();
  rep.limits = val::KinematicLimits::Panda(jl.q_min_rad, jl.q_max_rad);
  rep.derivatives = val::ComputeDerivatives(rep.plan);
  for (auto& c : val::CheckKinematicLimits(rep.plan, rep.limits, rep.derivatives)) rep.checks.push_back(std::move(c));
  const bool positions_ok = rep.checks[1].passed;
  rep.timings_s["limits"] = Since(t0);

  // 3. Dense collision sweep and 4. gripper events.
  if (target_ok) {
    t0 = Clock::now();
    val::SceneGeometry geometry(m, *data, idx);
    const auto events = val::FindGripperEvents(rep.plan, geometry.kinematics());
    const val::GripperEvent* close = nullptr;
    for (const auto& e : events)
      if (e.close && !close) close = &e;
      else if (!e.close && close && rep.t_open_s < 0) rep.t_open_s = e.t_s;
    if (close) rep.t_close_s = close->t_s;
    progress << "  collision sweep (<= " << options.sweep.max_step_m * 1000 << " mm steps, margin "
             << options.sweep.clearance_margin_m * 1000 << " mm)\n";
    const val::SweepResult sweep = val::SweepCollisions(rep.plan, geometry, rep.target_object, close, options.sweep);
    rep.clearance = sweep.clearance;
    rep.closest_environment = sweep.closest_environment;
    rep.closest_self = sweep.closest_self;
    rep.clearance_margin_m = options.sweep.clearance_margin_m;
    rep.self_margin_m = options.sweep.self_margin_m;
    rep.checks.push_back(sweep.environment);
    rep.checks.push_back(sweep.self);
    rep.timings_s["collision_sweep"] = Since(t0);
    rep.timings_s["collision_samples"] = static_cast<double>(sweep.samples);
    t0 = Clock::now();
    rep.checks.push_back(val::CheckGripperEvents(rep.plan, events, geometry, rep.target_object, scene.place_target_W_m,
                                                 options.gripper));
    rep.timings_s["gripper"] = Since(t0);
  } else {
    rep.checks.push_back(Skipped("environment", "Collisions with table, rack, obstacles and objects", "no valid target object"));
    rep.checks.push_back(Skipped("self", "Self-collision", "no valid target object"));
    rep.checks.push_back(Skipped("gripper", "Gripper events consistent with the motion", "no valid target object"));
  }

  // 5. Physics in the twin (needs the right scene and positions the executor accepts).
  const std::string physics_title = "Physics execution in the twin";
  if (!scene_ok) {
    rep.checks.push_back(Skipped("physics", physics_title, "the plan is for another scene"));
  } else if (!positions_ok) {
    rep.checks.push_back(Skipped("physics", physics_title, "joint positions outside the limits; the twin refuses the plan"));
  } else {
    if (options.recorded_run_dir.empty())
      progress << "  physics execution in the twin" << (options.video.enabled ? " (with video)" : "") << "\n";
    else
      progress << "  physics: the run recorded in " << options.recorded_run_dir << "\n";
    t0 = Clock::now();
    val::CheckResult phys;
    phys.id = "physics";
    phys.title = physics_title;
    phys.limit_source = "twin/judge.h (upright within 15 deg, within 5 cm of the place target, released, no arm contacts)";
    if (options.recorded_run_dir.empty()) {
      // Execute now: into --recordings, else a temporary folder deleted afterwards.
      std::unique_ptr<TempFolder> temp;
      ReplayRequest req;
      req.scene = scene;
      req.plan = input.plan;
      req.plan.meta.target_object = rep.target_object;
      req.plan_source = input.source;
      req.video = options.video;
      req.label = "validate";
      if (options.recordings_dir.empty()) temp = std::make_unique<TempFolder>("twinpick-validate");
      req.recordings_dir = temp ? temp->path : options.recordings_dir;
      const ReplayOutcome outcome = ReplayAndRecord(req, progress);
      rep.verdict = outcome.log.verdict;
      rep.executed = outcome.log.executed;
      rep.run_dir = temp ? "" : outcome.run_dir;
      if (options.video.enabled) ReadRunMedia(outcome.run_dir, &rep);
    } else {
      // A run recorded earlier (`twinpick report`): its verdict, samples and media, no new physics.
      const twin::TrajectoryLog run = twin::ReadLogJson(options.recorded_run_dir + "/log.json");
      rep.verdict = run.verdict;
      rep.executed = run.executed;
      rep.run_dir = options.recorded_run_dir;
      ReadRunMedia(options.recorded_run_dir, &rep);
      phys.limit_source += "; the run recorded in " + options.recorded_run_dir + " (not executed again)";
    }
    rep.physics_ran = true;
    phys.passed = rep.verdict.success;
    for (const auto& f : rep.verdict.findings) {
      val::Violation v;
      v.where = "twin";
      v.message = f;
      phys.violations.push_back(v);
    }
    phys.violation_count = static_cast<int>(phys.violations.size());
    phys.summary = std::string(rep.verdict.success ? "ok, " : "failed: ") + rep.verdict.reason + " (tilt " +
                   val::Num(rep.verdict.tilt_deg) + " deg, place error " + val::Num(rep.verdict.place_error_m) + " m)";
    rep.checks.push_back(phys);
    rep.checks.push_back(TrackingCheck(rep.verdict.tracking));
    rep.timings_s["physics"] = Since(t0);
    // 6. The same plan in perturbed twins: how likely it is to work on the real cell.
    if (options.run_monte_carlo && options.recorded_run_dir.empty()) {
      progress << "  monte carlo: " << options.monte_carlo.trials << " perturbed executions\n";
      t0 = Clock::now();
      rep.monte_carlo = RunMonteCarlo(scene, input.plan.planned, rep.target_object, options.monte_carlo, progress);
      rep.monte_carlo_ran = true;
      val::CheckResult mc;
      mc.id = "monte_carlo";
      mc.title = "Success under the cell's uncertainty";
      mc.limit_source = "95 % Wilson lower bound >= --min-success (" + options.monte_carlo.uncertainty_source + ")";
      mc.passed = rep.monte_carlo.approved;
      std::ostringstream summary;
      summary << rep.monte_carlo.successes << "/" << rep.monte_carlo.options.trials << " succeeded, P = "
              << val::Num(100.0 * rep.monte_carlo.success_probability) << " % (95 % interval "
              << val::Num(100.0 * rep.monte_carlo.interval_lo) << "-" << val::Num(100.0 * rep.monte_carlo.interval_hi)
              << " %), needed lower bound >= " << val::Num(100.0 * options.monte_carlo.min_success) << " %";
      mc.summary = summary.str();
      for (const auto& f : rep.monte_carlo.influences) {
        if (!f.significant || mc.violations.size() == 3) break;
        val::Violation v;
        v.where = "monte carlo";
        v.message = f.sentence;
        mc.violations.push_back(v);
      }
      mc.violation_count = static_cast<int>(mc.violations.size());
      rep.checks.push_back(mc);
      rep.timings_s["monte_carlo"] = Since(t0);
      // The worst trial again, filmed, for the operator.
      if (options.video.enabled && rep.monte_carlo.worst_trial >= 0) {
        t0 = Clock::now();
        TempFolder film("twinpick-worst");
        std::filesystem::create_directories(film.path + "/keyframes");
        RunRecorder recorder(scene, input.plan.planned, options.video, film.path + "/worst.mp4", film.path + "/keyframes");
        const auto& worst = rep.monte_carlo.trials[static_cast<size_t>(rep.monte_carlo.worst_trial)];
        const twin::Verdict worst_verdict = twin::ExecutePerturbed(
            m, idx, input.plan.planned, JudgeTaskFor(scene, rep.target_object), worst.perturbation,
            [&recorder](const mjData& d) { recorder.AddFrame(d); }, 1.0 / options.video.fps);
        recorder.Finish(&worst_verdict);
        rep.monte_carlo_worst_mp4 = ReadBytes(film.path + "/worst.mp4");
        rep.timings_s["monte_carlo_worst_video"] = Since(t0);
      }
    }
  }

  // Verdict: approved when no check failed and the physics ran and succeeded.
  for (const auto& c : rep.checks)
    if (!c.skipped && !c.passed) rep.reasons.push_back(c.title + ": " + c.summary);
  if (!rep.physics_ran && rep.reasons.empty()) rep.reasons.push_back("the physics execution did not run");
  rep.approved = rep.reasons.empty();
  rep.timings_s["total"] = Since(t_total);
  return rep;
}

}  // namespace twinpick::workflows
