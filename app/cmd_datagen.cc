// `twinpick datagen`: placeholder registration while the command is being written (replaced by its owner).
#include <iostream>

#include "app/commands.h"

namespace twinpick::app {

void RegisterDatagenCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("datagen", "Generate grasp-learning data from the twin (in development)");
  cmd->callback([&exit_code] {
    std::cerr << "twinpick datagen: not available yet\n";
    exit_code = kExitBadInput;
  });
}

}  // namespace twinpick::app
