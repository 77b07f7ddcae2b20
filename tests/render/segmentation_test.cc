// Segmentation labels: three flat boxes obj_0..obj_2 (one with a child body) on a table beside
// a robot body, seen from above under a light. Each label's pixel centroid must project from
// the known box position, every object must appear, robot and table must read 0.
#include <gtest/gtest.h>

#include <array>
#include <cstdint>
#include <set>
#include <stdexcept>

#include "twin/cell_model.h"
#include "twin/render/camera_model.h"
#include "tests/render/skip_without_egl.h"
#include "twin/render/egl_context.h"
#include "twin/render/object_labels.h"
#include "twin/render/offscreen_renderer.h"

namespace twinpick::render {
namespace {

// Boxes: half sizes (hx, hy, hz) and centres; obj_1 carries a small lid in a child body.
constexpr const char* kBoxesXml = R"(
<mujoco>
  <worldbody>
    <light pos="0.3 0.2 2" dir="-0.1 0 -1" diffuse="0.9 0.9 0.9" specular="0.3 0.3 0.3"/>
    <geom name="table_top" type="box" pos="0 0 -0.02" size="0.8 0.8 0.02" rgba="0.7 0.6 0.5 1"/>
    <body name="panda_link0" pos="-0.3 0 0">
      <geom type="cylinder" size="0.06 0.1" pos="0 0 0.1" rgba="0.9 0.9 0.9 1"/>
    </body>
    <body name="obj_0" pos="0.15 0.10 0.005">
      <freejoint/><geom type="box" size="0.04 0.03 0.005" rgba="1 0 0 1"/>
      <site name="marker" pos="0 0 0.01" size="0.01"/>
    </body>
    <body name="obj_1" pos="-0.10 -0.15 0.005">
      <freejoint/><geom type="box" size="0.03 0.03 0.005" rgba="0 1 0 1"/>
      <body name="obj_1_lid" pos="0 0 0.007"><geom type="box" size="0.012 0.012 0.002" rgba="0 0 1 1"/></body>
    </body>
    <body name="obj_2" pos="0.05 -0.05 0.005">
      <freejoint/><geom type="box" size="0.025 0.035 0.005" rgba="0.7 0.6 0.5 1"/>
    </body>
    <body name="obstacle_0" pos="0.2 -0.2 0.01"><geom type="box" size="0.02 0.02 0.01"/></body>
    <camera name="top" pos="0 0 0.9" xyaxes="1 0 0 0 1 0" fovy="45"/>
  </worldbody>
</mujoco>)";

constexpr std::array<std::array<double, 3>, 3> kCentre_W_m = {{{0.15, 0.10, 0.005}, {-0.10, -0.15, 0.005},
                                                               {0.05, -0.05, 0.005}}};
constexpr std::array<std::array<double, 2>, 3> kHalfXY_m = {{{0.04, 0.03}, {0.03, 0.03}, {0.025, 0.035}}};
constexpr double kHalfZ_m = 0.005;

class SegmentationTest : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = twin::LoadMjcfString(kBoxesXml, "boxes.xml");
    data_ = twin::MakeData(*model_);
    mj_forward(model_.get(), data_.get());
  }
  twin::ModelPtr model_;
  twin::DataPtr data_;
};

TEST(ObjectLabels, NamesAndDescendants) {
  EXPECT_EQ(ObjectIndexOfBodyName("obj_0"), 0);
  EXPECT_EQ(ObjectIndexOfBodyName("obj_17"), 17);
  EXPECT_EQ(ObjectIndexOfBodyName("obj_1_lid"), -1);
  EXPECT_EQ(ObjectIndexOfBodyName("obj_"), -1);
  EXPECT_EQ(ObjectIndexOfBodyName("obstacle_0"), -1);
  EXPECT_EQ(ObjectIndexOfBodyName(nullptr), -1);
  const twin::ModelPtr m = twin::LoadMjcfString(kBoxesXml);
  const std::vector<std::uint16_t> labels = BodyObjectLabels(*m);
  EXPECT_EQ(labels[0], 0);
  EXPECT_EQ(labels[mj_name2id(m.get(), mjOBJ_BODY, "panda_link0")], 0);
  EXPECT_EQ(labels[mj_name2id(m.get(), mjOBJ_BODY, "obj_0")], 1);
  EXPECT_EQ(labels[mj_name2id(m.get(), mjOBJ_BODY, "obj_1_lid")], 2);
  EXPECT_EQ(labels[mj_name2id(m.get(), mjOBJ_BODY, "obj_2")], 3);
  EXPECT_EQ(labels[mj_name2id(m.get(), mjOBJ_BODY, "obstacle_0")], 0);
}

TEST_F(SegmentationTest, LabelsMatchObjectsAtKnownPlaces) {
  SKIP_WITHOUT_EGL();
  OffscreenRenderer renderer(*model_, 640, 480);
  const CameraView view = CameraView::Fixed(*model_, "top");
  const cv::Mat labels = renderer.RenderSegmentation(*data_, view);
  ASSERT_EQ(labels.type(), CV_16UC1);
  ASSERT_EQ(labels.cols, 640);
  ASSERT_EQ(labels.rows, 480);
  const CameraIntrinsics k = renderer.Intrinsics(view);
  const Eigen::Isometry3d X_WC = renderer.Pose(*data_, view);

  // Pixel count and centroid per label; only 0..3 may occur.
  std::array<double, 4> count{}, sum_u{}, sum_v{};
  std::set<int> seen;
  for (int v = 0; v < labels.rows; ++v) {
    for (int u = 0; u < labels.cols; ++u) {
      const int label = labels.at<std::uint16_t>(v, u);
      seen.insert(label);
      ASSERT_LE(label, 3) << "at (" << u << ", " << v << ")";
      count[label] += 1;
      sum_u[label] += u;
      sum_v[label] += v;
    }
  }
  EXPECT_EQ(seen, (std::set<int>{0, 1, 2, 3}));
  for (int i = 0; i < 3; ++i) {
    // The centroid of label i + 1 is the projection of the box's top-face centre.
    const Eigen::Vector3d top_W(kCentre_W_m[i][0], kCentre_W_m[i][1], kCentre_W_m[i][2] + kHalfZ_m);
    double z_m = 0.0;
    const Eigen::Vector2d uv = ProjectToPixel(k, X_WC, top_W, &z_m);
    ASSERT_GT(count[i + 1], 0.0);
    EXPECT_NEAR(sum_u[i + 1] / count[i + 1], uv.x(), 0.75) << "object " << i;
    EXPECT_NEAR(sum_v[i + 1] / count[i + 1], uv.y(), 0.75) << "object " << i;
    // Its area is the top face's projected area (within 10 %: edges and the thin sides).
    const double area_px = (2.0 * kHalfXY_m[i][0] * k.fx_px / z_m) * (2.0 * kHalfXY_m[i][1] * k.fy_px / z_m);
    EXPECT_NEAR(count[i + 1], area_px, 0.1 * area_px) << "object " << i;
  }

  // The child body's lid (on top of obj_1) carries obj_1's label.
  const Eigen::Vector2d lid = ProjectToPixel(k, X_WC, Eigen::Vector3d(-0.10, -0.15, 0.014));
  EXPECT_EQ(labels.at<std::uint16_t>(static_cast<int>(lid.y() + 0.5), static_cast<int>(lid.x() + 0.5)), 2);
  // Robot, table and obstacle pixels are 0.
  for (const Eigen::Vector3d& p_W : {Eigen::Vector3d(-0.3, 0.0, 0.2), Eigen::Vector3d(0.3, 0.25, 0.0),
                                     Eigen::Vector3d(-0.25, 0.2, 0.0), Eigen::Vector3d(0.2, -0.2, 0.02)}) {
    const Eigen::Vector2d uv = ProjectToPixel(k, X_WC, p_W);
    EXPECT_EQ(labels.at<std::uint16_t>(static_cast<int>(uv.y() + 0.5), static_cast<int>(uv.x() + 0.5)), 0)
        << p_W.transpose();
  }
}

TEST_F(SegmentationTest, RenderAllAgreesWithSinglePasses) {
  SKIP_WITHOUT_EGL();
  RendererOptions options;
  options.msaa_samples = 4;
  OffscreenRenderer renderer(*model_, 320, 240, options);
  const CameraView view = CameraView::Fixed(*model_, "top");
  const RenderedImages all = renderer.RenderAll(*data_, view);
  const cv::Mat labels = renderer.RenderSegmentation(*data_, view);
  const cv::Mat depth = renderer.RenderDepth(*data_, view);
  EXPECT_EQ(cv::countNonZero(all.labels != labels), 0);
  EXPECT_EQ(cv::countNonZero(all.depth_m != depth), 0);
  // Colour pass: obj_0 is red beside its grey site marker (decor shows in colour only), and the image is BGR.
  const Eigen::Vector2d uv =
      ProjectToPixel(renderer.Intrinsics(view), renderer.Pose(*data_, view), Eigen::Vector3d(0.18, 0.10, 0.01));
  const cv::Vec3b bgr = all.rgb.at<cv::Vec3b>(static_cast<int>(uv.y() + 0.5), static_cast<int>(uv.x() + 0.5));
  EXPECT_GT(bgr[2], bgr[0] + 60) << bgr;
  EXPECT_GT(bgr[2], bgr[1] + 60) << bgr;
}

}  // namespace
}  // namespace twinpick::render
