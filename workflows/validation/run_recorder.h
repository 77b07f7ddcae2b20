#pragma once
// Video and keyframes of one run, rendered offscreen from one camera while the executor runs.
#include <memory>
#include <string>

#include <mujoco/mujoco.h>

#include "workflows/validation/replay_pipeline.h"

namespace twinpick::workflows {

class RunRecorder {
 public:
  // video_path: final MP4 path (written atomically on Finish()); keyframe_dir must exist.
  RunRecorder(const mjModel& m, const VideoOptions& options, const std::string& video_path,
              const std::string& keyframe_dir);
  ~RunRecorder();
  RunRecorder(const RunRecorder&) = delete;
  RunRecorder& operator=(const RunRecorder&) = delete;

  void AddFrame(const mjData& d);                             // render + encode one video frame
  void SaveKeyframe(const mjData& d, const std::string& name);  // keyframe_dir/<name>.png
  void Finish();                                              // close and publish the video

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
