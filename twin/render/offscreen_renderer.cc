#include "twin/render/offscreen_renderer.h"

#include <algorithm>
#include <stdexcept>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "twin/render/egl_context.h"
#include "twin/render/object_labels.h"

namespace twinpick::render {
namespace {

constexpr int kMaxImageSidePx = 8192;

// Throw InputError unless 1 <= value <= kMaxImageSidePx.
void CheckImageSide(int value, const char* field) {
  if (value < 1 || value > kMaxImageSidePx) {
    throw twinpick::InputError("renderer", field, "is " + std::to_string(value) + ", must be in [1, " +
                                                  std::to_string(kMaxImageSidePx) + "] px");
  }
}

}  // namespace

OffscreenRenderer::OffscreenRenderer(const mjModel& m, int width_px, int height_px,
                                     const RendererOptions& options)
    : model_(m), width_px_(width_px), height_px_(height_px), options_(options) {
  CheckImageSide(width_px, "width_px");
  CheckImageSide(height_px, "height_px");
  if (options.msaa_samples < 0 || options.msaa_samples > 16) {
    throw twinpick::InputError("renderer", "msaa_samples", "must be in [0, 16]");
  }
  body_label_ = BodyObjectLabels(m);

  // The GL context must be current before the first mjr_makeContext in the process.
  EglContext::Shared();

  // Private model copy: offscreen buffer at least width x height, MSAA as asked.
  context_model_.reset(mj_copyModel(nullptr, &m));
  context_model_->vis.global.offwidth = std::max(m.vis.global.offwidth, width_px);
  context_model_->vis.global.offheight = std::max(m.vis.global.offheight, height_px);
  context_model_->vis.quality.offsamples = options.msaa_samples;
  if (options.shadows && context_model_->vis.quality.shadowsize <= 0) context_model_->vis.quality.shadowsize = 2048;

  // Scene sized for every geom and site plus decor.
  mjv_defaultScene(&scene_);
  mjv_makeScene(&m, &scene_, std::max(2000, 2 * (m.ngeom + m.nsite) + 200));
  mjv_defaultOption(&color_option_);
  mjv_defaultOption(&sensor_option_);
  for (int g = 0; g < mjNGROUP; ++g) sensor_option_.sitegroup[g] = 0;
  sensor_option_.flags[mjVIS_TENDON] = 0;
  sensor_option_.flags[mjVIS_RANGEFINDER] = 0;
  mjv_defaultCamera(&camera_);
  mjr_defaultContext(&context_);
  mjr_makeContext(context_model_.get(), &context_, mjFONTSCALE_100);
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  if (context_.currentBuffer != mjFB_OFFSCREEN || context_.offWidth < width_px ||
      context_.offHeight < height_px) {
    mjr_freeContext(&context_);
    mjv_freeScene(&scene_);
    throw std::runtime_error("MuJoCo offscreen buffer unavailable (" + std::to_string(context_.offWidth) + "x" +
                             std::to_string(context_.offHeight) + ")");
  }
  rgb_buffer_.create(height_px, width_px, CV_8UC3);
  depth_buffer_.create(height_px, width_px, CV_32FC1);
}

OffscreenRenderer::~OffscreenRenderer() {
  // GL objects are freed with the shared context current (if it cannot be made current here,
  // freeing them would touch another thread's context: leave them to the process exit).
  try {
    EglContext::Shared();
    mjr_freeContext(&context_);
  } catch (const std::exception&) {
  }
  mjv_freeScene(&scene_);
}

std::string OffscreenRenderer::GlDescription() const {
  const EglContext& egl = EglContext::Shared();
  return "EGL " + egl.Path() + ", GL " + egl.GlDescription();
}

CameraIntrinsics OffscreenRenderer::Intrinsics(const CameraView& view) const {
  return ViewIntrinsics(model_, view, width_px_, height_px_);
}

Eigen::Isometry3d OffscreenRenderer::Pose(const mjData& d, const CameraView& view) const {
  return ViewPose(model_, d, view);
}

void OffscreenRenderer::RenderPass(const mjData& d, const CameraView& view, Pass pass, bool read_rgb,
                                   bool read_depth) {
  EglContext::Shared();

  // Camera: a model camera, or the free camera.
  if (view.IsFixed()) {
    if (view.fixed_camera_id >= model_.ncam) {
      throw twinpick::InputError("<model>", "camera", "camera id " + std::to_string(view.fixed_camera_id) +
                                                      " outside [0, " + std::to_string(model_.ncam) + ")");
    }
    camera_.type = mjCAMERA_FIXED;
    camera_.fixedcamid = view.fixed_camera_id;
  } else {
    camera_.type = mjCAMERA_FREE;
    for (int i = 0; i < 3; ++i) camera_.lookat[i] = view.lookat_W_m[i];
    camera_.distance = view.distance_m;
    camera_.azimuth = view.azimuth_deg;
    camera_.elevation = view.elevation_deg;
  }

  // Scene: everything for colour; geoms only (static + dynamic bodies) for the sensor pass.
  // mjv_updateScene only reads d; its C signature lacks the const.
  const bool sensor = pass == Pass::kSensor;
  mjv_updateScene(&model_, const_cast<mjData*>(&d), sensor ? &sensor_option_ : &color_option_, nullptr,
                  &camera_, sensor ? (mjCAT_STATIC | mjCAT_DYNAMIC) : mjCAT_ALL, &scene_);
  scene_.flags[mjRND_SEGMENT] = sensor ? 1 : 0;
  scene_.flags[mjRND_IDCOLOR] = sensor ? 1 : 0;
  scene_.flags[mjRND_SHADOW] = (!sensor && options_.shadows) ? 1 : 0;
  scene_.flags[mjRND_REFLECTION] = (!sensor && options_.reflections) ? 1 : 0;
  scene_.flags[mjRND_SKYBOX] = (!sensor && options_.skybox) ? 1 : 0;
  if (!sensor && options_.decorate_color) options_.decorate_color(d, scene_);

  // Segmentation colour = segid + 1 (24-bit RGB); remember which label each segid carries.
  if (sensor) {
    int max_segid = -1;
    for (int i = 0; i < scene_.ngeom; ++i) max_segid = std::max(max_segid, scene_.geoms[i].segid);
    segid_label_.assign(static_cast<size_t>(max_segid + 2), 0);
    for (int i = 0; i < scene_.ngeom; ++i) {
      const mjvGeom& g = scene_.geoms[i];
      if (g.segid < 0 || g.objtype != mjOBJ_GEOM || g.objid < 0 || g.objid >= model_.ngeom) continue;
      segid_label_[g.segid + 1] = body_label_[model_.geom_bodyid[g.objid]];
    }
  }

  // Render into the offscreen buffer and read it back (bottom-up rows).
  mjr_setBuffer(mjFB_OFFSCREEN, &context_);
  const mjrRect viewport = {0, 0, width_px_, height_px_};
  mjr_render(viewport, &scene_, &context_);
  mjr_readPixels(read_rgb ? rgb_buffer_.ptr<unsigned char>() : nullptr,
                 read_depth ? depth_buffer_.ptr<float>() : nullptr, viewport, &context_);
}

cv::Mat OffscreenRenderer::ReadDepthMetres() {
  // Non-linear depth buffer -> metres along the optical axis; the far plane (no hit) -> 0.
  const double near_m = model_.vis.map.znear * model_.stat.extent;
  const double far_m = model_.vis.map.zfar * model_.stat.extent;
  cv::Mat depth_m(height_px_, width_px_, CV_32FC1);
  for (int v = 0; v < height_px_; ++v) {
    const float* in = depth_buffer_.ptr<float>(height_px_ - 1 - v);
    float* out = depth_m.ptr<float>(v);
    for (int u = 0; u < width_px_; ++u) {
      out[u] = in[u] >= 1.0f ? 0.0f : static_cast<float>(DepthBufferToMetres(in[u], near_m, far_m));
    }
  }
  return depth_m;
}

cv::Mat OffscreenRenderer::DecodeLabels(const cv::Mat& rgb_bottom_up) const {
  // Pixel colour (r, g, b) -> segid + 1 = r + 256 g + 65536 b -> label of that scene geom.
  cv::Mat labels(height_px_, width_px_, CV_16UC1);
  const size_t n = segid_label_.size();
  for (int v = 0; v < height_px_; ++v) {
    const unsigned char* in = rgb_bottom_up.ptr<unsigned char>(height_px_ - 1 - v);
    std::uint16_t* out = labels.ptr<std::uint16_t>(v);
    for (int u = 0; u < width_px_; ++u) {
      const size_t id = in[3 * u] | (in[3 * u + 1] << 8) | (static_cast<size_t>(in[3 * u + 2]) << 16);
      out[u] = id < n ? segid_label_[id] : 0;
    }
  }
  return labels;
}

cv::Mat OffscreenRenderer::RenderRgb(const mjData& d, const CameraView& view) {
  RenderPass(d, view, Pass::kColor, true, false);
  // Bottom-up RGB -> top-down BGR.
  cv::Mat bgr;
  cv::flip(rgb_buffer_, bgr, 0);
  cv::cvtColor(bgr, bgr, cv::COLOR_RGB2BGR);
  return bgr;
}

cv::Mat OffscreenRenderer::RenderDepth(const mjData& d, const CameraView& view) {
  RenderPass(d, view, Pass::kSensor, false, true);
  return ReadDepthMetres();
}

cv::Mat OffscreenRenderer::RenderSegmentation(const mjData& d, const CameraView& view) {
  RenderPass(d, view, Pass::kSensor, true, false);
  return DecodeLabels(rgb_buffer_);
}

RenderedImages OffscreenRenderer::RenderAll(const mjData& d, const CameraView& view) {
  RenderedImages images;
  images.rgb = RenderRgb(d, view);
  RenderPass(d, view, Pass::kSensor, true, true);
  images.depth_m = ReadDepthMetres();
  images.labels = DecodeLabels(rgb_buffer_);
  return images;
}

}  // namespace twinpick::render
