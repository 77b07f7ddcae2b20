#pragma once
// One observation of the cell from a depth camera: images, camera model and the ground-truth
// object poses at the same instant.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

#include "twin/render/camera_model.h"
#include "twin/render/offscreen_renderer.h"

namespace twinpick::render {

// Ground-truth pose of scene object i (body "obj_<i>"), read from mjData.
struct ObjectPose {
  int index = -1;          // i of "obj_<i>"; its mask label is i + 1
  int body_id = -1;
  std::string body_name;
  Eigen::Vector3d p_WO_m = Eigen::Vector3d::Zero();            // d.xpos (body frame origin, world, m)
  Eigen::Quaterniond q_WO = Eigen::Quaterniond::Identity();    // d.xquat (w, x, y, z)
  Eigen::Isometry3d X_WO() const;
};

struct SensorFrame {
  std::string camera_name;
  double time_s = 0.0;        // d.time at capture
  cv::Mat rgb;                // H x W CV_8UC3 BGR, rows top-down
  cv::Mat depth_m;            // H x W CV_32FC1, metres along the optical axis, 0 = no return
  cv::Mat mask;               // H x W CV_16UC1, 0 = not an object, i + 1 = object i
  CameraIntrinsics intrinsics;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();  // camera in world, OpenCV frame
  std::vector<ObjectPose> objects;  // sorted by index

  // Object points (world, m) of label i + 1 back-projected from depth_m.
  std::vector<Eigen::Vector3d> ObjectPointsWorld(int object_index) const;
};

// Poses of every body "obj_<i>" (not their children), sorted by i.
std::vector<ObjectPose> ReadObjectPoses(const mjModel& m, const mjData& d);

// Render RGB, depth and mask from the model camera camera_name (InputError if absent) and read
// the object poses. d must be after mj_forward.
SensorFrame CaptureSensorFrame(OffscreenRenderer& renderer, const mjData& d, const std::string& camera_name);

}  // namespace twinpick::render
