// `twinpick validate`: placeholder registration while the command is being written (replaced by its owner).
#include <iostream>

#include "app/commands.h"

namespace twinpick::app {

void RegisterValidateCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("validate", "Validate a plan offline (in development)");
  cmd->callback([&exit_code] {
    std::cerr << "twinpick validate: not available yet\n";
    exit_code = kExitBadInput;
  });
}

}  // namespace twinpick::app
