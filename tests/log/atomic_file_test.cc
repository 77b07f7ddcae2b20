// Atomic writes: the target appears complete or not at all, and no temporary file survives.
#include "twin/atomic_file.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>
#include <stdexcept>

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;

// A fresh empty directory per test, removed afterwards.
class AtomicFileTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() /
           ("twinpick_atomic_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::set<std::string> Entries() const {
    std::set<std::string> out;
    for (const auto& e : fs::directory_iterator(dir_)) out.insert(e.path().filename().string());
    return out;
  }
  static std::string Slurp(const fs::path& p) {
    std::ifstream in(p, std::ios::binary);
    std::ostringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }

  fs::path dir_;
};

TEST_F(AtomicFileTest, WritesContentAndLeavesNoTemporary) {
  const std::string bytes = std::string("line one\n\0binary\xff", 17) + std::string(100000, 'x');
  WriteFileAtomic((dir_ / "out.json").string(), bytes);
  EXPECT_EQ(Slurp(dir_ / "out.json"), bytes);
  EXPECT_EQ(Entries(), (std::set<std::string>{"out.json"}));
}

TEST_F(AtomicFileTest, ReplacesAnExistingFile) {
  WriteFileAtomic((dir_ / "out.txt").string(), "old content that is longer");
  WriteFileAtomic((dir_ / "out.txt").string(), "new");
  EXPECT_EQ(Slurp(dir_ / "out.txt"), "new");
  EXPECT_EQ(Entries(), (std::set<std::string>{"out.txt"}));
}

TEST_F(AtomicFileTest, MissingDirectoryThrowsNamingThePathAndCreatesNothing) {
  const fs::path target = dir_ / "no_such_dir" / "out.json";
  try {
    WriteFileAtomic(target.string(), "data");
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(target.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(Entries().empty());
}

TEST_F(AtomicFileTest, FailedRenameRemovesTheTemporary) {
  // The target is a non-empty directory: the temporary is written, then the rename must fail.
  fs::create_directories(dir_ / "target" / "child");
  EXPECT_THROW(WriteFileAtomic((dir_ / "target").string(), "data"), std::runtime_error);
  EXPECT_EQ(Entries(), (std::set<std::string>{"target"}));
  EXPECT_TRUE(fs::is_directory(dir_ / "target" / "child"));
}

TEST_F(AtomicFileTest, TempSiblingKeepsDirectoryAndExtensionAndIsUnique) {
  const std::string final_path = (dir_ / "video.mp4").string();
  const std::string a = TempSiblingName(final_path);
  const std::string b = TempSiblingName(final_path);
  EXPECT_NE(a, b);
  EXPECT_EQ(fs::path(a).parent_path(), dir_);
  EXPECT_EQ(fs::path(a).extension(), ".mp4");
  EXPECT_EQ(fs::path(a).filename().string().rfind(".video.tmp-", 0), 0u) << a;
}

TEST_F(AtomicFileTest, OutputPathCommitPublishesTheWritersFile) {
  const fs::path target = dir_ / "frame.png";
  {
    AtomicOutputPath out(target.string());
    EXPECT_TRUE(fs::exists(out.temp_path()));  // reserved at construction
    EXPECT_FALSE(fs::exists(target));
    std::ofstream(out.temp_path(), std::ios::binary) << "pixels";
    out.Commit();
    EXPECT_TRUE(out.committed());
  }
  EXPECT_EQ(Slurp(target), "pixels");
  EXPECT_EQ(Entries(), (std::set<std::string>{"frame.png"}));
}

TEST_F(AtomicFileTest, OutputPathWithoutCommitLeavesNothing) {
  const fs::path target = dir_ / "video.mp4";
  {
    AtomicOutputPath out(target.string());
    std::ofstream(out.temp_path(), std::ios::binary) << "half a video";
  }
  EXPECT_FALSE(fs::exists(target));
  EXPECT_TRUE(Entries().empty());
}

TEST_F(AtomicFileTest, OutputPathCommitFailsWhenTheWriterLeftNoFile) {
  const fs::path target = dir_ / "video.mp4";
  AtomicOutputPath out(target.string());
  fs::remove(out.temp_path());
  EXPECT_THROW(out.Commit(), std::runtime_error);
  EXPECT_FALSE(out.committed());
  EXPECT_FALSE(fs::exists(target));
}

TEST_F(AtomicFileTest, OutputPathInMissingDirectoryThrows) {
  EXPECT_THROW(AtomicOutputPath((dir_ / "missing" / "video.mp4").string()), std::runtime_error);
  EXPECT_TRUE(Entries().empty());
}

}  // namespace
}  // namespace twinpick::twin
