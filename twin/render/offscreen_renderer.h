#pragma once
// MuJoCo offscreen rendering of one model into OpenCV images: colour, depth in metres and
// object segmentation, from a model camera or the free camera (see docs/rendering.md).
#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "twin/mujoco_handles.h"
#include "twin/render/camera_model.h"

namespace twinpick::render {

// How to render; the defaults are the fast path (~9 ms per 640x480 frame with llvmpipe).
struct RendererOptions {
  int msaa_samples = 0;      // offscreen multisamples for colour (0: none; segmentation never uses MSAA)
  bool shadows = false;      // shadow mapping (a 2048 shadow map when the model's <quality shadowsize> is 0)
  bool reflections = false;  // reflective planes and boxes
  bool skybox = false;       // skybox texture, if the model has one
  // Called in every colour pass after the scene is built from d (e.g. RobotAppearance::Decorate).
  std::function<void(const mjData& d, mjvScene& scene)> decorate_color;
};

// Images of one combined capture (rows top-down, all width x height).
struct RenderedImages {
  cv::Mat rgb;      // CV_8UC3, BGR (ready for cv::imwrite / VideoWriter)
  cv::Mat depth_m;  // CV_32FC1, metres along the optical axis; 0 where nothing was hit
  cv::Mat labels;   // CV_16UC1, 0: not a scene object; i + 1: body "obj_<i>" or its children
};

class OffscreenRenderer {
 public:
  // m must outlive the renderer. Starts (or reuses) the process's EGL context, which must be
  // used from one thread. When width/height exceed m.vis.global.offwidth/offheight, the GL
  // context is made from a private copy of m with a large enough offscreen buffer.
  // Throws twinpick::InputError for a size outside [1, 8192], std::runtime_error without EGL.
  OffscreenRenderer(const mjModel& m, int width_px, int height_px, const RendererOptions& options = {});
  ~OffscreenRenderer();
  OffscreenRenderer(const OffscreenRenderer&) = delete;
  OffscreenRenderer& operator=(const OffscreenRenderer&) = delete;

  int Width() const { return width_px_; }
  int Height() const { return height_px_; }
  const mjModel& Model() const { return model_; }
  // Which EGL path and GL driver serve this renderer, for logs.
  std::string GlDescription() const;

  // All render calls need d after mj_forward (or mj_kinematics + mj_camlight) and leave d unchanged.
  // Colour of everything visible (geoms and decor such as sites): CV_8UC3 BGR, top-down.
  cv::Mat RenderRgb(const mjData& d, const CameraView& view);
  // Depth of geoms only (no sites or decor): CV_32FC1 metres along the optical axis, top-down;
  // 0 where the ray hit nothing before the far plane.
  cv::Mat RenderDepth(const mjData& d, const CameraView& view);
  // Object labels of geoms: CV_16UC1, 0 = background, robot, table, rack, obstacles, sites;
  // i + 1 = any geom of body "obj_<i>" or of its descendants. Flat colours, no lighting or MSAA.
  cv::Mat RenderSegmentation(const mjData& d, const CameraView& view);
  // RGB from one colour pass, depth and labels from one segmentation pass (two renders).
  RenderedImages RenderAll(const mjData& d, const CameraView& view);

  // Pinhole model of what the render calls produce for this view.
  CameraIntrinsics Intrinsics(const CameraView& view) const;
  Eigen::Isometry3d Pose(const mjData& d, const CameraView& view) const;  // X_WC, OpenCV frame

 private:
  // kColor: lit, everything visible; kSensor: geoms only, flat segmentation colours (depth + labels).
  enum class Pass { kColor, kSensor };
  // Update the scene for view, render one pass into the offscreen buffer and read it back.
  void RenderPass(const mjData& d, const CameraView& view, Pass pass, bool read_rgb, bool read_depth);
  cv::Mat ReadDepthMetres();   // after a pass: depth buffer -> metres, flipped top-down
  cv::Mat DecodeLabels(const cv::Mat& rgb_bottom_up) const;  // segmentation colours -> labels

  const mjModel& model_;
  int width_px_;
  int height_px_;
  RendererOptions options_;
  twin::ModelPtr context_model_;         // private copy with the offscreen size and MSAA asked for
  std::vector<std::uint16_t> body_label_;  // per body id: object label (0 = not an object)
  std::vector<std::uint16_t> segid_label_; // per segmentation id + 1 of the last pass: label
  mjvScene scene_;
  mjvOption color_option_;   // what the colour pass shows (MuJoCo defaults)
  mjvOption sensor_option_;  // depth / segmentation: geoms only, no sites
  mjvCamera camera_;
  mjrContext context_;
  cv::Mat rgb_buffer_;    // CV_8UC3 RGB, bottom-up, as read
  cv::Mat depth_buffer_;  // CV_32FC1 in [0, 1], bottom-up, as read
};

}  // namespace twinpick::render
