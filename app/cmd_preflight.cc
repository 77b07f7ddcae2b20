// `twinpick preflight`: placeholder registration while the command is being written (replaced by its owner).
#include <iostream>

#include "app/commands.h"

namespace twinpick::app {

void RegisterPreflightCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("preflight", "Operator pre-flight report (in development)");
  cmd->callback([&exit_code] {
    std::cerr << "twinpick preflight: not available yet\n";
    exit_code = kExitBadInput;
  });
}

}  // namespace twinpick::app
