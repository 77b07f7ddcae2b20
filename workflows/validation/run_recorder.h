#pragma once
// Video and keyframes of one run, rendered offscreen while the executor runs: the robot drawn
// with its visual meshes, one camera or a 2x2 view (overview, pick camera, rack camera, hand
// close-up), a caption with time and phase, and a closing card with the verdict.
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "common/trajectory.h"
#include "twin/scene.h"
#include "twin/trajectory_log.h"
#include "workflows/validation/replay_pipeline.h"

namespace twinpick::workflows {

class RunRecorder {
 public:
  // The scene and plan of the run (the plan gives the phases); video_path: final MP4 path
  // (written atomically on Finish()); keyframe_dir must exist.
  RunRecorder(const twin::Scene& scene, const twinpick::JointTrajectory& plan, const VideoOptions& options,
              const std::string& video_path, const std::string& keyframe_dir);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  // d: data of the scene's model (or of a perturbed copy with the same joints).
  void AddFrame(const mjData& d);                               // render + encode one video frame
  void SaveKeyframe(const mjData& d, const std::string& name);  // keyframe_dir/<name>.png
  // Close and publish the video; with a verdict (and captions on) the last frame is held for
  // 1.5 s under a banner with the verdict and its reason.
  void Finish(const twin::Verdict* verdict = nullptr);

  double render_wall_s() const;
  double encode_wall_s() const;
  int frames() const;
  std::string codec() const;
  std::string gl_backend() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twinpick::workflows
