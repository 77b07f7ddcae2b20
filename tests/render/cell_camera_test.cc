// Integration on the full cell (mjcf/cell.xml): cam_pick's intrinsics, and a sensor frame of
// one box on the table whose depth, mask and ground-truth pose agree.
#include <gtest/gtest.h>

#include <algorithm>
#include <stdexcept>
#include <vector>

#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/render/camera_model.h"
#include "tests/render/skip_without_egl.h"
#include "twin/render/egl_context.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"

namespace twinpick::render {
namespace {

// One 6 cm cube on the table in view of cam_pick, top face at z = 0.06.
constexpr const char* kOneBoxScene = R"(
  <worldbody>
    <body name="obj_0" pos="0.50 0.05 0.03">
      <freejoint/><geom type="box" size="0.03 0.03 0.03" rgba="0.9 0.2 0.2 1"/>
    </body>
  </worldbody>)";

TEST(CellCameras, PickCameraIntrinsicsAreVgnLike) {
  const twin::ModelPtr m = twin::LoadCellModel(twin::MjcfDir());
  const CameraIntrinsics k = ViewIntrinsics(*m, CameraView::Fixed(*m, twin::names::kPickCamera), 640, 480);
  EXPECT_NEAR(k.fx_px, 540.0, 0.5);
  EXPECT_NEAR(k.fy_px, 540.0, 0.5);
  EXPECT_NEAR(k.cx_px, 320.0, 0.5);
  EXPECT_NEAR(k.cy_px, 240.0, 0.5);
  EXPECT_EQ(k.K()(0, 0), k.fx_px);
  EXPECT_EQ(k.K()(1, 2), k.cy_px);
  EXPECT_THROW(CameraView::Fixed(*m, "no_such_camera"), twinpick::InputError);
}

TEST(CellCameras, SensorFrameOfOneBoxIsConsistent) {
  SKIP_WITHOUT_EGL();
  const twin::ModelPtr m = twin::LoadCellModel(twin::MjcfDir(), kOneBoxScene);
  twin::DataPtr d = twin::MakeData(*m);
  mj_forward(m.get(), d.get());
  OffscreenRenderer renderer(*m, 640, 480);
  const SensorFrame frame = CaptureSensorFrame(renderer, *d, twin::names::kPickCamera);

  // Images of the stated size and types.
  ASSERT_EQ(frame.rgb.type(), CV_8UC3);
  ASSERT_EQ(frame.depth_m.type(), CV_32FC1);
  ASSERT_EQ(frame.mask.type(), CV_16UC1);
  ASSERT_EQ(frame.depth_m.size(), cv::Size(640, 480));
  EXPECT_NEAR(frame.intrinsics.fx_px, 540.0, 0.5);

  // Ground truth: one object, where the scene put it.
  ASSERT_EQ(frame.objects.size(), 1u);
  EXPECT_EQ(frame.objects[0].index, 0);
  EXPECT_EQ(frame.objects[0].body_name, "obj_0");
  EXPECT_NEAR((frame.objects[0].p_WO_m - Eigen::Vector3d(0.50, 0.05, 0.03)).norm(), 0.0, 1e-9);

  // The mask's points, back-projected through depth, lie on the cube's top face.
  const std::vector<Eigen::Vector3d> points = frame.ObjectPointsWorld(0);
  ASSERT_GT(points.size(), 1000u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  double max_z = -1.0;
  for (const Eigen::Vector3d& p : points) {
    mean += p;
    max_z = std::max(max_z, p.z());
    EXPECT_LT(std::abs(p.x() - 0.50), 0.032);
    EXPECT_LT(std::abs(p.y() - 0.05), 0.032);
  }
  mean /= static_cast<double>(points.size());
  EXPECT_NEAR(mean.x(), 0.50, 0.005);
  EXPECT_NEAR(mean.y(), 0.05, 0.005);
  EXPECT_NEAR(max_z, 0.06, 0.002);

  // A table pixel away from everything: depth equals the camera's distance to the table.
  const Eigen::Vector3d table_W(0.30, 0.25, 0.0);
  double z_C_m = 0.0;
  const Eigen::Vector2d uv = ProjectToPixel(frame.intrinsics, frame.X_WC, table_W, &z_C_m);
  EXPECT_NEAR(z_C_m, 0.85, 1e-6);
  EXPECT_NEAR(frame.depth_m.at<float>(static_cast<int>(uv.y() + 0.5), static_cast<int>(uv.x() + 0.5)), 0.85, 0.002);
  EXPECT_EQ(frame.mask.at<std::uint16_t>(static_cast<int>(uv.y() + 0.5), static_cast<int>(uv.x() + 0.5)), 0);
}

TEST(CellCameras, OverviewRgbShowsTheCell) {
  SKIP_WITHOUT_EGL();
  const twin::ModelPtr m = twin::LoadCellModel(twin::MjcfDir(), kOneBoxScene);
  twin::DataPtr d = twin::MakeData(*m);
  mj_forward(m.get(), d.get());
  OffscreenRenderer renderer(*m, 640, 480);
  const cv::Mat rgb = renderer.RenderRgb(*d, CameraView::Fixed(*m, twin::names::kOverviewCamera));
  ASSERT_EQ(rgb.size(), cv::Size(640, 480));
  // Not a blank frame: the table, floor and robot give contrast.
  cv::Scalar mean, stddev;
  cv::meanStdDev(rgb, mean, stddev);
  EXPECT_GT(stddev[0] + stddev[1] + stddev[2], 30.0);
  // The overview camera sees the object: labels from the same view contain it.
  const cv::Mat labels = renderer.RenderSegmentation(*d, CameraView::Fixed(*m, twin::names::kOverviewCamera));
  EXPECT_GT(cv::countNonZero(labels == 1), 100);
}

}  // namespace
}  // namespace twinpick::render
