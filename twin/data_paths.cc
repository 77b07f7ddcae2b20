#include "twin/data_paths.h"

#include <limits.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>

namespace twinpick::twin {

std::string ExecutableDir() {
  char exe[PATH_MAX];
  const ssize_t n = readlink("/proc/self/exe", exe, sizeof(exe) - 1);
  if (n <= 0) return "";
  exe[n] = '\0';
  return std::filesystem::path(exe).parent_path().string();
}

std::string InstalledDataDir() {
  const std::string bin = ExecutableDir();
  if (bin.empty()) return "";
  const std::filesystem::path share = std::filesystem::path(bin).parent_path() / "share" / "twinpick";
  std::error_code ec;
  return std::filesystem::is_regular_file(share / "mjcf" / "cell.xml", ec) ? share.string() : "";
}

std::string DataDir() {
  // The environment, then an installed copy's share folder, then the source tree built from.
  const char* env = std::getenv("TWINPICK_DATA_DIR");
  if (env != nullptr && env[0] != '\0') return env;
  static const std::string installed = InstalledDataDir();
  if (!installed.empty()) return installed;
  return TWINPICK_SOURCE_DIR;
}

std::string MjcfDir() { return DataDir() + "/mjcf"; }
std::string AssetsDir() { return DataDir() + "/assets"; }

}  // namespace twinpick::twin
