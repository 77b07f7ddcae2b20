// Run ids and the run directory: published whole by Commit(), removed when abandoned.
#include "twin/run_dir.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <regex>
#include <stdexcept>

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;

class RunDirTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    root_ = fs::temp_directory_path() / ("twinpick_rundir_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(root_);
    recordings_ = root_ / "recordings";  // created by RunDir
  }
  void TearDown() override { fs::remove_all(root_); }

  std::size_t EntryCount() const {
    std::size_t n = 0;
    for ([[maybe_unused]] const auto& e : fs::directory_iterator(recordings_)) ++n;
    return n;
  }

  fs::path root_;
  fs::path recordings_;
};

TEST(RunIdTest, HasTimestampLabelAndRandomSuffix) {
  const std::string id = NewRunId("pick");
  EXPECT_TRUE(std::regex_match(id, std::regex(R"(\d{8}T\d{6}Z_pick_[0-9a-f]{6})"))) << id;
  EXPECT_NE(NewRunId("pick"), NewRunId("pick"));
}

TEST(RunIdTest, LabelIsMadeFilesystemSafe) {
  const std::string id = NewRunId("a/b c..\\d");
  EXPECT_TRUE(std::regex_match(id, std::regex(R"(\d{8}T\d{6}Z_a-b-c---d_[0-9a-f]{6})"))) << id;
  EXPECT_TRUE(std::regex_match(NewRunId(""), std::regex(R"(\d{8}T\d{6}Z_run_[0-9a-f]{6})")));
  const std::string long_id = NewRunId(std::string(100, 'L'));
  EXPECT_NE(long_id.find("_" + std::string(40, 'L') + "_"), std::string::npos) << long_id;
  EXPECT_EQ(long_id.find(std::string(41, 'L')), std::string::npos) << long_id;
}

TEST(RunIdTest, UtcTimestampIsIso8601) {
  EXPECT_TRUE(std::regex_match(UtcNowIso8601(),
                               std::regex(R"(\d{4}-\d{2}-\d{2}T\d{2}:\d{2}:\d{2}\.\d{3}Z)")))
      << UtcNowIso8601();
}

TEST_F(RunDirTest, CommitRenamesThePartialDirectoryIntoPlace) {
  RunDir run(recordings_.string(), "run_a");
  EXPECT_TRUE(fs::is_directory(recordings_ / ".run_a.partial"));
  EXPECT_FALSE(fs::exists(recordings_ / "run_a"));
  EXPECT_EQ(run.path(), (recordings_ / ".run_a.partial").string());
  std::ofstream(run.File("log.json")) << "{}";
  run.Commit();
  EXPECT_TRUE(run.committed());
  EXPECT_EQ(run.path(), (recordings_ / "run_a").string());
  EXPECT_TRUE(fs::is_regular_file(recordings_ / "run_a" / "log.json"));
  EXPECT_FALSE(fs::exists(recordings_ / ".run_a.partial"));
  EXPECT_EQ(EntryCount(), 1u);
}

TEST_F(RunDirTest, CommittedDirectorySurvivesDestruction) {
  { RunDir(recordings_.string(), "run_b").Commit(); }
  EXPECT_TRUE(fs::is_directory(recordings_ / "run_b"));
}

TEST_F(RunDirTest, AbandonedRunLeavesNothing) {
  {
    RunDir run(recordings_.string(), "run_c");
    fs::create_directories(run.File("keyframes"));
    std::ofstream(run.File("keyframes/0001.png")) << "png";
  }
  EXPECT_FALSE(fs::exists(recordings_ / "run_c"));
  EXPECT_EQ(EntryCount(), 0u);
}

TEST_F(RunDirTest, ExistingRunIsNeverReplaced) {
  fs::create_directories(recordings_ / "run_d");
  std::ofstream(recordings_ / "run_d" / "log.json") << "old";
  EXPECT_THROW(RunDir(recordings_.string(), "run_d"), std::runtime_error);
  EXPECT_TRUE(fs::exists(recordings_ / "run_d" / "log.json"));
}

TEST_F(RunDirTest, CommitFailsWhenTheFinalNameAppearedMeanwhile) {
  {
    RunDir run(recordings_.string(), "run_e");
    fs::create_directories(recordings_ / "run_e");  // e.g. a concurrent run with the same id
    EXPECT_THROW(run.Commit(), std::runtime_error);
    EXPECT_FALSE(run.committed());
    EXPECT_TRUE(fs::is_directory(run.partial_path()));
  }
  EXPECT_FALSE(fs::exists(recordings_ / ".run_e.partial"));
  EXPECT_TRUE(fs::is_directory(recordings_ / "run_e"));
}

TEST_F(RunDirTest, UnsafeRunIdsAreRefused) {
  EXPECT_THROW(RunDir(recordings_.string(), "../escape"), std::runtime_error);
  EXPECT_THROW(RunDir(recordings_.string(), ".hidden"), std::runtime_error);
  EXPECT_THROW(RunDir(recordings_.string(), ""), std::runtime_error);
  EXPECT_FALSE(fs::exists(root_ / "escape"));
}

}  // namespace
}  // namespace twinpick::twin
