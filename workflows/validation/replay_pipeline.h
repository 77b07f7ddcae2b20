#pragma once
// Execute a plan in the twin for a scene, judge it, and record the run (log, CSVs, scene,
// video, keyframes) into recordings/<run-id>/. Shared by `replay` and `demo`.
#include <map>
#include <ostream>
#include <string>

#include "twin/judge.h"
#include "twin/scene.h"
#include "twin/trajectory_log.h"

namespace twinpick::workflows {

struct VideoOptions {
  bool enabled = false;
  int width_px = 640;
  int height_px = 480;
  double fps = 30.0;
  std::string camera = "cam_overview";
  std::string layout = "single";  // "single": `camera`; "quad": overview, pick camera, rack camera, hand close-up (2x2)
  bool captions = true;           // time and phase on every frame, a closing card with the verdict
  bool robot_meshes = true;       // the robot's visual meshes (false: its collision geoms, as before issue 16)
  int msaa_samples = 0;           // anti-aliasing samples, [0, 16] (docs/rendering.md: cost per frame)
  bool shadows = false;           // shadow mapping
  void Validate() const;  // throws twinpick::InputError("--video-*", ...)
};

struct ReplayRequest {
  twin::Scene scene;
  twin::TrajectoryLog plan;      // metadata + planned trajectory (executed part ignored)
  std::string plan_source;       // file the plan came from, for messages ("" = in memory)
  VideoOptions video;
  twin::ExecutorOptions executor;  // the physics (integrator), as ExecuteTrajectory takes it
  std::string recordings_dir;    // parent of the run directory
  std::string label = "replay";  // part of the run id
};

struct ReplayOutcome {
  twin::TrajectoryLog log;       // the full log as written
  std::string run_dir;           // recordings/<run-id>
  std::map<std::string, double> wall_s;  // physics, render, encode, write, total
};

// Throws twinpick::InputError for a plan that does not fit the scene (joint count, limits, NaN,
// time order, target index, model hash of another scene); nothing is written then.
ReplayOutcome ReplayAndRecord(const ReplayRequest& request, std::ostream& progress);

// What the judge checks for a scene's object: the scene's place target and the object's
// upright axis.
twin::JudgeTask JudgeTaskFor(const twin::Scene& scene, int target_object);

// One paragraph for the operator: verdict, reason, findings, where the files are.
void PrintVerdict(const ReplayOutcome& outcome, std::ostream& out);

// The scene a plan was made for: --scene beats the plan's scene_file, which beats the
// deterministic (scenario, seed) scene of the plan's metadata.
twin::Scene ResolvePlanScene(const twin::TrajectoryLog& plan, const std::string& scene_flag);

// Default recordings directory: ./recordings when run from a source checkout's root,
// else <data dir>/recordings.
std::string DefaultRecordingsDir();

}  // namespace twinpick::workflows
