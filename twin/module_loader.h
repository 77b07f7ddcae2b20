#pragma once
// The program's heavy optional halves live in modules loaded on first use, so that a command pays
// at start-up only for what it runs (issue 13): libtwinpick_torch.so (LibTorch: the networks and
// training) and libtwinpick_media.so (OpenCV's image codecs and video I/O, which pull in GDAL, Qt
// and FFmpeg). Each module exports one C entry returning its function table.
#include <stdexcept>
#include <string>

namespace twinpick::twin {

// Folders searched for a module, in order: $TWINPICK_MODULE_DIR (when set), the build's module
// folder (compiled in), and <executable's folder>/../lib/twinpick (an installed copy).
std::string ModuleSearchPath();

// dlopen()s lib<name>.so from the first folder of ModuleSearchPath() that holds it (once per
// process; later calls reuse it) and returns its symbol `entry`. Throws std::runtime_error naming
// the module, the folders searched and the loader's message when it cannot.
void* LoadModuleEntry(const std::string& name, const std::string& entry);

// The function table a module's entry returns (`const Table* entry()`, Table starting with
// `int version`); std::runtime_error when the module is missing or its table has another version.
template <typename Table>
const Table& OpenModuleTable(const std::string& name, const std::string& entry, int version) {
  using Entry = const Table* (*)();
  const Table* table = reinterpret_cast<Entry>(LoadModuleEntry(name, entry))();
  if (table == nullptr || table->version != version)
    throw std::runtime_error("module lib" + name + ".so: table version mismatch (rebuild with scripts/setup)");
  return *table;
}

}  // namespace twinpick::twin
