// `twinpick objects [--set shipped|wide] [--out DIR]`: regenerate the procedural object meshes and
// their catalog (the shipped set in assets/objects, or the wide set in assets/objects/wide).
#include <iostream>
#include <memory>
#include <string>

#include "app/commands.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/object_generator.h"
#include "twin/wide_object_set.h"

namespace twinpick::app {

void RegisterObjectsCommand(CLI::App& app, int& exit_code) {
  auto out_dir = std::make_shared<std::string>();
  auto set = std::make_shared<std::string>("shipped");
  CLI::App* cmd = app.add_subcommand(
      "objects", "Regenerate the procedural household objects (OBJ meshes + catalog.json)");
  cmd->add_option("--out", *out_dir,
                  "output folder (default: <data dir>/assets/objects, or .../objects/wide for --set wide); "
                  "files are written atomically");
  cmd->add_option("--set", *set,
                  "shipped (8 families, 48 + 16 shapes) or wide (14 families, 224 + 56 shapes, split by "
                  "shape parameter; docs/objects_and_scenes.md)")
      ->check(CLI::IsMember({"shipped", "wide"}))
      ->capture_default_str();
  cmd->callback([out_dir, set, &exit_code] {
    const bool wide = *set == "wide";
    const std::string dir = !out_dir->empty() ? *out_dir : twin::AssetsDir() + (wide ? "/objects/wide" : "/objects");
    try {
      // Each file is written under a temporary name and renamed; the catalog comes last.
      const auto print = [](const std::string& line) { std::cout << line << "\n"; };
      if (wide) twin::WriteWideObjectAssets(dir, print);
      else twin::WriteObjectAssets(dir, print);
      exit_code = kExitOk;
    } catch (const twinpick::InputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = kExitBadInput;
    }
  });
}

}  // namespace twinpick::app
