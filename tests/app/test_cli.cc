// The twinpick CLI end to end: the demo succeeds and records; bad input gets a clear message,
// exit code 2 and no output; a plan for another scene is refused.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "planner/scripted/scripted_pick_place.h"
#include "tests/app/run_twinpick.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/object_catalog.h"
#include "twin/scene.h"
#include "twin/trajectory_log_io.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;

using testing::RunResult;
using testing::RunTwinpick;

bool DirIsEmpty(const fs::path& p) { return !fs::exists(p) || fs::is_empty(p); }

class CliTest : public ::testing::Test {
 protected:
  // One settled scene and a valid hold plan for it, shared by the tests.
  static void SetUpTestSuite() {
    dir_ = fs::temp_directory_path() / ("twinpick_cli_" + std::to_string(::getpid()));
    fs::create_directories(dir_);
    const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
    scene_ = twin::GenerateScene(1, 3, catalog, twin::MjcfDir());
    twin::SaveSceneJson(scene_, (dir_ / "scene.json").string());
    auto m = twin::LoadSceneModel(scene_, twin::MjcfDir());
    good_.meta.model_hash = twin::ModelHash(*m);
    good_.meta.planner = "test";
    good_.meta.target_object = scene_.target_object;
    for (int i = 0; i < 3; ++i) {
      twinpick::TrajectoryPoint p;
      p.t_s = 0.5 * i;
      p.q_rad = planner::ReadyConfiguration();
      p.q_rad[0] += 0.1 * i;
      good_.planned.push_back(p);
    }
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }

  void SetUp() override {
    recordings_ = dir_ / ("rec_" + std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::create_directories(recordings_);
  }

  // Write a plan (as JSON text) and replay it; return the result.
  RunResult ReplayJson(const std::string& json_text, const std::string& env = "") {
    const fs::path plan = dir_ / "plan.json";
    std::ofstream(plan) << json_text;
    return RunTwinpick("replay " + plan.string() + " --scene " + (dir_ / "scene.json").string() + " --recordings " +
                           recordings_.string(), env);
  }
  RunResult ReplayPlan(const twin::TrajectoryLog& log) { return ReplayJson(twin::LogToJson(log).dump()); }

  static fs::path dir_;
  static twin::Scene scene_;
  static twin::TrajectoryLog good_;
  fs::path recordings_;
};
fs::path CliTest::dir_;
twin::Scene CliTest::scene_;
twin::TrajectoryLog CliTest::good_;

TEST_F(CliTest, VersionAndHelp) {
  EXPECT_EQ(RunTwinpick("--version").exit_code, 0);
  const RunResult help = RunTwinpick("--help");
  EXPECT_EQ(help.exit_code, 0);
  EXPECT_NE(help.output.find("demo"), std::string::npos);
  EXPECT_NE(help.output.find("replay"), std::string::npos);
  EXPECT_EQ(RunTwinpick("no-such-command").exit_code, 2);
}

// The shared libraries a run opened (the dynamic loader's own record, LD_DEBUG=files).
bool Opened(const RunResult& r, const std::string& library) {
  return r.output.find("file=" + library) != std::string::npos ||
         r.output.find("/" + library) != std::string::npos;
}

TEST_F(CliTest, StartUpOpensLibTorchAndTheVideoLibrariesOnlyWhenNeeded) {
  // --version and validate open neither module (issue 13); a diffusion plan opens LibTorch.
  const RunResult version = RunTwinpick("--version", "LD_DEBUG=files");
  ASSERT_EQ(version.exit_code, 0) << version.output.substr(0, 2000);
  EXPECT_TRUE(Opened(version, "libmujoco")) << "LD_DEBUG output not seen";
  for (const std::string lib : {"libtorch_cpu", "libopencv_videoio", "libopencv_imgcodecs", "libtwinpick_torch"})
    EXPECT_FALSE(Opened(version, lib)) << "--version opened " << lib;
  const fs::path plan = dir_ / "startup_plan.json";
  twin::WriteLogJson(good_, plan.string());
  const RunResult validate =
      RunTwinpick("validate " + plan.string() + " --scene " + (dir_ / "scene.json").string(), "LD_DEBUG=files");
  EXPECT_NE(validate.exit_code, 2) << validate.output.substr(validate.output.size() > 3000 ? validate.output.size() - 3000 : 0);
  for (const std::string lib : {"libtorch_cpu", "libopencv_videoio", "libopencv_imgcodecs"})
    EXPECT_FALSE(Opened(validate, lib)) << "validate opened " << lib;
  const std::string frames = twin::AssetsDir() + "/bench_requests/s1_seed701";
  const RunResult diffusion = RunTwinpick("plan --planner diffusion --scenario 1 --frames " + frames + " --threads 1 --out " +
                                              (dir_ / "startup_diffusion.json").string(), "LD_DEBUG=files");
  EXPECT_EQ(diffusion.exit_code, 0);
  EXPECT_TRUE(Opened(diffusion, "libtwinpick_torch")) << "a diffusion plan must open the LibTorch module";
}

TEST_F(CliTest, PlanIsTheSameWhateverTheThreadCount) {
  // The same frames planned with 1 and 2 candidate threads give the same trajectory; a bad
  // count is bad input.
  const std::string frames = twin::AssetsDir() + "/bench_requests/s3_seed702";
  std::vector<twin::TrajectoryLog> plans;
  for (const int threads : {1, 2}) {
    const fs::path out = dir_ / ("threads_" + std::to_string(threads) + ".json");
    const RunResult r = RunTwinpick("plan --planner diffusion --scenario 3 --frames " + frames + " --threads " +
                                    std::to_string(threads) + " --out " + out.string());
    ASSERT_EQ(r.exit_code, 0) << r.output;
    plans.push_back(twin::ReadLogJson(out.string()));
  }
  ASSERT_EQ(plans[0].planned.size(), plans[1].planned.size());
  for (size_t i = 0; i < plans[0].planned.size(); ++i) {
    EXPECT_EQ(plans[0].planned[i].q_rad, plans[1].planned[i].q_rad) << "knot " << i;
    EXPECT_EQ(plans[0].planned[i].t_s, plans[1].planned[i].t_s) << "knot " << i;
  }
  const RunResult bad = RunTwinpick("plan --planner diffusion --scenario 3 --frames " + frames + " --threads -1 --out " +
                                    (dir_ / "threads_bad.json").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("threads"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(dir_ / "threads_bad.json"));
}

TEST_F(CliTest, GoodPlanReplaysAndRecords) {
  const RunResult r = ReplayPlan(good_);
  // A hold plan does not place the object: the task fails (1), but the run is recorded.
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("VERDICT: FAILED"), std::string::npos) << r.output;
  int runs = 0;
  for (const auto& e : fs::directory_iterator(recordings_)) {
    ++runs;
    EXPECT_TRUE(fs::exists(e.path() / "log.json"));
    EXPECT_TRUE(fs::exists(e.path() / "executed.csv"));
    const twin::TrajectoryLog back = twin::ReadLogJson((e.path() / "log.json").string());
    EXPECT_EQ(back.planned.size(), good_.planned.size());
    EXPECT_FALSE(back.executed.empty());
    EXPECT_TRUE(back.verdict.evaluated);
  }
  EXPECT_EQ(runs, 1);
}

TEST_F(CliTest, AGivenSceneWithAnObjectInTheAirIsRefusedBeforePlanning) {
  // The scene's target 10 cm above where it rests: settling with physics moves it, exit 2, no plan.
  twin::Scene floating = scene_;
  floating.objects[static_cast<size_t>(floating.target_object)].p_WO_m.z() += 0.10;
  const fs::path scene = dir_ / "floating_scene.json";
  twin::SaveSceneJson(floating, scene.string());
  const fs::path out = dir_ / "floating_plan.json";
  const RunResult r = RunTwinpick("plan --planner oracle --scene " + scene.string() + " --out " + out.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("floating_scene.json"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("objects[" + std::to_string(floating.target_object) + "]"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("cannot stand as given"), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(out));
}

TEST_F(CliTest, WrongJointCountIsBadInput) {
  nlohmann::json j = twin::LogToJson(good_);
  j["planned"][1]["q_rad"].erase(6);
  const RunResult r = ReplayJson(j.dump());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("planned[1].q_rad"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, NanIsBadInput) {
  std::string text = twin::LogToJson(good_).dump();
  nlohmann::json j = nlohmann::json::parse(text);
  j["planned"][2]["q_rad"][3] = "NaN";
  const RunResult r = ReplayJson(j.dump());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("planned[2].q_rad"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, NonIncreasingTimeIsBadInput) {
  twin::TrajectoryLog bad = good_;
  bad.planned[2].t_s = bad.planned[1].t_s;
  const RunResult r = ReplayPlan(bad);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("planned[2].t_s"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, OutOfLimitPositionIsBadInput) {
  twin::TrajectoryLog bad = good_;
  bad.planned[1].q_rad[3] = 0.5;  // joint 4 allows [-3.0718, -0.0698] rad
  const RunResult r = ReplayPlan(bad);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("planned[1].q_rad[3]"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, UnknownSchemaVersionIsBadInput) {
  nlohmann::json j = twin::LogToJson(good_);
  j["version"] = 99;
  const RunResult r = ReplayJson(j.dump());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("version"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, PlanForAnotherSceneIsRefused) {
  twin::TrajectoryLog other = good_;
  other.meta.model_hash = "0123456789abcdef";
  const RunResult r = ReplayPlan(other);
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("meta.model_hash"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, MissingMeshIsBadInput) {
  std::ifstream in(dir_ / "scene.json");
  nlohmann::json scene = nlohmann::json::parse(in);
  scene["objects"][0]["mesh"] = "/nonexistent/mesh.obj";
  const fs::path broken = dir_ / "scene_missing_mesh.json";
  std::ofstream(broken) << scene.dump();
  const fs::path plan = dir_ / "plan_mm.json";
  std::ofstream(plan) << twin::LogToJson(good_).dump();
  const RunResult r = RunTwinpick("replay " + plan.string() + " --scene " + broken.string() + " --recordings " + recordings_.string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find("mesh"), std::string::npos) << r.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, MissingNetworkWeightsAreBadInputNamingTheFile) {
  // A data directory with the cell and the objects but no assets/models/: the perception planners
  // must refuse with the missing file's path instead of planning with untrained networks.
  const fs::path data = dir_ / "data_no_models";
  fs::create_directories(data / "assets");
  fs::create_directory_symlink(twin::MjcfDir(), data / "mjcf");
  fs::create_directory_symlink(fs::path(twin::AssetsDir()) / "objects", data / "assets" / "objects");
  for (const char* planner : {"diffusion", "baseline"}) {
    const fs::path out = dir_ / (std::string("plan_") + planner + ".json");
    const RunResult r = RunTwinpick(std::string("plan --planner ") + planner + " --scenario 1 --seed 1 --out " + out.string(),
                                    "TWINPICK_DATA_DIR=" + data.string());
    EXPECT_EQ(r.exit_code, 2) << r.output;
    EXPECT_NE(r.output.find("grasp_networks.pt"), std::string::npos) << r.output;
    EXPECT_FALSE(fs::exists(out));
  }
}

TEST_F(CliTest, MalformedMjcfIsBadInput) {
  // A copy of the data directory whose cell.xml is broken.
  const fs::path data = dir_ / "data_broken";
  fs::create_directories(data);
  fs::copy(twin::MjcfDir(), data / "mjcf", fs::copy_options::recursive);
  fs::create_directory_symlink(twin::AssetsDir(), data / "assets");
  std::ofstream(data / "mjcf" / "cell.xml", std::ios::app) << "<unclosed";
  const RunResult r = ReplayPlan(good_);  // sanity: the good data dir still works
  EXPECT_EQ(r.exit_code, 1) << r.output;
  fs::remove_all(recordings_);
  fs::create_directories(recordings_);
  const RunResult bad = ReplayJson(twin::LogToJson(good_).dump(), "TWINPICK_DATA_DIR=" + data.string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("malformed MJCF"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("cell.xml"), std::string::npos) << bad.output;
  EXPECT_TRUE(DirIsEmpty(recordings_));
}

TEST_F(CliTest, DemoSucceedsAndWritesVideoAndLog) {
  const RunResult r = RunTwinpick("demo --recordings " + recordings_.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  EXPECT_NE(r.output.find("VERDICT: SUCCESS"), std::string::npos) << r.output;
  int runs = 0;
  for (const auto& e : fs::directory_iterator(recordings_)) {
    ++runs;
    EXPECT_TRUE(fs::exists(e.path() / "log.json"));
    EXPECT_TRUE(fs::exists(e.path() / "video.mp4"));
    EXPECT_GT(fs::file_size(e.path() / "video.mp4"), 10000u);
    EXPECT_TRUE(fs::exists(e.path() / "keyframes" / "1_grasp.png"));
    const twin::TrajectoryLog back = twin::ReadLogJson((e.path() / "log.json").string());
    EXPECT_TRUE(back.verdict.success) << back.verdict.reason;
    EXPECT_EQ(back.meta.planner, "diffusion");
  }
  EXPECT_EQ(runs, 1);
}

TEST_F(CliTest, SceneCommandWritesImagesAndRejectsBadScenario) {
  const fs::path out = dir_ / "scene_out";
  const RunResult r = RunTwinpick("scene --scenario 2 --seed 5 --out " + out.string());
  EXPECT_EQ(r.exit_code, 0) << r.output;
  for (const char* f : {"scene.json", "cam_pick_rgb.png", "cam_pick_depth_m.tiff", "cam_pick_mask.png", "cam_pick_camera.json"})
    EXPECT_TRUE(fs::exists(out / f)) << f;
  const fs::path out_bad = dir_ / "scene_bad";
  const RunResult bad = RunTwinpick("scene --scenario 7 --seed 5 --out " + out_bad.string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("--scenario"), std::string::npos) << bad.output;
  EXPECT_FALSE(fs::exists(out_bad));
}

TEST_F(CliTest, SceneFromAFolderOfOwnMeshes) {
  // Two user meshes with their masses: the scene is made of them; one without a descriptor is refused.
  const fs::path objects = dir_ / "own_objects";
  fs::create_directories(objects);
  const auto write = [](const fs::path& p, const std::string& text) { std::ofstream(p) << text; };
  const std::string cube = "v -0.025 -0.025 0\nv 0.025 -0.025 0\nv 0.025 0.025 0\nv -0.025 0.025 0\n"
                           "v -0.025 -0.025 0.09\nv 0.025 -0.025 0.09\nv 0.025 0.025 0.09\nv -0.025 0.025 0.09\n"
                           "f 1 3 2\nf 1 4 3\nf 5 6 7\nf 5 7 8\nf 1 2 6\nf 1 6 5\nf 2 3 7\nf 2 7 6\n"
                           "f 3 4 8\nf 3 8 7\nf 4 1 5\nf 4 5 8\n";
  write(objects / "block_a.obj", cube);
  write(objects / "block_a.json", R"({"mass_kg": 0.25})");
  write(objects / "block_b.obj", cube);
  write(objects / "block_b.json", R"({"mass_kg": 0.4, "friction": 0.6})");
  const fs::path out = dir_ / "own_scene";
  const RunResult r = RunTwinpick("scene --scenario 1 --seed 2 --min-objects 2 --max-objects 2 --objects " +
                                  objects.string() + " --out " + out.string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(out / "scene.json");
  const std::string scene((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  EXPECT_NE(scene.find("block_a"), std::string::npos);
  EXPECT_NE(scene.find("block_b"), std::string::npos);
  write(objects / "block_c.obj", cube);
  const RunResult bad = RunTwinpick("scene --scenario 1 --seed 2 --objects " + objects.string() + " --out " +
                                    (dir_ / "own_bad").string());
  EXPECT_EQ(bad.exit_code, 2) << bad.output;
  EXPECT_NE(bad.output.find("block_c.json"), std::string::npos) << bad.output;
  EXPECT_NE(bad.output.find("mass_kg"), std::string::npos) << bad.output;
}

}  // namespace
}  // namespace twinpick
