#pragma once
// SHA-256 (FIPS 180-4) of bytes and files: the hashes in results' provenance (weights, catalogs).
#include <cstddef>
#include <cstdint>
#include <string>

namespace twinpick {

// Incremental hasher: Update() any number of times, then HexDigest() once.
class Sha256 {
 public:
  Sha256();
  void Update(const void* data, std::size_t bytes);
  void Update(const std::string& text) { Update(text.data(), text.size()); }
  std::string HexDigest();  // 64 lowercase hex digits; the hasher is spent afterwards

 private:
  void Block(const std::uint8_t* block);  // one 64-byte block into state_
  std::uint32_t state_[8];
  std::uint8_t buffer_[64];
  std::size_t buffered_ = 0;
  std::uint64_t total_bytes_ = 0;
};

std::string Sha256Hex(const std::string& bytes);
// The file's hash; throws InputError naming the file when it cannot be read.
std::string Sha256File(const std::string& path);

}  // namespace twinpick
