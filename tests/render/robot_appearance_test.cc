// The robot drawn with its visual meshes (issue 16): a drawing model with the same bodies,
// joints and geoms as the physics model; colour frames change where the robot is, the sensor
// images (depth, labels) do not change at all.
#include <gtest/gtest.h>

#include <cstdlib>
#include <iostream>
#include <string>

#include <opencv2/core.hpp>
#include <opencv2/imgproc.hpp>

#include "tests/render/skip_without_egl.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "twin/object_catalog.h"
#include "twin/render/frame_io.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/robot_appearance.h"
#include "twin/render/video_writer.h"
#include "twin/robot_visual_meshes.h"
#include "twin/scene.h"

namespace twinpick::render {
namespace {

twin::Scene TestScene() {
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  return twin::GenerateScene(1, 1, catalog, twin::MjcfDir());
}

TEST(RobotAppearance, DrawingModelHasThePhysicsModelsBodiesJointsAndGeoms) {
  const twin::Scene scene = TestScene();
  const twin::ModelPtr physics = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::ModelPtr drawing = LoadSceneDrawingModel(scene, twin::MjcfDir());
  EXPECT_EQ(drawing->nq, physics->nq);
  EXPECT_EQ(drawing->nv, physics->nv);
  EXPECT_EQ(drawing->nbody, physics->nbody);
  EXPECT_EQ(drawing->ngeom, physics->ngeom);
  EXPECT_EQ(drawing->nmesh, physics->nmesh + static_cast<int>(twin::RobotVisualParts().size()));
  for (int g = 0; g < physics->ngeom; ++g) {
    EXPECT_EQ(drawing->geom_type[g], physics->geom_type[g]);
    EXPECT_EQ(drawing->geom_bodyid[g], physics->geom_bodyid[g]);
  }
  // Building it does not touch the physics model's identity.
  EXPECT_EQ(twin::ModelHash(*physics), twin::ModelHash(*twin::LoadSceneModel(scene, twin::MjcfDir())));
}

TEST(RobotAppearance, ChangesColourWhereTheRobotIsAndLeavesSensorImagesAlone) {
  SKIP_WITHOUT_EGL();
  const twin::Scene scene = TestScene();
  const twin::ModelPtr m = LoadSceneDrawingModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*m);
  twin::DataPtr d = twin::MakeData(*m);
  twin::SetReadyPose(*m, *d, idx);
  RobotAppearance look(*m);
  RendererOptions with;
  with.decorate_color = [&look](const mjData& dd, mjvScene& s) { look.Decorate(dd, s); };
  OffscreenRenderer plain(*m, 320, 240), drawn(*m, 320, 240, with);
  const CameraView view = CameraView::Fixed(*m, "cam_overview");
  const cv::Mat a = plain.RenderRgb(*d, view), b = drawn.RenderRgb(*d, view);
  // The robot's pixels (labels are 0 there, so use the difference itself): a visible change.
  cv::Mat diff, gray;
  cv::absdiff(a, b, diff);
  cv::extractChannel(diff, gray, 1);
  EXPECT_GT(cv::countNonZero(gray > 30), 300) << "the visual meshes did not change the picture";
  EXPECT_LT(cv::countNonZero(gray > 30), 320 * 240 / 3) << "more changed than the robot covers";
  // The meshes sit where the collision geoms are: robot silhouettes (vs a render without the
  // robot) overlap by IoU > 0.7 (a mesh drawn at a wrong pose or the wrong mesh fails this).
  RendererOptions hide;
  hide.decorate_color = [&](const mjData&, mjvScene& s) {
    int kept = 0;
    for (int i = 0; i < s.ngeom; ++i)
      if (!(s.geoms[i].objtype == mjOBJ_GEOM && idx.IsRobotBody(*m, m->geom_bodyid[s.geoms[i].objid]))) s.geoms[kept++] = s.geoms[i];
    s.ngeom = kept;
  };
  OffscreenRenderer empty(*m, 320, 240, hide);
  const cv::Mat c = empty.RenderRgb(*d, view);
  const auto silhouette = [&c](const cv::Mat& img) {
    cv::Mat diff, gray;
    cv::absdiff(img, c, diff);
    cv::cvtColor(diff, gray, cv::COLOR_BGR2GRAY);
    return gray > 12;
  };
  const cv::Mat sil_collision = silhouette(a), sil_visual = silhouette(b);
  const double iou = static_cast<double>(cv::countNonZero(sil_collision & sil_visual)) /
                     std::max(1, cv::countNonZero(sil_collision | sil_visual));
  EXPECT_GT(cv::countNonZero(sil_collision), 1000);
  std::cout << "robot silhouette IoU, visual vs collision: " << iou << "\n";
  EXPECT_GT(iou, 0.7) << "visual meshes do not cover the robot's collision geoms on screen";
  // Sensor pass: byte-identical depth and labels.
  const RenderedImages sa = plain.RenderAll(*d, CameraView::Fixed(*m, "cam_pick"));
  const RenderedImages sb = drawn.RenderAll(*d, CameraView::Fixed(*m, "cam_pick"));
  EXPECT_EQ(cv::countNonZero(sa.depth_m != sb.depth_m), 0);
  EXPECT_EQ(cv::countNonZero(sa.labels != sb.labels), 0);
  // Optional look at the result: TWINPICK_WRITE_APPEARANCE=/tmp/x.png writes both side by side.
  if (const char* out = std::getenv("TWINPICK_WRITE_APPEARANCE")) {
    OffscreenRenderer big(*m, 960, 720, with);
    WriteKeyframePng(out, big.RenderRgb(*d, view));
  }
}

}  // namespace
}  // namespace twinpick::render
