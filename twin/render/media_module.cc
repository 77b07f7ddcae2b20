// Opening the media module (see media_module.h).
#include "twin/render/media_module.h"

#include "twin/module_loader.h"

namespace twinpick::render {

const MediaModuleTable& MediaModule() {
  static const MediaModuleTable& table =
      twin::OpenModuleTable<MediaModuleTable>(kMediaModuleName, kMediaModuleEntry, kMediaModuleVersion);
  return table;
}

}  // namespace twinpick::render
