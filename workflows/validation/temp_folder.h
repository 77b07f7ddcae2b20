#pragma once
// A folder under the system's temporary directory that lives as long as the object (removed
// with everything in it on destruction).
#include <string>

namespace twinpick::workflows {

class TempFolder {
 public:
  explicit TempFolder(const std::string& prefix);  // <tmp>/<prefix>-XXXXXX; throws std::runtime_error
  ~TempFolder();
  TempFolder(const TempFolder&) = delete;
  TempFolder& operator=(const TempFolder&) = delete;
  std::string path;
};

}  // namespace twinpick::workflows
