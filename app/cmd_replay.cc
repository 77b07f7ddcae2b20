// `twinpick replay PLAN.json`: execute a plan in the twin, record it, print the verdict.
#include <iostream>

#include "app/commands.h"
#include "workflows/validation/replay_pipeline.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::app {

void RegisterReplayCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("replay", "Execute a plan file in the twin, judge it, record log + video");
  cmd->footer(
      "Execute a plan (trajectory-log JSON, see docs/log_schema.md) in the twin with full physics,\n"
      "judge the outcome, and write recordings/<run-id>/{log.json, executed.csv, planned.csv, scene.json,\n"
      "video.mp4, keyframes/}. Exit 0: success, 1: task failed, 2: bad input (nothing written).");
  struct Flags {
    std::string plan, scene, recordings;
    bool video = false;
    bool mujoco_implicit = false;
    bool mujoco_contacts = false;
    VideoOptions video_options;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("plan", flags->plan, "plan file (trajectory-log JSON)")->required();
  cmd->add_option("--scene", flags->scene,
                  "scene JSON the plan is for (default: the plan's meta.scene_file, else its scenario + seed)");
  cmd->add_flag("--video", flags->video, "also render an MP4 video and keyframe PNGs (offscreen EGL)");
  cmd->add_option("--fps", flags->video_options.fps, "video frame rate")->capture_default_str();
  cmd->add_option("--width", flags->video_options.width_px, "video width in pixels")->capture_default_str();
  cmd->add_option("--height", flags->video_options.height_px, "video height in pixels")->capture_default_str();
  cmd->add_option("--camera", flags->video_options.camera, "camera of the video (cam_overview, cam_pick, cam_rack)")
      ->capture_default_str();
  AddVideoLookFlags(cmd, &flags->video_options);
  cmd->add_flag("--mujoco-implicit", flags->mujoco_implicit,
                "integrate with MuJoCo 2.2.2's own implicit step instead of the twin's implicit-fast one "
                "(1.5x slower; to check a result against it, docs/benchmarks.md)");
  cmd->add_flag("--mujoco-contacts", flags->mujoco_contacts,
                "collide the objects with the table by MuJoCo's box-mesh MPR everywhere instead of the table's "
                "top-face plane (slower; to check a result against it, docs/twin.md)");
  cmd->add_option("--recordings", flags->recordings, "parent directory of the run directory (default: recordings/)");
  cmd->callback([flags, &exit_code]() {
    ReplayRequest request;
    request.plan = twin::ReadLogJson(flags->plan);
    request.plan_source = flags->plan;
    request.scene = ResolvePlanScene(request.plan, flags->scene);
    request.video = flags->video_options;
    request.video.enabled = flags->video;
    if (flags->mujoco_implicit) request.executor.integrator = twin::Integrator::kMuJoCoImplicit;
    if (flags->mujoco_contacts) request.executor.flat_face_contacts = false;
    request.recordings_dir = flags->recordings.empty() ? DefaultRecordingsDir() : flags->recordings;
    const ReplayOutcome outcome = ReplayAndRecord(request, std::cerr);
    PrintVerdict(outcome, std::cout);
    exit_code = outcome.log.verdict.success ? kExitOk : kExitTaskFailed;
  });
}

}  // namespace twinpick::app
