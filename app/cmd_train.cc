// `twinpick train`: placeholder registration while the command is being written (replaced by its owner).
#include <iostream>

#include "app/commands.h"

namespace twinpick::app {

void RegisterTrainCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("train", "Train the grasp networks (in development)");
  cmd->callback([&exit_code] {
    std::cerr << "twinpick train: not available yet\n";
    exit_code = kExitBadInput;
  });
}

}  // namespace twinpick::app
