// `twinpick plan`: plan a pick-and-place for a scene (or from camera frames) and write the plan file.
#include <iomanip>
#include <iostream>

#include "app/commands.h"
#include "workflows/evaluation/scene_planning.h"
#include "workflows/validation/sensor_capture.h"
#include "planner/pickplace/pick_place_planner.h"
#include "twin/data_paths.h"
#include "twin/given_scene_settle.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "twin/render/frame_io.h"
#include "twin/trajectory_log_io.h"
#include "twin/uncertainty_model.h"

namespace twinpick::app {
namespace {

struct PlanFlags {
  std::string planner = "oracle", scene, frames, out, depth_noise = "none", pose_error = "none";
  int scenario = 1;
  std::uint64_t seed = 0;
  int threads = 0;  // perception planners' threads (0 = all cores)
  int denoising_steps = 0;  // diffusion: reverse steps over the K-step schedule (0: the planner's default)
  PlanValidationOptions validation;  // --validate (with --frames)
  std::string uncertainty;
};

}  // namespace

void RegisterPlanCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("plan", "Plan a pick-and-place for a scene and write the plan file");
  cmd->footer(
      "The scene is --scene SCENE.json, or generated from --scenario and --seed; or --frames DIR plans from\n"
      "a camera frame folder alone (docs/frames_format.md; --scenario names the cell's static layout).\n"
      "oracle and scripted plan from ground truth; diffusion and baseline from the sensors only (the twin's\n"
      "rendered frame with --depth-noise, the target's mask, a pose estimate with --pose-error). The plan file\n"
      "is a trajectory log without its executed part (docs/log_schema.md), with per-stage planning times;\n"
      "run it with `twinpick replay PLAN.json`. Exit 0: plan found, 1: no plan (reason printed), 2: bad input.");
  auto flags = std::make_shared<PlanFlags>();
  cmd->add_option("--planner", flags->planner, "oracle, scripted, diffusion or baseline")->capture_default_str();
  cmd->add_option("--scenario", flags->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "scene seed")->capture_default_str();
  cmd->add_option("--scene", flags->scene, "scene JSON instead of --scenario/--seed");
  cmd->add_option("--frames", flags->frames, "plan from this camera frame folder (no scene)");
  cmd->add_option("--depth-noise", flags->depth_noise, "perception planners: none, kinect or d435")->capture_default_str();
  cmd->add_option("--pose-error", flags->pose_error, "perception planners: none, default or MM,YAW_DEG,TILT_DEG")
      ->capture_default_str();
  cmd->add_option("--threads", flags->threads,
                  "perception planners: threads (diffusion: the candidates; both: the perception stage and the motion's two sides), 0 = all cores (the "
                  "plan is the same for any count)")
      ->capture_default_str();
  cmd->add_option("--denoising-steps", flags->denoising_steps,
                  "diffusion planner: reverse steps over the network's 100-step schedule, [1, 100] (default: the "
                  "planner's; docs/benchmarks.md)");
  cmd->add_option("--out", flags->out, "plan file to write")->required();
  cmd->add_flag("--validate", flags->validation.enabled,
                "with --frames: return the first candidate plan that passes a Monte Carlo in the perceived twin (docs/validation.md)");
  cmd->add_option("--validate-trials", flags->validation.monte_carlo.trials, "--validate: perturbed runs per candidate plan, [1, 10000]")
      ->capture_default_str();
  cmd->add_option("--min-success", flags->validation.monte_carlo.min_success,
                  "--validate: the 95 % lower bound a candidate needs, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--max-validations", flags->validation.max_candidates, "--validate: candidate plans validated at most, [1, 64]")
      ->capture_default_str();
  cmd->add_option("--uncertainty", flags->uncertainty, "--validate: the cell's uncertainty JSON (default: documented defaults)");
  cmd->callback([flags, &exit_code]() {
    // The planner's options from the flags, checked before anything runs.
    planner::pickplace::PlannerOptions planner_options;
    planner_options.threads = flags->threads;
    CheckDenoisingStepsFlag(flags->planner, flags->denoising_steps);
    if (flags->denoising_steps != 0) planner_options.denoising_steps = flags->denoising_steps;
    ScenePlan plan;
    if (!flags->frames.empty()) {
      if (!flags->scene.empty()) throw twinpick::InputError("--frames", "frames", "give --frames or --scene, not both");
      std::cerr << "twinpick plan: planner " << flags->planner << " from frames " << flags->frames << ", scenario "
                << flags->scenario << " cell\n";
      if (!flags->uncertainty.empty()) {
        flags->validation.monte_carlo.uncertainty = twin::LoadUncertaintyModel(flags->uncertainty);
        flags->validation.monte_carlo.uncertainty_source = flags->uncertainty;
      }
      plan = PlanFromFrames(flags->planner, flags->scenario, flags->frames, planner_options, flags->validation,
                            &std::cerr);
    } else {
      if (flags->validation.enabled)
        throw twinpick::InputError("--validate", "validate", "validates in the perceived twin of a frames folder: give --frames");
      twin::Scene scene;
      if (!flags->scene.empty()) {
        scene = twin::LoadSettledSceneJson(flags->scene, twin::MjcfDir());
      } else {
        if (flags->scenario < 1 || flags->scenario > 3)
          throw twinpick::InputError("--scenario", "scenario", "must be 1, 2 or 3, got " + std::to_string(flags->scenario));
        const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
        scene = twin::GenerateScene(flags->scenario, flags->seed, catalog, twin::MjcfDir());
      }
      PlanSceneOptions options;
      options.planner = planner_options;
      options.planner.Validate();
      options.sensors.depth_noise = flags->depth_noise;
      options.sensors.pose_error = twin::ParsePoseErrorModel(flags->pose_error);
      options.sensors.seed = flags->seed;
      options.sensors.Validate();
      std::cerr << "twinpick plan: planner " << flags->planner << ", " << scene.objects.size()
                << " object(s), target obj_" << scene.target_object << "\n";
      plan = PlanScene(flags->planner, scene, options);
      plan.plan.meta.scene_file = flags->scene;
    }
    std::cerr << "  world: " << plan.plan.meta.world << "\n";
    for (const auto& [stage, s] : plan.plan.meta.timings_s)
      std::cerr << "  " << std::left << std::setw(28) << stage << std::fixed << std::setprecision(4) << s << " s\n";
    if (!plan.ok) {
      std::cout << "NO PLAN (" << plan.failure << "): " << plan.message << "\n";
      exit_code = kExitTaskFailed;
      return;
    }
    twin::WriteLogJson(plan.plan, flags->out);
    std::cout << "plan written to " << flags->out << ": " << plan.plan.planned.size() << " knots, "
              << plan.plan.planned.back().t_s << " s; " << plan.message << "\n";
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
