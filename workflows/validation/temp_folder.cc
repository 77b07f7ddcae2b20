#include "workflows/validation/temp_folder.h"

#include <stdlib.h>

#include <filesystem>
#include <stdexcept>

namespace twinpick::workflows {

TempFolder::TempFolder(const std::string& prefix) {
  namespace fs = std::filesystem;
  std::string pattern = (fs::temp_directory_path() / (prefix + "-XXXXXX")).string();
  if (!mkdtemp(pattern.data()))
    throw std::runtime_error("cannot create a temporary directory in " + fs::temp_directory_path().string());
  path = pattern;
}

TempFolder::~TempFolder() {
  std::error_code ec;
  std::filesystem::remove_all(path, ec);
}

}  // namespace twinpick::workflows
