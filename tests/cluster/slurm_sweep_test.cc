// `twinpick submit` on a real single-node Slurm cluster (scripts/slurm_local: munged, slurmctld
// and slurmd on localhost, started and stopped here): a 4-task eval array plus the merge job,
// one task requeued mid-run (it resumes from its checkpoint), and the merged table equal to a
// single-process run of the same scenes. Skips only where Slurm cannot run, saying why.
#include <gtest/gtest.h>

#include <chrono>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "tests/app/run_twinpick.h"
#include "workflows/cluster/slurm_sweep.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;
using testing::RunShell;

int CountLines(const fs::path& p) {
  std::ifstream in(p);
  int n = 0;
  std::string line;
  while (std::getline(in, line)) n += !line.empty();
  return n;
}

// The scenes both runs evaluate: 8 scenes of 1-2 objects, the oracle (no networks).
const std::string kEvalFlags = "--planner oracle --scenario 1 --scenes 8 --seed 4242 --min-objects 1 --max-objects 2";

class SlurmSweepTest : public ::testing::Test {
 protected:
  void SetUp() override {
    root_ = fs::temp_directory_path() / ("twinpick_slurm_" + std::to_string(::getpid()));
    fs::remove_all(root_);
    fs::create_directories(root_);
    const RunResult start = RunShell(std::string(TWINPICK_SOURCE_DIR) + "/scripts/slurm_local start " + (root_ / "cluster").string());
    if (start.exit_code == 3 || start.exit_code == 4) {
      skip_reason_ = "Slurm cannot run on this machine (scripts/slurm_local exit " + std::to_string(start.exit_code) +
                     "): " + start.output;
      return;
    }
    ASSERT_EQ(start.exit_code, 0) << start.output;
    started_ = true;
    env_ = "SLURM_CONF=" + (root_ / "cluster" / "slurm.conf").string() + " PATH=$PATH:/usr/sbin ";
  }
  void TearDown() override {
    if (started_) RunShell(std::string(TWINPICK_SOURCE_DIR) + "/scripts/slurm_local stop " + (root_ / "cluster").string());
    if (!HasFailure()) fs::remove_all(root_);
  }
  RunResult Slurm(const std::string& command) { return RunShell(env_ + command); }
  // The job's state as scontrol reports it ("" once Slurm has forgotten it).
  std::string JobState(const std::string& id) {
    const RunResult r = Slurm("scontrol show job " + id);
    std::smatch m;
    return std::regex_search(r.output, m, std::regex("JobState=([A-Z_]+)")) ? m[1].str() : "";
  }

  fs::path root_;
  std::string env_;
  bool started_ = false;
  std::string skip_reason_;
};

TEST_F(SlurmSweepTest, ArrayWithARequeuedTaskMergesToTheSingleProcessRun) {
  if (!skip_reason_.empty()) GTEST_SKIP() << skip_reason_;
  const fs::path sweep = root_ / "sweep";

  // Submit: 4 array tasks of one core, and the merge after them.
  const RunResult submit = Slurm(std::string(TWINPICK_TWINPICK_EXE) + " submit --shards 4 --out " + sweep.string() +
                                 " --cpus-per-task 1 --mem 2G --time 00:20:00 -- eval " + kEvalFlags);
  ASSERT_EQ(submit.exit_code, 0) << submit.output;
  const nlohmann::json jobs = nlohmann::json::parse(testing::ReadText(sweep / "slurm" / "jobs.json"));
  const std::string array = jobs.at("array_job"), merge = jobs.at("merge_job");

  // Kill task 0 mid-run: once its checkpoint holds a trial (header + 1 line), requeue it.
  const fs::path checkpoint0 = sweep / "shard_0of4" / "checkpoint.jsonl";
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::minutes(8);
  while (CountLines(checkpoint0) < 2) {
    ASSERT_LT(std::chrono::steady_clock::now(), deadline) << "shard 0 wrote no trial; log:\n"
                                                          << testing::ReadText(sweep / "slurm" / "logs" / "shard_0.log");
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const int trials_before_kill = CountLines(checkpoint0) - 1;
  const RunResult requeue = Slurm("scontrol requeue " + array + "_0");
  ASSERT_EQ(requeue.exit_code, 0) << requeue.output;
  // Slurm holds a requeued job back a while (BeginTime); let it start at once.
  for (int i = 0; i < 50 && JobState(array + "_0") != "PENDING"; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(100));
  Slurm("scontrol update jobid=" + array + "_0 StartTime=now");

  // Wait for the merge job.
  std::string state;
  while ((state = JobState(merge)) != "COMPLETED") {
    ASSERT_TRUE(state == "PENDING" || state == "RUNNING" || state == "CONFIGURING")
        << "merge job " << merge << " is " << state << "; merge log:\n" << testing::ReadText(sweep / "slurm" / "logs" / "merge.log");
    ASSERT_LT(std::chrono::steady_clock::now(), deadline + std::chrono::minutes(4)) << "the sweep did not finish";
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }

  // Task 0 ran twice and its second run resumed the trials of the first.
  const std::string log0 = testing::ReadText(sweep / "slurm" / "logs" / "shard_0.log");
  EXPECT_NE(log0.find("restart 0"), std::string::npos) << log0;
  EXPECT_NE(log0.find("restart 1"), std::string::npos) << log0;
  std::smatch resumed;
  ASSERT_TRUE(std::regex_search(log0, resumed, std::regex("resuming, ([0-9]+) trial"))) << log0;
  EXPECT_GE(std::stoi(resumed[1].str()), trials_before_kill);

  // The same scenes in one process.
  const fs::path single = root_ / "single";
  const RunResult one = testing::RunTwinpick("eval " + kEvalFlags + " --out " + single.string());
  ASSERT_EQ(one.exit_code, 0) << one.output;

  // Merged = single: every trial's scene, target and outcome, and the summary counts.
  const nlohmann::json merged = nlohmann::json::parse(testing::ReadText(sweep / "merged" / "results.json"));
  const nlohmann::json alone = nlohmann::json::parse(testing::ReadText(single / "results.json"));
  ASSERT_EQ(merged.at("groups").size(), 1u);
  const nlohmann::json& group = merged.at("groups")[0];
  EXPECT_TRUE(group.at("complete").get<bool>());
  const auto& a = group.at("trials");
  const auto& b = alone.at("trials");
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    for (const char* key : {"scene_index", "trial", "target", "outcome", "objects_left"})
      EXPECT_EQ(a[i].at(key), b[i].at(key)) << "trial " << i << " field " << key;
  }
  for (const char* key : {"trials", "objects", "successes", "success_ratio", "clear_ratio"})
    EXPECT_EQ(group.at("summary").at(key), alone.at("summary").at(key)) << key;
  // Both record where they came from.
  EXPECT_EQ(group.at("provenance").at("git_commit"), alone.at("provenance").at("git_commit"));
  EXPECT_NE(testing::ReadText(sweep / "merged" / "results.md").find("SR 95 % interval"), std::string::npos);
}

// The scripts without a cluster: shard flags, requeue on failure, the merge's folders.
TEST(SlurmScripts, ArrayAndMergeScriptsNameEveryShard) {
  workflows::SlurmSweep s;
  s.command = "grasp-eval";
  s.args = {"--detector", "ff", "--scenes", "10", "--objects", "my objects.json"};
  s.shards = 3;
  s.out_dir = "/tmp/sweep";
  s.program = TWINPICK_TWINPICK_EXE;
  s.Validate();
  const std::string array = workflows::ArrayScript(s), merge = workflows::MergeScript(s);
  EXPECT_NE(array.find("#SBATCH --array=0-2"), std::string::npos) << array;
  EXPECT_NE(array.find("#SBATCH --requeue"), std::string::npos);
  EXPECT_NE(array.find("--shard \"$i/$n\" --out /tmp/sweep/shard_${i}of${n}"), std::string::npos) << array;
  EXPECT_NE(array.find("'my objects.json'"), std::string::npos) << array;
  EXPECT_NE(array.find("scontrol requeue"), std::string::npos);
  EXPECT_NE(merge.find("grasp-eval --merge /tmp/sweep/shard_0of3 /tmp/sweep/shard_1of3 /tmp/sweep/shard_2of3 --out /tmp/sweep/merged"),
            std::string::npos)
      << merge;
}

TEST(SlurmScripts, RejectsFlagsTheSweepSetsAndBadRanges) {
  workflows::SlurmSweep s;
  s.command = "eval";
  s.args = {"--planner", "oracle", "--out", "x"};
  s.out_dir = "/tmp/sweep";
  s.program = TWINPICK_TWINPICK_EXE;
  EXPECT_THROW(s.Validate(), InputError);
  s.args = {"--planner", "oracle"};
  s.shards = 0;
  EXPECT_THROW(s.Validate(), InputError);
  s.shards = 2;
  s.time_limit = "soon";
  EXPECT_THROW(s.Validate(), InputError);
  s.time_limit = "1-00:00:00";
  s.command = "train";
  EXPECT_THROW(s.Validate(), InputError);
  s.command = "eval";
  EXPECT_NO_THROW(s.Validate());
}

}  // namespace
}  // namespace twinpick
