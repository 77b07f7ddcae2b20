// `twinpick validate PLAN`: check a plan offline (limits, dense collision sweep, gripper
// events, physics in the twin) and approve or reject it (docs/validation.md).
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "workflows/validation/plan_input.h"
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
      "Exit 0: approved, 1: rejected (reasons printed), 2: bad input (nothing written).");
  struct Flags {
    std::string plan, scene, report, recordings;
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
  cmd->callback([flags, &exit_code]() {
    flags->options.recordings_dir = flags->recordings;
    flags->options.Validate();
    const PlanInput input = LoadPlanFile(flags->plan);
    const twin::Scene scene = SceneForPlan(input, flags->scene);
    const ValidationReport report = RunValidation(input, scene, flags->options, std::cerr);
    if (!flags->report.empty()) WriteValidationReportJson(report, flags->report);
    PrintValidationReport(report, std::cout);
    exit_code = report.approved ? kExitOk : kExitTaskFailed;
  });
}

}  // namespace twinpick::app
