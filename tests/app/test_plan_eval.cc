// `twinpick plan` and `twinpick eval`: plan files replay; the evaluation classifies, writes
// its tables and resumes from its checkpoint.
#include <gtest/gtest.h>

#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "tests/app/run_twinpick.h"
#include "twin/trajectory_log_io.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;

using CliRun = testing::RunResult;
inline CliRun Twinpick(const std::string& args) { return testing::RunTwinpick(args); }

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("twinpick_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

TEST(PlanCommand, WritesAPlanThatReplays) {
  const fs::path dir = TempDir("plan");
  const CliRun plan = Twinpick("plan --planner scripted --scenario 1 --seed 1 --out " + (dir / "plan.json").string());
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  const twin::TrajectoryLog log = twin::ReadLogJson((dir / "plan.json").string());
  EXPECT_EQ(log.meta.planner, "scripted");
  EXPECT_FALSE(log.meta.model_hash.empty());
  EXPECT_GT(log.planned.size(), 100u);
  EXPECT_FALSE(log.verdict.evaluated);
  const CliRun replay = Twinpick("replay " + (dir / "plan.json").string() + " --recordings " + dir.string());
  EXPECT_EQ(replay.exit_code, 0) << replay.output;
  EXPECT_NE(replay.output.find("VERDICT: SUCCESS"), std::string::npos) << replay.output;
  EXPECT_EQ(replay.output.find("MuJoCo's implicit integrator"), std::string::npos) << replay.output;
  // The same plan with MuJoCo's own implicit step (the check of the twin's implicit-fast step).
  const CliRun mujoco = Twinpick("replay " + (dir / "plan.json").string() + " --mujoco-implicit --recordings " + dir.string());
  EXPECT_EQ(mujoco.exit_code, 0) << mujoco.output;
  EXPECT_NE(mujoco.output.find("VERDICT: SUCCESS"), std::string::npos) << mujoco.output;
  EXPECT_NE(mujoco.output.find("MuJoCo's implicit integrator"), std::string::npos) << mujoco.output;
  EXPECT_EQ(mujoco.output.find("box-mesh contacts"), std::string::npos) << mujoco.output;
  // And with MuJoCo's own box-mesh contacts with the table (the check of the top-face contacts).
  const CliRun mpr = Twinpick("replay " + (dir / "plan.json").string() + " --mujoco-contacts --recordings " + dir.string());
  EXPECT_EQ(mpr.exit_code, 0) << mpr.output;
  EXPECT_NE(mpr.output.find("VERDICT: SUCCESS"), std::string::npos) << mpr.output;
  EXPECT_NE(mpr.output.find("MuJoCo's box-mesh contacts with the table"), std::string::npos) << mpr.output;
  fs::remove_all(dir);
}

TEST(PlanCommand, UnknownPlannerIsBadInput) {
  const fs::path dir = TempDir("plan_bad");
  const CliRun r = Twinpick("plan --planner magic --out " + (dir / "p.json").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--planner"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "p.json"));
  fs::remove_all(dir);
}

nlohmann::json ReadJson(const fs::path& path) {
  std::ifstream in(path);
  return nlohmann::json::parse(in);
}

std::string ReadText(const fs::path& path) {
  std::ifstream in(path);
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// What must agree between two runs of one evaluation (everything but wall times).
nlohmann::json Outcomes(const nlohmann::json& results) {
  nlohmann::json s = results["summary"];
  for (const char* k : {"time_mean_s", "time_median_s", "time_p95_s", "trajectory_ik_mean_s"}) s.erase(k);
  nlohmann::json trials = nlohmann::json::array();
  for (const auto& t : results["trials"])
    trials.push_back({t["scene_index"], t["trial"], t["target"], t["outcome"], t["objects_left"]});
  return {{"summary", s}, {"trials", trials}};
}

// Two scenes of two objects each (scenario 1, oracle): the protocol runs, the shards merge to
// the unsplit table, an interrupted run resumes, another configuration in the folder is refused.
TEST(EvalCommand, ClutterProtocolShardsMergeAndResume) {
  const fs::path dir = TempDir("eval");
  const std::string base = "eval --planner oracle --scenario 1 --scenes 2 --seed 3 --min-objects 2 --max-objects 2";
  const CliRun whole = Twinpick(base + " --out " + (dir / "whole").string());
  ASSERT_EQ(whole.exit_code, 0) << whole.output;
  EXPECT_NE(whole.output.find("scene 2/2"), std::string::npos) << whole.output;
  EXPECT_NE(whole.output.find("running SR"), std::string::npos) << whole.output;
  for (const char* f : {"results.md", "results.json", "time_histogram.png", "checkpoint.jsonl"})
    EXPECT_TRUE(fs::exists(dir / "whole" / f)) << f;
  const nlohmann::json results = ReadJson(dir / "whole" / "results.json");
  EXPECT_EQ(results["summary"]["scenes"], 2);
  EXPECT_EQ(results["summary"]["objects"], 4);
  const int trials = results["summary"]["trials"].get<int>();
  EXPECT_GE(trials, 2);
  const std::set<std::string> classes = {"success", "no candidate", "invalid grasp", "IK", "trajectory", "PRM",
                                         "drop", "tipped", "not on rack", "off target", "not released",
                                         "robot contact", "other"};
  for (const auto& t : results["trials"]) EXPECT_TRUE(classes.count(t["outcome"].get<std::string>())) << t;
  EXPECT_NE(ReadText(dir / "whole" / "results.md").find("| SR % | SR 95 % interval | CR % | CR 95 % interval |"), std::string::npos);

  // Two shards; the second is interrupted after its first trial, mid-write of the next, and the
  // same command resumes it (mid-scene, from the checkpointed state).
  for (const char* shard : {"0/2", "1/2"}) {
    const CliRun r = Twinpick(base + " --shard " + shard + " --out " + (dir / ("shard" + std::string(1, shard[0]))).string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
  }
  const nlohmann::json shard1 = ReadJson(dir / "shard1" / "results.json");
  {
    std::ifstream in(dir / "shard1" / "checkpoint.jsonl");
    std::string header, first, second;
    std::getline(in, header);
    std::getline(in, first);
    std::getline(in, second);
    in.close();
    std::ofstream(dir / "shard1" / "checkpoint.jsonl") << header << "\n" << first << "\n" << second.substr(0, 40);
    fs::remove(dir / "shard1" / "results.json");
  }
  const CliRun resumed = Twinpick(base + " --shard 1/2 --out " + (dir / "shard1").string());
  ASSERT_EQ(resumed.exit_code, 0) << resumed.output;
  EXPECT_NE(resumed.output.find("resuming, 1 trial(s)"), std::string::npos) << resumed.output;
  EXPECT_EQ(Outcomes(ReadJson(dir / "shard1" / "results.json")), Outcomes(shard1));

  // The shards, merged, give the unsplit table.
  const CliRun merged = Twinpick("eval --merge " + (dir / "shard0").string() + " " + (dir / "shard1").string() +
                                 " --out " + (dir / "merged").string());
  ASSERT_EQ(merged.exit_code, 0) << merged.output;
  const nlohmann::json m = ReadJson(dir / "merged" / "results.json");
  ASSERT_EQ(m["groups"].size(), 1u);
  EXPECT_TRUE(m["groups"][0]["complete"].get<bool>());
  EXPECT_EQ(Outcomes(m["groups"][0]), Outcomes(results));
  EXPECT_TRUE(fs::exists(dir / "merged" / "time_histogram.png"));
  // One shard alone is reported incomplete; the same shard twice is refused.
  const CliRun half = Twinpick("eval --merge " + (dir / "shard0").string() + " --out " + (dir / "half").string());
  EXPECT_EQ(half.exit_code, 0) << half.output;
  EXPECT_NE(half.output.find("INCOMPLETE"), std::string::npos) << half.output;
  const CliRun twice = Twinpick("eval --merge " + (dir / "shard0").string() + " " + (dir / "shard0").string() +
                                " --out " + (dir / "twice").string());
  EXPECT_EQ(twice.exit_code, 2) << twice.output;

  // Another configuration in the same folder is refused, naming the field.
  const CliRun other = Twinpick("eval --planner oracle --scenario 2 --scenes 2 --seed 3 --min-objects 2 --max-objects 2 --out " +
                                (dir / "whole").string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("'scenario'"), std::string::npos) << other.output;
  fs::remove_all(dir);
}

TEST(EvalCommand, ATrialIsTheSameWhateverSeedAndShardRanIt) {
  // Scene k of `--seed S` is the scene of seed S + k: its trials (the diffusion planner's draws and
  // the camera's noise included) come out the same when it runs alone with --seed S + k.
  const fs::path dir = TempDir("eval_trial_seeds");
  const std::string common = "eval --planner diffusion --scenario 1 --min-objects 1 --max-objects 1 --threads 1";
  const CliRun batch = Twinpick(common + " --scenes 2 --seed 40 --shard 1/2 --out " + (dir / "batch").string());
  ASSERT_EQ(batch.exit_code, 0) << batch.output;
  const CliRun alone = Twinpick(common + " --scenes 1 --seed 41 --out " + (dir / "alone").string());
  ASSERT_EQ(alone.exit_code, 0) << alone.output;
  const nlohmann::json a = ReadJson(dir / "batch" / "results.json")["trials"];
  const nlohmann::json b = ReadJson(dir / "alone" / "results.json")["trials"];
  ASSERT_EQ(a.size(), b.size());
  ASSERT_FALSE(a.empty());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i]["scene_seed"], 41);
    EXPECT_EQ(a[i]["scene_seed"], b[i]["scene_seed"]);
    EXPECT_EQ(a[i]["outcome"], b[i]["outcome"]);
    EXPECT_EQ(a[i]["message"], b[i]["message"]);
    // The same plan: the same motion length to the last digit.
    EXPECT_EQ(a[i]["motion_s"].get<double>(), b[i]["motion_s"].get<double>());
  }
  fs::remove_all(dir);
}

TEST(EvalCommand, BadFlagsExitTwoNamingTheFlag) {
  const fs::path dir = TempDir("eval_bad");
  const std::string out = " --out " + (dir / "e").string();
  // (Every flag's range is checked in-process by EvaluationConfig's tests; these are the CLI's exit codes.)
  const std::pair<std::string, std::string> cases[] = {
      {"--scenario 4", "--scenario"}, {"--shard 2/2", "--shard"}, {"--no-grs-sort", "--no-grs-sort"}};
  for (const auto& [flags, named] : cases) {
    const CliRun r = Twinpick("eval --planner oracle " + flags + out);
    EXPECT_EQ(r.exit_code, 2) << flags << "\n" << r.output;
    EXPECT_NE(r.output.find(named), std::string::npos) << flags << "\n" << r.output;
  }
  EXPECT_FALSE(fs::exists(dir / "e" / "checkpoint.jsonl"));
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twinpick
