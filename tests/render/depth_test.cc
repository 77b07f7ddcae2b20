// Depth in metres: a plane at a known distance, seen straight on, tilted, from the free
// camera and at a size larger than the model's offscreen buffer; nothing hit reads 0.
#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>
#include <string>

#include "twin/cell_model.h"
#include "twin/render/camera_model.h"
#include "tests/render/skip_without_egl.h"
#include "twin/render/egl_context.h"
#include "twin/render/offscreen_renderer.h"

namespace twinpick::render {
namespace {

// A ground plane z = 0 and cameras: straight down from 0.8 m, tilted 45 deg, looking up at the sky.
constexpr const char* kPlaneXml = R"(
<mujoco>
  <visual><global offwidth="640" offheight="480"/><map znear="0.01" zfar="50"/></visual>
  <worldbody>
    <light pos="0 0 3" dir="0 0 -1" directional="true"/>
    <geom name="ground" type="plane" size="6 6 0.1" rgba="0.5 0.5 0.5 1"/>
    <camera name="down" pos="0.1 -0.2 0.8" xyaxes="1 0 0 0 1 0" fovy="60"/>
    <camera name="tilted" pos="0 -0.6 0.7" xyaxes="1 0 0 0 0.70710678 0.70710678" fovy="50"/>
    <camera name="sky" pos="0 0 1" xyaxes="1 0 0 0 -1 0" fovy="45"/>
  </worldbody>
</mujoco>)";

class DepthTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = twin::LoadMjcfString(kPlaneXml, "plane.xml");
    data_ = twin::MakeData(*model_);
    mj_forward(model_.get(), data_.get());
  }

  // Largest |rendered - expected| over all pixels, where expected is the ray's distance along
  // the optical axis to the plane z = 0, from the pinhole model of the view.
  double MaxPlaneDepthError(OffscreenRenderer& renderer, const CameraView& view, int* pixels_checked) {
    const cv::Mat depth = renderer.RenderDepth(*data_, view);
    EXPECT_EQ(depth.type(), CV_32FC1);
    EXPECT_EQ(depth.cols, renderer.Width());
    EXPECT_EQ(depth.rows, renderer.Height());
    const CameraIntrinsics k = renderer.Intrinsics(view);
    const Eigen::Isometry3d X_WC = renderer.Pose(*data_, view);
    double max_error_m = 0.0;
    *pixels_checked = 0;
    for (int v = 0; v < depth.rows; ++v) {
      for (int u = 0; u < depth.cols; ++u) {
        const Eigen::Vector3d ray_W = X_WC.linear() * Eigen::Vector3d((u - k.cx_px) / k.fx_px, (v - k.cy_px) / k.fy_px, 1.0);
        const double expected_m = -X_WC.translation().z() / ray_W.z();  // ray_C has unit z
        max_error_m = std::max(max_error_m, std::abs(depth.at<float>(v, u) - expected_m));
        ++*pixels_checked;
      }
    }
    return max_error_m;
  }

  twin::ModelPtr model_;
  twin::DataPtr data_;
};

TEST_F(DepthTest, StraightDownIsConstantDistance) {
  SKIP_WITHOUT_EGL();
  OffscreenRenderer renderer(*model_, 640, 480);
  const cv::Mat depth = renderer.RenderDepth(*data_, CameraView::Fixed(*model_, "down"));
  double min_m = 0.0, max_m = 0.0;
  cv::minMaxLoc(depth, &min_m, &max_m);
  EXPECT_NEAR(min_m, 0.8, 0.002);
  EXPECT_NEAR(max_m, 0.8, 0.002);
}

TEST_F(DepthTest, TiltedCameraMatchesRayPlaneIntersection) {
  SKIP_WITHOUT_EGL();
  OffscreenRenderer renderer(*model_, 640, 480);
  int n = 0;
  const double error_m = MaxPlaneDepthError(renderer, CameraView::Fixed(*model_, "tilted"), &n);
  EXPECT_EQ(n, 640 * 480);
  EXPECT_LT(error_m, 0.002);
  // The centre ray meets the plane at 0.7 * sqrt(2) m along the axis.
  const cv::Mat depth = renderer.RenderDepth(*data_, CameraView::Fixed(*model_, "tilted"));
  EXPECT_NEAR(0.5 * (depth.at<float>(239, 319) + depth.at<float>(240, 320)), 0.7 * std::sqrt(2.0), 0.003);
  // Rows are top-down: the top of the image sees farther.
  EXPECT_GT(depth.at<float>(0, 320), depth.at<float>(479, 320) + 0.5);
}

TEST_F(DepthTest, FreeCameraMatchesRayPlaneIntersection) {
  SKIP_WITHOUT_EGL();
  OffscreenRenderer renderer(*model_, 320, 240);
  int n = 0;
  const CameraView view = CameraView::Free(Eigen::Vector3d(0.2, 0.1, 0.0), 1.2, 30.0, -50.0);
  EXPECT_LT(MaxPlaneDepthError(renderer, view, &n), 0.002);
  // The lookat point is at distance_m along the optical axis.
  EXPECT_NEAR((renderer.Pose(*data_, view).translation() - view.lookat_W_m).norm(), 1.2, 1e-9);
}

TEST_F(DepthTest, LargerThanModelOffscreenBuffer) {
  SKIP_WITHOUT_EGL();
  // 800 x 600 exceeds offwidth/offheight 640 x 480: the renderer enlarges its private copy.
  OffscreenRenderer renderer(*model_, 800, 600);
  int n = 0;
  EXPECT_LT(MaxPlaneDepthError(renderer, CameraView::Fixed(*model_, "tilted"), &n), 0.002);
  EXPECT_EQ(n, 800 * 600);
  EXPECT_EQ(model_->vis.global.offwidth, 640);  // the caller's model is untouched
}

TEST_F(DepthTest, NothingHitReadsZero) {
  SKIP_WITHOUT_EGL();
  OffscreenRenderer renderer(*model_, 160, 120);
  const cv::Mat depth = renderer.RenderDepth(*data_, CameraView::Fixed(*model_, "sky"));
  EXPECT_EQ(cv::countNonZero(depth), 0);
}

TEST(DepthConversion, BufferEndsMapToNearAndFar) {
  EXPECT_NEAR(DepthBufferToMetres(0.0, 0.02, 100.0), 0.02, 1e-12);
  EXPECT_NEAR(DepthBufferToMetres(1.0, 0.02, 100.0), 100.0, 1e-9);
  // Inverse of the perspective depth: d = (1 - near / z) / (1 - near / far).
  const double z = 0.85, d = (1.0 - 0.02 / z) / (1.0 - 0.02 / 100.0);
  EXPECT_NEAR(DepthBufferToMetres(d, 0.02, 100.0), z, 1e-12);
}

}  // namespace
}  // namespace twinpick::render
