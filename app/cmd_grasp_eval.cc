// `twinpick grasp-eval`: placeholder registration while the command is being written (replaced by its owner).
#include <iostream>

#include "app/commands.h"

namespace twinpick::app {

void RegisterGraspEvalCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("grasp-eval", "Floating-hand grasp evaluation (in development)");
  cmd->callback([&exit_code] {
    std::cerr << "twinpick grasp-eval: not available yet\n";
    exit_code = kExitBadInput;
  });
}

}  // namespace twinpick::app
