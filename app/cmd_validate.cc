// `twinpick validate PLAN`: check a plan offline (limits, dense collision sweep, gripper
// events, physics in the twin) and approve or reject it (docs/validation.md).
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "common/input_error.h"
#include "twin/uncertainty_model.h"
#include "workflows/validation/perceived_twin.h"
#include "workflows/validation/plan_input.h"
#include "workflows/validation/temp_folder.h"
#include "workflows/validation/validation_pipeline.h"
#include "workflows/validation/validation_report.h"

namespace twinpick::app {

void RegisterValidateCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("validate", "Validate a plan offline: limits, collisions, gripper events, physics");
  cmd->footer(
      "PLAN is a trajectory-log JSON (docs/log_schema.md) or a CSV joint trajectory with the header\n"
      "t_s,q1_rad,...,q7_rad,gripper (docs/validation.md); the format is detected from the content.\n"
      "Checks: scene identity, joint position/velocity/acceleration/jerk limits, a dense collision sweep\n"
      "(<= 1 mm of travel per sample) against table, rack, obstacles, objects and the robot itself with a\n"
      "clearance margin, gripper events, then the execution in the twin with physics and the judge.\n"
      "--trials N also runs the plan in N perturbed twins (--uncertainty FILE, defaults in docs/validation.md) and\n"
      "approves only when the success probability's 95 % lower bound is >= --min-success. --frames DIR validates\n"
      "in the perceived twin: the cell of --scenario plus the objects as the camera saw them (docs/validation.md).\n"
      "Exit 0: approved, 1: rejected (reasons printed), 2: bad input (nothing written).");
  struct Flags {
    std::string plan, scene, report, recordings, uncertainty, frames;
    int scenario = 0;
    ValidationOptions options;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("plan", flags->plan, "plan file (trajectory-log JSON or CSV)")->required();
  cmd->add_option("--scene", flags->scene,
                  "scene JSON the plan is meant for (default: the plan's own scene; required for CSV)");
  cmd->add_option("--report", flags->report, "also write the report as JSON to this file (atomically)");
  cmd->add_option("--recordings", flags->recordings,
                  "keep the physics run directory under this directory (default: a temporary one, deleted)");
  cmd->add_option("--margin", flags->options.sweep.clearance_margin_m, "clearance margin to the environment [m]")
      ->capture_default_str();
  cmd->add_option("--self-margin", flags->options.sweep.self_margin_m, "self-collision margin [m]")->capture_default_str();
  MonteCarloOptions& mc = flags->options.monte_carlo;
  mc.trials = 0;
  cmd->add_option("--trials", mc.trials, "Monte Carlo: perturbed executions, [0, 100000] (0 = the nominal run only)")
      ->capture_default_str();
  cmd->add_option("--uncertainty", flags->uncertainty, "Monte Carlo: the cell's uncertainty JSON (default: the documented defaults)");
  cmd->add_option("--min-success", mc.min_success, "Monte Carlo: approve when the 95 % lower bound of P(success) >= this, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--trial-seed", mc.seed, "Monte Carlo: seed of the perturbations (same seed, same report)")->capture_default_str();
  cmd->add_option("--threads", mc.threads, "Monte Carlo: threads, [0, 64] (0 = all cores; the report does not depend on it)")
      ->capture_default_str();
  cmd->add_option("--frames", flags->frames, "validate in the perceived twin built from this frames folder (docs/frames_format.md)");
  cmd->add_option("--scenario", flags->scenario, "with --frames: the cell's static layout, 1-3");
  cmd->callback([flags, &exit_code]() {
    flags->options.recordings_dir = flags->recordings;
    MonteCarloOptions& mc = flags->options.monte_carlo;
    flags->options.run_monte_carlo = ConfigureMonteCarlo(&mc, flags->uncertainty);
    flags->options.Validate();
    const PlanInput loaded = LoadPlanFile(flags->plan);
    // The twin to validate in: the perceived one (from frames), or the plan's / --scene's scene.
    PlanInput input = loaded;
    twin::Scene scene;
    std::unique_ptr<TempFolder> meshes;
    if (!flags->frames.empty()) {
      if (!flags->scene.empty()) throw twinpick::InputError("--frames", "frames", "give --frames or --scene, not both");
      if (flags->scenario < 1 || flags->scenario > 3)
        throw twinpick::InputError("--scenario", "scenario", "--frames needs the cell's static layout: 1, 2 or 3");
      meshes = std::make_unique<TempFolder>("twinpick_perceived");
      const PerceivedTwin twin = BuildPerceivedTwin(flags->frames, flags->scenario, meshes->path);
      std::cerr << "twinpick validate: perceived twin from " << flags->frames << ": " << twin.scene.objects.size()
                << " object(s), target perceived_" << twin.labels[static_cast<size_t>(twin.scene.target_object)] << "\n";
      for (const auto& note : twin.notes) std::cerr << "  " << note << "\n";
      input = ForPerceivedTwin(loaded, twin);
      scene = twin.scene;
    } else {
      scene = SceneForPlan(input, flags->scene);
    }
    const ValidationReport report = RunValidation(input, scene, flags->options, std::cerr);
    if (!flags->report.empty()) WriteValidationReportJson(report, flags->report);
    PrintValidationReport(report, std::cout);
    exit_code = report.approved ? kExitOk : kExitTaskFailed;
  });
}

}  // namespace twinpick::app
