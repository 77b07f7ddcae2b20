#include "workflows/validation/run_recorder.h"

#include <chrono>
#include <cstdio>
#include <optional>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/plan_phases.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/robot_appearance.h"
#include "twin/render/video_writer.h"

namespace twinpick::workflows {
namespace {
using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

constexpr double kVerdictHoldS = 1.5;  // the closing card's length

// The four views of the 2x2 layout and their labels; the hand close-up follows the TCP.
struct QuadView {
  const char* label;
  const char* camera;  // nullptr: the hand close-up
};
constexpr QuadView kQuad[4] = {{"overview", "cam_overview"}, {"pick camera", "cam_pick"},
                               {"rack camera", "cam_rack"}, {"hand", nullptr}};

// Text with a dark halo, readable on any background.
void Label(cv::Mat& img, const std::string& text, cv::Point at, double scale, const cv::Scalar& color) {
  const int thick = std::max(1, static_cast<int>(scale * 2));
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, cv::Scalar(0, 0, 0), thick + 2, cv::LINE_AA);
  cv::putText(img, text, at, cv::FONT_HERSHEY_SIMPLEX, scale, color, thick, cv::LINE_AA);
}

}  // namespace

struct RunRecorder::Impl {
  Impl(const twin::Scene& scene, const twinpick::JointTrajectory& plan, const VideoOptions& o, const std::string& path)
      : options(o),
        model(o.robot_meshes ? render::LoadSceneDrawingModel(scene, twin::MjcfDir())
                             : twin::LoadSceneModel(scene, twin::MjcfDir())),
        data(twin::MakeData(*model)),
        idx(twin::CellIndex::Resolve(*model)),
        writer(path, o.width_px, o.height_px, o.fps) {
    if (o.robot_meshes) appearance.emplace(*model);
    render::RendererOptions ro;
    ro.msaa_samples = o.msaa_samples;
    ro.shadows = o.shadows;
    if (appearance) ro.decorate_color = [this](const mjData& d, mjvScene& s) { appearance->Decorate(d, s); };
    const bool quad = o.layout == "quad";
    renderer.emplace(*model, quad ? o.width_px / 2 : o.width_px, quad ? o.height_px / 2 : o.height_px, ro);
    if (quad)
      for (const auto& q : kQuad)
        if (q.camera) views.push_back(render::CameraView::Fixed(*model, q.camera));
    if (!quad) views.push_back(render::CameraView::Fixed(*model, o.camera));
    phases = twin::PlanPhases(*model, idx, plan);
  }

  // The frame for the state of d: copy the joints into the drawing model, render, compose, caption.
  cv::Mat Render(const mjData& d) {
    // (d comes from a model with the same joints: the scene's, or a perturbed copy of it.)
    for (int i = 0; i < model->nq; ++i) data->qpos[i] = d.qpos[i];
    data->time = d.time;
    mj_kinematics(model.get(), data.get());
    mj_comPos(model.get(), data.get());
    mj_camlight(model.get(), data.get());
    cv::Mat frame;
    if (options.layout == "quad") {
      frame = cv::Mat(options.height_px, options.width_px, CV_8UC3);
      const int w = options.width_px / 2, h = options.height_px / 2;
      const Eigen::Vector3d p_WT = Eigen::Map<const Eigen::Vector3d>(data->site_xpos + 3 * idx.tcp_site);
      for (int i = 0; i < 4; ++i) {
        const render::CameraView view = kQuad[i].camera ? views[static_cast<size_t>(i)]
                                                        : render::CameraView::Free(p_WT, 0.45, 150.0, -25.0);
        cv::Mat tile = renderer->RenderRgb(*data, view);
        if (options.captions) Label(tile, kQuad[i].label, cv::Point(6, h - 8), 0.4, cv::Scalar(255, 255, 255));
        tile.copyTo(frame(cv::Rect((i % 2) * w, (i / 2) * h, w, h)));
      }
    } else {
      frame = renderer->RenderRgb(*data, views.front());  // a fresh image each call: no copy needed
    }
    if (options.captions) {
      char clock[32];
      std::snprintf(clock, sizeof clock, "t = %5.2f s", d.time);
      const double scale = std::max(0.4, options.width_px / 1100.0);
      const std::string phase = twin::PhaseAt(phases, d.time);
      Label(frame, std::string(clock) + (phase.empty() ? "" : "   " + phase), cv::Point(8, static_cast<int>(26 * scale / 0.58)),
            scale, cv::Scalar(255, 255, 255));
    }
    return frame;
  }

  VideoOptions options;
  twin::ModelPtr model;  // drawing model: the scene's bodies and joints (+ the robot's meshes)
  twin::DataPtr data;
  twin::CellIndex idx;
  std::optional<render::RobotAppearance> appearance;
  std::optional<render::OffscreenRenderer> renderer;
  std::vector<render::CameraView> views;
  std::vector<twin::PlanPhase> phases;
  render::VideoWriter writer;
  std::string keyframe_dir;
  cv::Mat last_frame;         // last rendered frame, BGR
  double last_frame_t = -1.0;  // its sim time
  double render_s = 0.0;
  double encode_s = 0.0;
};

RunRecorder::RunRecorder(const twin::Scene& scene, const twinpick::JointTrajectory& plan, const VideoOptions& options,
                         const std::string& video_path, const std::string& keyframe_dir)
    : impl_(std::make_unique<Impl>(scene, plan, options, video_path)) {
  impl_->keyframe_dir = keyframe_dir;
}

RunRecorder::~RunRecorder() = default;

void RunRecorder::AddFrame(const mjData& d) {
  // Render, then encode; the two costs are kept apart for the benchmark split.
  const auto t0 = Clock::now();
  impl_->last_frame = impl_->Render(d);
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
    impl_->last_frame = impl_->Render(d);
    impl_->last_frame_t = d.time;
    impl_->render_s += Since(t0);
  }
  render::WriteKeyframePng(impl_->keyframe_dir + "/" + name + ".png", impl_->last_frame);
}

void RunRecorder::Finish(const twin::Verdict* verdict) {
  const auto t0 = Clock::now();
  // The closing card: the last frame under a banner with the verdict.
  if (verdict && impl_->options.captions && !impl_->last_frame.empty()) {
    cv::Mat card = impl_->last_frame.clone();
    const int h = card.rows, w = card.cols, band = std::max(40, h / 6);
    const cv::Scalar color = verdict->success ? cv::Scalar(62, 142, 30) : cv::Scalar(31, 34, 197);  // BGR green / red
    cv::Mat roi = card(cv::Rect(0, h - band, w, band));
    cv::addWeighted(roi, 0.25, cv::Mat(roi.size(), CV_8UC3, color), 0.75, 0.0, roi);
    const double scale = std::max(0.45, w / 900.0);
    Label(card, verdict->success ? "SUCCESS" : "FAILED", cv::Point(10, h - band + static_cast<int>(band * 0.45)), scale * 1.3,
          cv::Scalar(255, 255, 255));
    std::string reason = verdict->reason;
    const size_t max_chars = static_cast<size_t>(w / (11.0 * scale));
    if (reason.size() > max_chars) reason = reason.substr(0, max_chars > 3 ? max_chars - 3 : 0) + "...";
    Label(card, reason, cv::Point(10, h - band + static_cast<int>(band * 0.85)), scale * 0.7, cv::Scalar(255, 255, 255));
    const int hold = static_cast<int>(kVerdictHoldS * impl_->options.fps + 0.5);
    for (int i = 0; i < hold; ++i) impl_->writer.Write(card);
  }
  impl_->writer.Close();
  impl_->encode_s += Since(t0);
}

double RunRecorder::render_wall_s() const { return impl_->render_s; }
double RunRecorder::encode_wall_s() const { return impl_->encode_s; }
int RunRecorder::frames() const { return impl_->writer.FramesWritten(); }
std::string RunRecorder::codec() const { return impl_->writer.Codec(); }
std::string RunRecorder::gl_backend() const { return impl_->renderer->GlDescription(); }

}  // namespace twinpick::workflows
