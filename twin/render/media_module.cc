// Opening the media module (see media_module.h).
#include "twin/render/media_module.h"

#include <stdexcept>

#include "twin/module_loader.h"

namespace twinpick::render {

const MediaModuleTable& MediaModule() {
  // Opened on first use; a table of another version is a build mix-up.
  static const MediaModuleTable* table = [] {
    using Entry = const MediaModuleTable* (*)();
    const auto entry = reinterpret_cast<Entry>(twin::LoadModuleEntry(kMediaModuleName, kMediaModuleEntry));
    const MediaModuleTable* t = entry();
    if (t == nullptr || t->version != kMediaModuleVersion)
      throw std::runtime_error(std::string("module lib") + kMediaModuleName + ".so: version mismatch (rebuild)");
    return t;
  }();
  return *table;
}

}  // namespace twinpick::render
