#include "twin/run_dir.h"

#include <fcntl.h>
#include <stdio.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstdint>
#include <cstring>
#include <ctime>
#include <filesystem>
#include <random>
#include <stdexcept>
#include <system_error>

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;

// n random hex digits; one generator per thread, seeded from the OS.
std::string RandomHex(int n) {
  thread_local std::mt19937_64 rng([] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd();
  }());
  static const char* kDigits = "0123456789abcdef";
  std::string out;
  std::uint64_t v = rng();
  for (int i = 0; i < n; ++i, v >>= 4) out.push_back(kDigits[v & 0xf]);
  return out;
}

// Broken-down UTC time and milliseconds of now.
std::tm UtcNow(int* millis) {
  const auto now = std::chrono::system_clock::now();
  const std::time_t secs = std::chrono::system_clock::to_time_t(now);
  *millis = static_cast<int>(
      std::chrono::duration_cast<std::chrono::milliseconds>(now.time_since_epoch()).count() % 1000);
  std::tm tm{};
  gmtime_r(&secs, &tm);
  return tm;
}

bool IsSafeIdChar(char c) {
  return (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
         c == '-';
}

// A run id is one path component: safe characters (and '.'), not starting with '.'.
bool IsSafeRunId(const std::string& id) {
  if (id.empty() || id.size() > 200 || id[0] == '.') return false;
  for (char c : id)
    if (!IsSafeIdChar(c) && c != '.') return false;
  return true;
}

// Rename a directory, refusing to replace an existing target.
int RenameNoReplace(const std::string& from, const std::string& to) {
#ifdef RENAME_NOREPLACE
  if (::renameat2(AT_FDCWD, from.c_str(), AT_FDCWD, to.c_str(), RENAME_NOREPLACE) == 0) return 0;
  if (errno != EINVAL && errno != ENOSYS) return -1;
#endif
  // Filesystems without RENAME_NOREPLACE: check, then rename (rename(2) refuses a non-empty target).
  std::error_code ec;
  if (fs::exists(to, ec)) {
    errno = EEXIST;
    return -1;
  }
  return ::rename(from.c_str(), to.c_str());
}

}  // namespace

std::string UtcNowIso8601() {
  int ms = 0;
  const std::tm tm = UtcNow(&ms);
  char buf[80];
  std::snprintf(buf, sizeof(buf), "%04d-%02d-%02dT%02d:%02d:%02d.%03dZ", tm.tm_year + 1900,
                tm.tm_mon + 1, tm.tm_mday, tm.tm_hour, tm.tm_min, tm.tm_sec, ms);
  return buf;
}

std::string NewRunId(const std::string& label) {
  int ms = 0;
  const std::tm tm = UtcNow(&ms);
  char stamp[24];
  std::strftime(stamp, sizeof(stamp), "%Y%m%dT%H%M%SZ", &tm);
  // Filesystem-safe label: unsafe characters become '-', at most 40 characters.
  std::string safe;
  for (char c : label) {
    if (safe.size() == 40) break;
    safe.push_back(IsSafeIdChar(c) ? c : '-');
  }
  if (safe.empty()) safe = "run";
  return std::string(stamp) + "_" + safe + "_" + RandomHex(6);
}

RunDir::RunDir(const std::string& recordings_dir, const std::string& run_id) : run_id_(run_id) {
  if (!IsSafeRunId(run_id))
    throw std::runtime_error("cannot create run directory in '" + recordings_dir + "': run id '" +
                             run_id + "' is not a safe file name ([A-Za-z0-9_.-], not starting with '.')");
  final_path_ = (fs::path(recordings_dir) / run_id).string();
  partial_path_ = (fs::path(recordings_dir) / ("." + run_id + ".partial")).string();
  std::error_code ec;
  fs::create_directories(recordings_dir, ec);
  if (ec)
    throw std::runtime_error("cannot create recordings directory '" + recordings_dir + "': " + ec.message());
  if (fs::exists(final_path_, ec))
    throw std::runtime_error("cannot create run directory '" + final_path_ + "': it already exists");
  // create_directory reports false (no error) when the partial directory already exists.
  if (!fs::create_directory(partial_path_, ec)) {
    const std::string why = ec ? ec.message() : std::string("it already exists");
    throw std::runtime_error("cannot create run directory '" + partial_path_ + "': " + why);
  }
}

RunDir::~RunDir() {
  if (committed_) return;
  std::error_code ec;
  fs::remove_all(partial_path_, ec);
}

std::string RunDir::File(const std::string& name) const { return (fs::path(path()) / name).string(); }

void RunDir::Commit() {
  if (committed_) return;
  if (RenameNoReplace(partial_path_, final_path_) != 0)
    throw std::runtime_error("cannot commit run directory '" + final_path_ + "': " + std::strerror(errno));
  committed_ = true;
}

}  // namespace twinpick::twin
