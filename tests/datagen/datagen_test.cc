// `twinpick datagen` end to end (the real program, real physics and EGL rendering): a 2-scene
// run writes 2 sample files that read back, a re-run resumes without recomputing, --shard
// splits the indices, the result is deterministic, bad flags exit 2 naming the flag.
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "../app/run_twinpick.h"
#include "workflows/datagen/datagen.h"
#include "planner/grasp/grasp_dataset.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;
using twinpick::testing::RunTwinpick;

constexpr int kSeed = 500;

// One folder for the whole sequence (ctest runs each test in its own process).
std::string TestDir() { return (fs::temp_directory_path() / ("twinpick_datagen_" + std::to_string(::getpid()))).string(); }

nlohmann::json Card(const std::string& dir) {
  std::ifstream in(fs::path(dir) / "card.json");
  nlohmann::json j;
  in >> j;
  return j;
}

TEST(Datagen, WritesResumesShardsAndIsDeterministic) {
  const std::string dir = TestDir();
  fs::remove_all(dir);
  const std::string base = "datagen --out " + dir + " --seed " + std::to_string(kSeed) + " --candidates 2";

  // A 2-scene run writes 2 files that read back.
  const auto first = RunTwinpick(base + " --scenes 2");
  ASSERT_EQ(first.exit_code, 0) << first.output;
  const std::vector<std::string> files = planner::grasp::ListGraspSamples(dir);
  ASSERT_EQ(files.size(), 2u) << first.output;
  for (int i = 0; i < 2; ++i) {
    const planner::grasp::GraspSample s = planner::grasp::ReadGraspSample(files[i]);
    EXPECT_EQ(s.seed, static_cast<std::uint64_t>(kSeed + i));
    EXPECT_EQ(s.scenario, 1 + i);  // layouts 1 and 2 alternate
    EXPECT_EQ(s.scene.side, 40);
    EXPECT_EQ(s.target.side, 40);
    EXPECT_EQ(s.scene.origin_W_m, s.target.origin_W_m);
    EXPECT_FALSE(s.target_name.empty());
    EXPECT_FALSE(s.grasps.empty());
    EXPECT_FALSE(s.negative_points_W_m.empty());
    // The full-scene volume holds free space (+1) and space behind surfaces (< 0).
    int free = 0, behind = 0;
    for (float v : s.scene.values) {
      free += v >= 0.999f;
      behind += v < 0.0f;
    }
    EXPECT_GT(free, 1000);
    EXPECT_GT(behind, 100);
  }
  EXPECT_FALSE(fs::is_empty(fs::path(dir) / "objects"));  // the object label cache
  EXPECT_EQ(Card(dir)["scenes"], 2);
  EXPECT_EQ(Card(dir)["last_run"]["written"], 2);
  EXPECT_TRUE(fs::exists(fs::path(dir) / "card.md"));
  EXPECT_NE(first.output.find("ETA"), std::string::npos) << "progress line with rate and ETA";

  // A re-run resumes: nothing recomputed, the card rewritten.
  const std::string path0 = SceneSamplePath(dir, kSeed);
  const auto mtime = fs::last_write_time(path0);
  const auto again = RunTwinpick(base + " --scenes 2");
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("2 already there, 0 to generate"), std::string::npos) << again.output;
  EXPECT_EQ(fs::last_write_time(path0), mtime);
  EXPECT_EQ(Card(dir)["last_run"]["skipped"], 2);
  EXPECT_EQ(Card(dir)["last_run"]["written"], 0);

  // --shard 1/2 of indices 0..3 takes 1 (there already) and 3 (new); 2 belongs to shard 0.
  const auto shard = RunTwinpick(base + " --scenes 4 --shard 1/2");
  ASSERT_EQ(shard.exit_code, 0) << shard.output;
  EXPECT_NE(shard.output.find("1 already there, 1 to generate"), std::string::npos) << shard.output;
  EXPECT_TRUE(fs::exists(SceneSamplePath(dir, kSeed + 3)));
  EXPECT_FALSE(fs::exists(SceneSamplePath(dir, kSeed + 2)));
  EXPECT_EQ(Card(dir)["scenes"], 3);

  // Deterministic: scene index 1 generated again in-process equals its file.
  DatagenOptions o;
  o.out_dir = dir;  // the object labels come from the run's cache
  o.num_scenes = 2;
  o.seed = kSeed;
  o.candidates_per_object = 2;
  const planner::grasp::GraspSample redo = GenerateGraspSample(o, 1);
  const planner::grasp::GraspSample file = planner::grasp::ReadGraspSample(SceneSamplePath(dir, kSeed + 1));
  EXPECT_EQ(redo.target_name, file.target_name);
  EXPECT_EQ(redo.scene.values, file.scene.values);
  EXPECT_EQ(redo.target.values, file.target.values);
  ASSERT_EQ(redo.grasps.size(), file.grasps.size());
  for (size_t i = 0; i < redo.grasps.size(); ++i) {
    EXPECT_LT((redo.grasps[i].X_WH.matrix() - file.grasps[i].X_WH.matrix()).norm(), 1e-9);
    EXPECT_EQ(redo.grasps[i].grs_N, file.grasps[i].grs_N);
    EXPECT_EQ(redo.grasps[i].valid, file.grasps[i].valid);
  }
  EXPECT_EQ(redo.negative_points_W_m, file.negative_points_W_m);

  // With the camera's noise (issue 10): other volumes, the same scene and target, deterministic;
  // a folder made without noise refuses a noisy run.
  o.depth_noise = "kinect";
  const planner::grasp::GraspSample noisy = GenerateGraspSample(o, 1);
  EXPECT_EQ(noisy.target_name, file.target_name);
  EXPECT_NE(noisy.scene.values, file.scene.values);
  EXPECT_EQ(GenerateGraspSample(o, 1).scene.values, noisy.scene.values);
  const auto mixed = RunTwinpick(base + " --scenes 2 --depth-noise kinect");
  EXPECT_EQ(mixed.exit_code, 2) << mixed.output;
  EXPECT_NE(mixed.output.find("--depth-noise"), std::string::npos) << mixed.output;
  EXPECT_EQ(Card(dir)["depth_noise"], "none");
  fs::remove_all(dir);
}

TEST(DatagenFlags, BadFlagsExitTwoNamingTheFlag) {
  const std::string out = (fs::temp_directory_path() / "twinpick_datagen_flags").string();
  struct Case {
    std::string args, flag;
  };
  for (const Case& c : {Case{"--scenes 2 --shard 2/2", "--shard"}, Case{"--scenes 2 --shard x", "--shard"},
                        Case{"--scenes 0", "--scenes"}, Case{"--scenes 2 --object-set foo", "--object-set"},
                        Case{"--scenes 2 --candidates 0", "--candidates"}}) {
    const auto r = RunTwinpick("datagen --out " + out + " " + c.args);
    EXPECT_EQ(r.exit_code, 2) << c.args << "\n" << r.output;
    EXPECT_NE(r.output.find(c.flag), std::string::npos) << c.args << "\n" << r.output;
  }
  const auto r = RunTwinpick("datagen --scenes 2");
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("--out"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out)) << "nothing written for bad flags";
}

}  // namespace
}  // namespace twinpick::workflows
