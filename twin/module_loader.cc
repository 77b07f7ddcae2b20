// Finding and opening the program's modules (see module_loader.h).
#include "twin/module_loader.h"

#include <dlfcn.h>
#include <unistd.h>

#include <climits>
#include <cstdlib>
#include <filesystem>
#include <mutex>
#include <stdexcept>
#include <vector>

#include "twin/data_paths.h"

namespace twinpick::twin {
namespace {

std::vector<std::string> ModuleFolders() {
  // The environment, then an installed copy's <prefix>/lib/twinpick, then the build tree's.
  std::vector<std::string> folders;
  const char* env = std::getenv("TWINPICK_MODULE_DIR");
  if (env != nullptr && env[0] != '\0') folders.push_back(env);
  const std::string bin = ExecutableDir();
  if (!bin.empty()) {
    const std::filesystem::path installed = std::filesystem::path(bin).parent_path() / "lib" / "twinpick";
    std::error_code ec;
    if (std::filesystem::is_directory(installed, ec)) folders.push_back(installed.string());
  }
  folders.push_back(TWINPICK_MODULE_DIR);
  return folders;
}

}  // namespace

std::string ModuleSearchPath() {
  std::string out;
  for (const std::string& f : ModuleFolders()) out += (out.empty() ? "" : ":") + f;
  return out;
}

void* LoadModuleEntry(const std::string& name, const std::string& entry) {
  static std::mutex mutex;
  const std::lock_guard<std::mutex> lock(mutex);
  const std::string file = "lib" + name + ".so";
  // The first folder that holds the file; its loader error when it does not open.
  std::string why = "not found";
  for (const std::string& folder : ModuleFolders()) {
    const std::string path = folder + "/" + file;
    if (!std::filesystem::exists(path)) continue;
    void* handle = dlopen(path.c_str(), RTLD_NOW | RTLD_LOCAL);
    if (handle == nullptr) {
      why = dlerror();
      break;
    }
    void* symbol = dlsym(handle, entry.c_str());
    if (symbol == nullptr) throw std::runtime_error(path + ": module has no entry " + entry);
    return symbol;
  }
  throw std::runtime_error("module " + file + " (" + why + "; searched " + ModuleSearchPath() +
                           "): rebuild with scripts/setup, or set TWINPICK_MODULE_DIR");
}

}  // namespace twinpick::twin
