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

TEST(EvalCommand, ClassifiesWritesTablesAndResumes) {
  const fs::path dir = TempDir("eval");
  const std::string args = "eval --planner scripted --scenario 1 --scenes 2 --seed 1 --out " + (dir / "e").string();
  const CliRun first = Twinpick(args);
  ASSERT_EQ(first.exit_code, 0) << first.output;
  EXPECT_TRUE(fs::exists(dir / "e" / "results.md"));
  std::ifstream in(dir / "e" / "results.json");
  const nlohmann::json results = nlohmann::json::parse(in);
  ASSERT_EQ(results["trials"].size(), 2u);
  // Seed 1 of scenario 1 is the demo scene, which the scripted planner places; every outcome
  // is one of the documented classes.
  EXPECT_EQ(results["trials"][0]["outcome"], "success");
  const std::set<std::string> classes = {"success", "no grasp", "IK", "trajectory", "PRM", "drop", "tipped",
                                         "not on rack", "off target", "not released", "robot contact", "other"};
  for (const auto& t : results["trials"]) EXPECT_TRUE(classes.count(t["outcome"].get<std::string>())) << t;
  std::ifstream md(dir / "e" / "results.md");
  std::stringstream text;
  text << md.rdbuf();
  EXPECT_NE(text.str().find("Success rate"), std::string::npos);
  // A second run of the same command resumes from the checkpoint instead of re-running.
  const CliRun again = Twinpick(args);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming, 2 trial(s)"), std::string::npos) << again.output;
  // Another configuration in the same folder is refused.
  const CliRun other = Twinpick("eval --planner scripted --scenario 2 --scenes 2 --seed 1 --out " + (dir / "e").string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twinpick
