#include "workflows/validation/run_recorder.h"

#include <chrono>

#include "twin/render/offscreen_renderer.h"
#include "twin/render/video_writer.h"

namespace twinpick::workflows {
namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }
}  // namespace

struct RunRecorder::Impl {
  Impl(const mjModel& m, const VideoOptions& o, const std::string& video_path)
      : renderer(m, o.width_px, o.height_px),
        view(render::CameraView::Fixed(m, o.camera)),
        writer(video_path, o.width_px, o.height_px, o.fps) {}
  render::OffscreenRenderer renderer;
  render::CameraView view;
  render::VideoWriter writer;
  std::string keyframe_dir;
  cv::Mat last_frame;         // last rendered frame, BGR
  double last_frame_t = -1.0;  // its sim time
  double render_s = 0.0;
  double encode_s = 0.0;
};

RunRecorder::RunRecorder(const mjModel& m, const VideoOptions& options, const std::string& video_path,
                         const std::string& keyframe_dir)
    : impl_(std::make_unique<Impl>(m, options, video_path)) {
  impl_->keyframe_dir = keyframe_dir;
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::AddFrame(const mjData& d) {
  // Render, then encode; the two costs are kept apart for the benchmark split.
  const auto t0 = Clock::now();
  impl_->last_frame = impl_->renderer.RenderRgb(d, impl_->view);
  impl_->last_frame_t = d.time;
  impl_->render_s += Since(t0);
  const auto t1 = Clock::now();
  impl_->writer.Write(impl_->last_frame);
  impl_->encode_s += Since(t1);
}

void RunRecorder::SaveKeyframe(const mjData& d, const std::string& name) {
  // Reuse the frame just rendered for this instant, else render one.
  if (impl_->last_frame.empty() || impl_->last_frame_t != d.time) {
    const auto t0 = Clock::now();
    impl_->last_frame = impl_->renderer.RenderRgb(d, impl_->view);
    impl_->last_frame_t = d.time;
    impl_->render_s += Since(t0);
  }
  render::WriteKeyframePng(impl_->keyframe_dir + "/" + name + ".png", impl_->last_frame);
}

void RunRecorder::Finish() {
  const auto t0 = Clock::now();
  impl_->writer.Close();
  impl_->encode_s += Since(t0);
}

double RunRecorder::render_wall_s() const { return impl_->render_s; }
double RunRecorder::encode_wall_s() const { return impl_->encode_s; }
int RunRecorder::frames() const { return impl_->writer.FramesWritten(); }
std::string RunRecorder::codec() const { return impl_->writer.Codec(); }
std::string RunRecorder::gl_backend() const { return impl_->renderer.GlDescription(); }

}  // namespace twinpick::workflows
