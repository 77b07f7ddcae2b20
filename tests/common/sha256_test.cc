// SHA-256 against the FIPS 180-4 / NIST example vectors, fed whole and in odd-sized pieces.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/build_info.h"
#include "common/input_error.h"
#include "common/sha256.h"

namespace twinpick {
namespace {

TEST(Sha256, NistVectors) {
  EXPECT_EQ(Sha256Hex(""), "e3b0c44298fc1c149afbf4c8996fb92427ae41e4649b934ca495991b7852b855");
  EXPECT_EQ(Sha256Hex("abc"), "ba7816bf8f01cfea414140de5dae2223b00361a396177a9cb410ff61f20015ad");
  EXPECT_EQ(Sha256Hex("abcdbcdecdefdefgefghfghighijhijkijkljklmklmnlmnomnopnopq"),
            "248d6a61d20638b8e5c026930c3e6039a33ce45964ff2167f6ecedd419db06c1");
  EXPECT_EQ(Sha256Hex(std::string(1000000, 'a')), "cdc76e5c9914fb9281a1c7e284d73e67f1809a48a497200e046d39ccc7112cd0");
}

TEST(Sha256, PiecesAndFilesGiveTheSameHash) {
  std::string text;
  for (int i = 0; i < 5000; ++i) text.push_back(static_cast<char>((i * 131) % 251));
  const std::string whole = Sha256Hex(text);
  for (size_t piece : {1u, 7u, 63u, 64u, 65u, 1000u}) {
    Sha256 h;
    for (size_t at = 0; at < text.size(); at += piece) h.Update(text.substr(at, piece));
    EXPECT_EQ(h.HexDigest(), whole) << "pieces of " << piece;
  }
  const std::string path = (std::filesystem::temp_directory_path() / "twinpick_sha256_test.bin").string();
  std::ofstream(path, std::ios::binary) << text;
  EXPECT_EQ(Sha256File(path), whole);
  std::filesystem::remove(path);
  EXPECT_THROW(Sha256File(path), InputError);
}

TEST(BuildInfo, NamesVersionCommitAndBuildType) {
  const BuildInfo& b = GetBuildInfo();
  EXPECT_STREQ(b.version, TWINPICK_VERSION);
  // A git checkout gives 40 hex digits (+dirty); a tarball build says "unknown".
  const std::string commit = b.git_commit;
  EXPECT_TRUE(commit == "unknown" || (commit.size() >= 40 && commit.find_first_not_of("0123456789abcdef") >= 40)) << commit;
  EXPECT_STRNE(b.build_type, "");
}

}  // namespace
}  // namespace twinpick
