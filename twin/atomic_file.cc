#include "twin/atomic_file.h"

#include <fcntl.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <random>
#include <stdexcept>

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;

// 64 random bits as 16 hex digits; one generator per thread, seeded from the OS.
std::string RandomHex64() {
  thread_local std::mt19937_64 rng([] {
    std::random_device rd;
    return (static_cast<std::uint64_t>(rd()) << 32) ^ rd() ^
           (static_cast<std::uint64_t>(::getpid()) << 16);
  }());
  static const char* kDigits = "0123456789abcdef";
  std::uint64_t v = rng();
  std::string out(16, '0');
  for (int i = 15; i >= 0; --i, v >>= 4) out[i] = kDigits[v & 0xf];
  return out;
}

[[noreturn]] void Fail(const std::string& path, const std::string& step, int err) {
  throw std::runtime_error("cannot write '" + path + "': " + step + ": " + std::strerror(err));
}

// Create a fresh temporary sibling of final_path with O_EXCL; returns its fd and name.
int CreateTempSibling(const std::string& final_path, std::string* temp_path) {
  for (int attempt = 0; attempt < 16; ++attempt) {
    *temp_path = TempSiblingName(final_path);
    const int fd = ::open(temp_path->c_str(), O_WRONLY | O_CREAT | O_EXCL | O_CLOEXEC, 0666);
    if (fd >= 0) return fd;
    if (errno != EEXIST) Fail(final_path, "cannot create temporary file '" + *temp_path + "'", errno);
  }
  Fail(final_path, "no free temporary name", EEXIST);
}

// Flush the directory entry of a rename to disk; best effort (some filesystems refuse).
void SyncParentDir(const std::string& path) {
  fs::path dir = fs::path(path).parent_path();
  if (dir.empty()) dir = ".";
  const int fd = ::open(dir.c_str(), O_RDONLY | O_DIRECTORY | O_CLOEXEC);
  if (fd < 0) return;
  ::fsync(fd);
  ::close(fd);
}

}  // namespace

std::string TempSiblingName(const std::string& final_path) {
  const fs::path p(final_path);
  const std::string name = "." + p.stem().string() + ".tmp-" + RandomHex64() + p.extension().string();
  return (p.parent_path() / name).string();
}

void WriteFileAtomic(const std::string& path, const std::string& bytes) {
  std::string temp;
  const int fd = CreateTempSibling(path, &temp);
  // Write everything, then make it durable before the rename publishes it.
  const char* data = bytes.data();
  std::size_t left = bytes.size();
  while (left > 0) {
    const ssize_t n = ::write(fd, data, left);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) {
      const int err = n < 0 ? errno : EIO;
      ::close(fd);
      ::unlink(temp.c_str());
      Fail(path, "write failed", err);
    }
    data += n;
    left -= static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    ::unlink(temp.c_str());
    Fail(path, "fsync failed", err);
  }
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    Fail(path, "close failed", err);
  }
  if (::rename(temp.c_str(), path.c_str()) != 0) {
    const int err = errno;
    ::unlink(temp.c_str());
    Fail(path, "rename failed", err);
  }
  SyncParentDir(path);
}

AtomicOutputPath::AtomicOutputPath(std::string final_path) : final_path_(std::move(final_path)) {
  // Reserve the temporary name so that no concurrent writer picks the same one.
  const int fd = CreateTempSibling(final_path_, &temp_path_);
  ::close(fd);
}

AtomicOutputPath::~AtomicOutputPath() {
  if (!committed_) ::unlink(temp_path_.c_str());
}

void AtomicOutputPath::Commit() {
  if (committed_) return;
  // The writer must have left a file at the temporary name; make it durable, then publish it.
  const int fd = ::open(temp_path_.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) Fail(final_path_, "the writer left no file at '" + temp_path_ + "'", errno);
  if (::fsync(fd) != 0) {
    const int err = errno;
    ::close(fd);
    Fail(final_path_, "fsync failed", err);
  }
  ::close(fd);
  if (::rename(temp_path_.c_str(), final_path_.c_str()) != 0) Fail(final_path_, "rename failed", errno);
  committed_ = true;
  SyncParentDir(final_path_);
}

}  // namespace twinpick::twin
