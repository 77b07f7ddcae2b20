// `twinpick preflight --scene S [--plan P]`: plan (when no plan is given), validate, execute
// with video, and write one self-contained HTML report for the operator (docs/preflight.md).
#include <filesystem>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "workflows/validation/perceived_twin.h"
#include "workflows/validation/plan_input.h"
#include "workflows/validation/temp_folder.h"
#include "workflows/validation/preflight_report.h"
#include "workflows/evaluation/scene_planning.h"
#include "workflows/validation/validation_pipeline.h"
#include "workflows/validation/validation_report.h"
#include "twin/atomic_file.h"
#include "twin/data_paths.h"
#include "twin/given_scene_settle.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "twin/run_dir.h"
#include "twin/uncertainty_model.h"

namespace twinpick::app {

void RegisterPreflightCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("preflight", "Operator pre-flight: plan, validate, execute, write one HTML report");
  cmd->footer(
      "Plans the scene's pick-and-place (unless --plan is given), validates the plan like `twinpick validate`,\n"
      "executes it in the twin with video, and writes one self-contained HTML file (opens offline): verdict\n"
      "banner (id=\"verdict\", data-verdict=approved|rejected), checks, joint and clearance plots (SVG),\n"
      "keyframes, the video, planner statistics. Exit 0: approved, 1: rejected or no plan, 2: bad input.");
  struct Flags {
    std::string scene, plan, frames, out = "preflight.html", planner = "oracle";
    int scenario = 0;
    std::uint64_t seed = 0;
    ValidationOptions options;
  };
  auto flags = std::make_shared<Flags>();
  flags->options.video.enabled = true;
  flags->options.video.msaa_samples = 4;  // the operator watches it (docs/rendering.md "Video looks")
  cmd->add_option("--scene", flags->scene, "scene JSON (or give --scenario and --seed)");
  cmd->add_option("--scenario", flags->scenario, "scenario 1..3 of a generated scene (with --seed, instead of --scene)");
  cmd->add_option("--seed", flags->seed, "seed of the generated scene");
  cmd->add_option("--frames", flags->frames,
                  "validate --plan in the perceived twin built from this frames folder (with --scenario: the cell's "
                  "static layout; docs/validation.md)");
  cmd->add_option("--plan", flags->plan, "plan file to validate (trajectory-log JSON or CSV); default: plan now");
  cmd->add_option("--planner", flags->planner, "planner used when no --plan is given (oracle, scripted, diffusion, baseline)")->capture_default_str();
  cmd->add_option("-o,--out", flags->out, "the HTML report to write (atomically)")->capture_default_str();
  cmd->add_option("--margin", flags->options.sweep.clearance_margin_m, "clearance margin to the environment [m]")
      ->capture_default_str();
  cmd->add_option("--self-margin", flags->options.sweep.self_margin_m, "self-collision margin [m]")->capture_default_str();
  cmd->add_option("--fps", flags->options.video.fps, "video frame rate")->capture_default_str();
  cmd->add_option("--width", flags->options.video.width_px, "video width in pixels")->capture_default_str();
  cmd->add_option("--height", flags->options.video.height_px, "video height in pixels")->capture_default_str();
  cmd->add_option("--camera", flags->options.video.camera, "camera of the video (cam_overview, cam_pick, cam_rack)")
      ->capture_default_str();
  AddVideoLookFlags(cmd, &flags->options.video);
  // Monte Carlo (issue 14): the plan in perturbed twins, the probability and what it hinges on.
  MonteCarloOptions& mc = flags->options.monte_carlo;
  mc.trials = 0;
  auto uncertainty = std::make_shared<std::string>();
  cmd->add_option("--trials", mc.trials, "Monte Carlo: perturbed executions, [0, 100000] (0 = none)")->capture_default_str();
  cmd->add_option("--uncertainty", *uncertainty, "Monte Carlo: the cell's uncertainty JSON (default: documented defaults)");
  cmd->add_option("--min-success", mc.min_success, "Monte Carlo: approve when the 95 % lower bound >= this, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--trial-seed", mc.seed, "Monte Carlo: seed of the perturbations")->capture_default_str();
  cmd->add_option("--threads", mc.threads, "Monte Carlo: threads, [0, 64] (0 = all cores)")->capture_default_str();
  cmd->callback([flags, uncertainty, &exit_code]() {
    // Every input checked before any work.
    MonteCarloOptions& mc = flags->options.monte_carlo;
    flags->options.run_monte_carlo = ConfigureMonteCarlo(&mc, *uncertainty);
    flags->options.Validate();
    CheckPlannerName(flags->planner);
    if (flags->scene.empty() && flags->scenario == 0 && flags->plan.empty())
      throw twinpick::InputError("--scene", "scene", "give --scene FILE, or --scenario N --seed S, or --plan P");
    if (!flags->scene.empty() && flags->scenario != 0)
      throw twinpick::InputError("--scenario", "scenario", "give either --scene or --scenario/--seed, not both");
    const std::filesystem::path out_dir = std::filesystem::absolute(flags->out).parent_path();
    if (!std::filesystem::is_directory(out_dir))
      throw twinpick::InputError("--out", "out", "directory " + out_dir.string() + " does not exist");
    std::unique_ptr<PlanInput> input;
    if (!flags->plan.empty()) input = std::make_unique<PlanInput>(LoadPlanFile(flags->plan));
    twin::Scene scene;
    std::unique_ptr<TempFolder> meshes;
    std::string world_note;
    if (!flags->frames.empty()) {
      // The perceived twin: the cell of --scenario and the objects as the camera saw them.
      if (!input) throw twinpick::InputError("--frames", "plan", "--frames validates a given plan: add --plan P");
      if (!flags->scene.empty()) throw twinpick::InputError("--frames", "frames", "give --frames or --scene, not both");
      if (flags->scenario < 1 || flags->scenario > 3)
        throw twinpick::InputError("--scenario", "scenario", "--frames needs the cell's static layout: 1, 2 or 3");
      meshes = std::make_unique<TempFolder>("twinpick-perceived");
      const PerceivedTwin twin = BuildPerceivedTwin(flags->frames, flags->scenario, meshes->path);
      *input = ForPerceivedTwin(*input, twin);
      scene = twin.scene;
      world_note = "perceived twin from " + flags->frames + " (" + std::to_string(scene.objects.size()) + " object(s))";
      std::cerr << "twinpick preflight: " << world_note << "\n";
    } else if (!flags->scene.empty()) {
      scene = twin::LoadSettledSceneJson(flags->scene, twin::MjcfDir());
    } else if (flags->scenario != 0) {
      std::cerr << "twinpick preflight: generating scene (scenario " << flags->scenario << ", seed " << flags->seed << ")\n";
      scene = twin::GenerateScene(flags->scenario, flags->seed,
                                  twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json"), twin::MjcfDir());
    } else {
      scene = SceneForPlan(*input, "");
    }
    PreflightInfo info;
    info.created_utc = twin::UtcNowIso8601();
    info.scene = &scene;
    info.title = world_note.empty() ? "twinpick pre-flight: scenario " + std::to_string(scene.scenario) + ", seed " +
                                          std::to_string(scene.seed)
                                    : "twinpick pre-flight in the " + world_note;
    // Plan when no plan is given.
    if (!input) {
      std::cerr << "twinpick preflight: planning with " << flags->planner << "\n";
      ScenePlan planned = PlanScene(flags->planner, scene);
      info.planner = flags->planner;
      info.planner_message = planned.ok ? planned.message : planned.failure + ": " + planned.message;
      info.world = planned.plan.meta.world;
      if (!planned.ok) {
        const std::string label = "scenario " + std::to_string(scene.scenario) + ", seed " + std::to_string(scene.seed);
        twin::WriteFileAtomic(flags->out, RenderNoPlanHtml(label, info, info.planner_message));
        std::cout << "VERDICT: REJECTED\n  reason: no plan: " << info.planner_message << "\n  report: " << flags->out << "\n";
        exit_code = kExitTaskFailed;
        return;
      }
      input = std::make_unique<PlanInput>();
      input->plan = planned.plan;
      input->format = PlanFormat::kLogJson;
      input->source = "(planned by " + flags->planner + ")";
    }
    const ValidationReport report = RunValidation(*input, scene, flags->options, std::cerr);
    std::cerr << "twinpick preflight: writing " << flags->out << "\n";
    twin::WriteFileAtomic(flags->out, RenderPreflightHtml(report, info));
    PrintValidationReport(report, std::cout);
    std::cout << "  report: " << flags->out << "\n";
    exit_code = report.approved ? kExitOk : kExitTaskFailed;
  });
}

}  // namespace twinpick::app
