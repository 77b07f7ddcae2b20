// `twinpick objects [--out DIR]`: regenerate the procedural object meshes and their catalog.
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "twin/data_paths.h"
#include "twin/input_error.h"
#include "twin/object_generator.h"

namespace twinpick::app {

void RegisterObjectsCommand(CLI::App& app, int& exit_code) {
  auto out_dir = std::make_shared<std::string>();
  CLI::App* cmd = app.add_subcommand(
      "objects", "Regenerate the procedural household objects (OBJ meshes + catalog.json)");
  cmd->add_option("--out", *out_dir,
                  "output folder (default: <data dir>/assets/objects); files are written atomically");
  cmd->callback([out_dir, &exit_code] {
    const std::string dir = out_dir->empty() ? twin::AssetsDir() + "/objects" : *out_dir;
    try {
      // Each file is written under a temporary name and renamed; the catalog comes last.
      twin::WriteObjectAssets(dir, [](const std::string& line) { std::cout << line << "\n"; });
      exit_code = kExitOk;
    } catch (const twin::InputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = kExitBadInput;
    }
  });
}

}  // namespace twinpick::app
