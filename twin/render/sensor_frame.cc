#include "twin/render/sensor_frame.h"

#include <algorithm>

#include "twin/render/object_labels.h"

namespace twinpick::render {

Eigen::Isometry3d ObjectPose::X_WO() const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = q_WO.normalized().toRotationMatrix();
  X.translation() = p_WO_m;
  return X;
}

std::vector<Eigen::Vector3d> SensorFrame::ObjectPointsWorld(int object_index) const {
  return BackProjectToWorld(depth_m, intrinsics, X_WC, mask, static_cast<unsigned short>(object_index + 1));
}

std::vector<ObjectPose> ReadObjectPoses(const mjModel& m, const mjData& d) {
  std::vector<ObjectPose> poses;
  for (int b = 1; b < m.nbody; ++b) {
    const char* name = mj_id2name(&m, mjOBJ_BODY, b);
    const int index = ObjectIndexOfBodyName(name);
    if (index < 0) continue;
    ObjectPose pose;
    pose.index = index;
    pose.body_id = b;
    pose.body_name = name;
    pose.p_WO_m = Eigen::Vector3d(d.xpos[3 * b], d.xpos[3 * b + 1], d.xpos[3 * b + 2]);
    pose.q_WO = Eigen::Quaterniond(d.xquat[4 * b], d.xquat[4 * b + 1], d.xquat[4 * b + 2], d.xquat[4 * b + 3]);
    poses.push_back(pose);
  }
  std::sort(poses.begin(), poses.end(), [](const ObjectPose& a, const ObjectPose& b) { return a.index < b.index; });
  return poses;
}

SensorFrame CaptureSensorFrame(OffscreenRenderer& renderer, const mjData& d, const std::string& camera_name) {
  const mjModel& m = renderer.Model();
  const CameraView view = CameraView::Fixed(m, camera_name);
  RenderedImages images = renderer.RenderAll(d, view);
  SensorFrame frame;
  frame.camera_name = camera_name;
  frame.time_s = d.time;
  frame.rgb = std::move(images.rgb);
  frame.depth_m = std::move(images.depth_m);
  frame.mask = std::move(images.labels);
  frame.intrinsics = renderer.Intrinsics(view);
  frame.X_WC = renderer.Pose(d, view);
  frame.objects = ReadObjectPoses(m, d);
  return frame;
}

}  // namespace twinpick::render
