// `twinpick demo`: the default scene end to end: scene -> diffusion plan (perception + trained
// networks + coupled Diff-IK) -> replay with physics
// -> judge -> video + log under recordings/<run-id>/.
#include <chrono>
#include <iomanip>
#include <iostream>

#include "app/commands.h"
#include "workflows/validation/replay_pipeline.h"
#include "workflows/evaluation/scene_planning.h"
#include "twin/data_paths.h"
#include "twin/object_catalog.h"

namespace twinpick::app {

// The embedded default: scenario 1 (pick and place in the middle of the reach), this seed.
inline constexpr int kDefaultScenario = 1;
inline constexpr std::uint64_t kDefaultSeed = 1;

void RegisterDemoCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("demo", "Default cell and scene end to end: scene -> plan -> physics -> verdict -> video + log");
  cmd->footer(
      "Run the default cell and scene end to end: generate the scene, plan the pick-and-place of the\n"
      "target (the object with the highest centroid) with the paper's planner (cam_pick depth -> TSDF\n"
      "-> trained SE(3) diffusion + detector -> coupled pick/place Diff-IK -> PRM; --planner oracle plans\n"
      "from the ground-truth shape instead),\n"
      "execute it in the twin with physics, judge it, and write video + log under recordings/<run-id>/.");
  struct Flags {
    std::string planner = "diffusion";
    int scenario = kDefaultScenario;
    std::uint64_t seed = kDefaultSeed;
    bool no_video = false;
    std::string recordings;
    VideoOptions video;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("--planner", flags->planner, "diffusion (the paper's planner), baseline (DFS over the FF detector's grasps), oracle (ground-truth grasps) or scripted")
      ->capture_default_str();
  cmd->add_option("--scenario", flags->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "scene seed")->capture_default_str();
  cmd->add_flag("--no-video", flags->no_video, "skip the video and keyframes (faster)");
  cmd->add_option("--fps", flags->video.fps, "video frame rate")->capture_default_str();
  cmd->add_option("--camera", flags->video.camera, "video camera")->capture_default_str();
  AddVideoLookFlags(cmd, &flags->video);
  cmd->add_option("--recordings", flags->recordings, "parent directory of the run directory (default: recordings/)");
  cmd->callback([flags, &exit_code]() {
    using Clock = std::chrono::steady_clock;
    const auto t0 = Clock::now();
    // Scene.
    std::cerr << "twinpick demo: scenario " << flags->scenario << ", seed " << flags->seed << ": generating the scene\n";
    const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
    const twin::Scene scene = twin::GenerateScene(flags->scenario, flags->seed, catalog, twin::MjcfDir());
    const double scene_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::cerr << "twinpick demo: " << scene.objects.size() << " object(s); target obj_" << scene.target_object << " ("
              << scene.objects[scene.target_object].descriptor.name << ")\n";

    // Plan from the ground-truth state.
    ScenePlan plan = PlanScene(flags->planner, scene);
    if (!plan.ok) {
      std::cout << "VERDICT: FAILED - no plan (" << plan.failure << "): " << plan.message << "\n";
      exit_code = kExitTaskFailed;
      return;
    }
    std::cerr << "twinpick demo: " << flags->planner << " plan: " << plan.message << "\n";

    // Replay and record.
    ReplayRequest request;
    request.scene = scene;
    request.plan = plan.plan;
    request.plan.meta.timings_s["scene_generation"] = scene_s;
    request.video = flags->video;
    request.video.enabled = !flags->no_video;
    request.recordings_dir = flags->recordings.empty() ? DefaultRecordingsDir() : flags->recordings;
    request.label = "demo";
    const ReplayOutcome outcome = ReplayAndRecord(request, std::cerr);
    PrintVerdict(outcome, std::cout);
    const double total_s = std::chrono::duration<double>(Clock::now() - t0).count();
    std::cout << std::fixed << std::setprecision(2) << "  wall time " << total_s << " s: scene " << scene_s
              << ", physics " << outcome.wall_s.at("physics") << ", render " << outcome.wall_s.at("render")
              << ", encode " << outcome.wall_s.at("encode") << ", write " << outcome.wall_s.at("write")
              << " (simulated " << outcome.wall_s.at("sim_time") << " s)\n";
    exit_code = outcome.log.verdict.success ? kExitOk : kExitTaskFailed;
  });
}

}  // namespace twinpick::app
