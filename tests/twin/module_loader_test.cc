// The module loader: a missing module or entry is an error naming the file and the folders
// searched; both of the program's modules open and give their tables (issue 13).
#include "twin/module_loader.h"

#include <gtest/gtest.h>

#include <stdexcept>
#include <string>

#include "planner/learning/torch_module.h"
#include "twin/render/media_module.h"

namespace twinpick::twin {
namespace {

std::string ErrorOf(const std::string& name, const std::string& entry) {
  try {
    LoadModuleEntry(name, entry);
  } catch (const std::runtime_error& e) {
    return e.what();
  }
  return "";
}

TEST(ModuleLoader, MissingModuleOrEntryNamesTheFileAndTheSearchPath) {
  const std::string missing = ErrorOf("twinpick_no_such_module", "entry");
  EXPECT_NE(missing.find("libtwinpick_no_such_module.so"), std::string::npos) << missing;
  EXPECT_NE(missing.find(TWINPICK_MODULE_DIR), std::string::npos) << missing;
  EXPECT_NE(missing.find("TWINPICK_MODULE_DIR"), std::string::npos) << missing;
  const std::string no_entry = ErrorOf(render::kMediaModuleName, "no_such_entry");
  EXPECT_NE(no_entry.find("no entry no_such_entry"), std::string::npos) << no_entry;
}

TEST(ModuleLoader, BothModulesOpenWithTheirTables) {
  EXPECT_NE(render::MediaModule().read_image, nullptr);
  EXPECT_EQ(render::MediaModule().version, render::kMediaModuleVersion);
  EXPECT_NE(planner::learning::TorchModule().load, nullptr);
  EXPECT_EQ(planner::learning::TorchModule().version, planner::learning::kTorchModuleVersion);
  // A table asked for with another version is refused.
  EXPECT_THROW(OpenModuleTable<render::MediaModuleTable>(render::kMediaModuleName, render::kMediaModuleEntry,
                                                         render::kMediaModuleVersion + 1),
               std::runtime_error);
}

}  // namespace
}  // namespace twinpick::twin
