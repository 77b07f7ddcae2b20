// twinpick: the digital twin of a Panda + 2F-85 pick-and-place cell, and its planners.
#include <exception>
#include <iostream>

#include <CLI/CLI.hpp>

#include "app/commands.h"
#include "common/build_info.h"
#include "common/input_error.h"

int main(int argc, char** argv) {
  CLI::App app{
      "twinpick: a MuJoCo digital twin of a Franka Panda + Robotiq 2F-85 pick-and-place cell.\n"
      "Plans are executed with real physics, judged, and recorded (video + trajectory log)\n"
      "under recordings/<run-id>/.\n\n"
      "Start with:  twinpick demo          (default scene, end to end)\n"
      "             twinpick scene --help  (make a scene and its camera images)\n"
      "             twinpick replay --help (execute a plan file in the twin)\n\n"
      "Exit codes: 0 success, 1 task failed / plan rejected, 2 bad input."};
  const twinpick::BuildInfo& build = twinpick::GetBuildInfo();
  app.set_version_flag("--version", std::string("twinpick ") + build.version + " (commit " + build.git_commit + ", " +
                                        build.build_type + " build)");
  app.require_subcommand(1);

  // Subcommands register themselves and store their exit code.
  int exit_code = twinpick::app::kExitOk;
  twinpick::app::RegisterDemoCommand(app, exit_code);
  twinpick::app::RegisterSceneCommand(app, exit_code);
  twinpick::app::RegisterReplayCommand(app, exit_code);
  twinpick::app::RegisterPlanCommand(app, exit_code);
  twinpick::app::RegisterEvalCommand(app, exit_code);
  twinpick::app::RegisterObjectsCommand(app, exit_code);
  twinpick::app::RegisterDatagenCommand(app, exit_code);
  twinpick::app::RegisterTrainCommand(app, exit_code);
  twinpick::app::RegisterGraspEvalCommand(app, exit_code);
  twinpick::app::RegisterValidateCommand(app, exit_code);
  twinpick::app::RegisterPreflightCommand(app, exit_code);
  twinpick::app::RegisterSubmitCommand(app, exit_code);
  twinpick::app::RegisterReportCommand(app, exit_code);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int rc = app.exit(e);
    return rc == 0 ? 0 : twinpick::app::kExitBadInput;
  } catch (const twinpick::InputError& e) {
    std::cerr << "twinpick: error: " << e.what() << "\n";
    return twinpick::app::kExitBadInput;
  } catch (const std::exception& e) {
    std::cerr << "twinpick: internal error: " << e.what() << "\n";
    return 3;
  }
  return exit_code;
}
