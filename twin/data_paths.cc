#include "twin/data_paths.h"

#include <cstdlib>

namespace twinpick::twin {

std::string DataDir() {
  const char* env = std::getenv("TWINPICK_DATA_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  return TWINPICK_SOURCE_DIR;
}

std::string MjcfDir() { return DataDir() + "/mjcf"; }
std::string AssetsDir() { return DataDir() + "/assets"; }

}  // namespace twinpick::twin
