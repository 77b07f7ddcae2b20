#include "twin/render/camera_model.h"

#include <cmath>
#include <cstdint>
#include <stdexcept>

#include "common/input_error.h"

namespace twinpick::render {

Eigen::Matrix3d CameraIntrinsics::K() const {
  Eigen::Matrix3d k;
  k << fx_px, 0.0, cx_px, 0.0, fy_px, cy_px, 0.0, 0.0, 1.0;
  return k;
}

CameraView CameraView::Fixed(const mjModel& m, const std::string& name) {
  const int id = mj_name2id(&m, mjOBJ_CAMERA, name.c_str());
  if (id < 0) {
    throw twinpick::InputError("<model>", "camera", "no camera named '" + name + "' (model has " +
                                                    std::to_string(m.ncam) + " cameras)");
  }
  return Fixed(m, id);
}

CameraView CameraView::Fixed(const mjModel& m, int camera_id) {
  if (camera_id < 0 || camera_id >= m.ncam) {
    throw twinpick::InputError("<model>", "camera", "camera id " + std::to_string(camera_id) +
                                                    " outside [0, " + std::to_string(m.ncam) + ")");
  }
  CameraView view;
  view.fixed_camera_id = camera_id;
  return view;
}

CameraView CameraView::Free(const Eigen::Vector3d& lookat_W_m, double distance_m, double azimuth_deg,
                            double elevation_deg) {
  CameraView view;
  view.lookat_W_m = lookat_W_m;
  view.distance_m = distance_m;
  view.azimuth_deg = azimuth_deg;
  view.elevation_deg = elevation_deg;
  return view;
}

CameraIntrinsics ViewIntrinsics(const mjModel& m, const CameraView& view, int width_px, int height_px) {
  // Vertical field of view in degrees: per camera, or the free camera's.
  const double fovy_deg = view.IsFixed() ? m.cam_fovy[view.fixed_camera_id] : m.vis.global.fovy;
  const double fovy_rad = fovy_deg * M_PI / 180.0;
  CameraIntrinsics k;
  k.width_px = width_px;
  k.height_px = height_px;
  k.fy_px = 0.5 * height_px / std::tan(0.5 * fovy_rad);
  k.fx_px = k.fy_px;
  k.cx_px = 0.5 * width_px - 0.5;
  k.cy_px = 0.5 * height_px - 0.5;
  return k;
}

Eigen::Isometry3d ViewPose(const mjModel& m, const mjData& d, const CameraView& view) {
  Eigen::Vector3d p_WC;       // camera origin in world (m)
  Eigen::Vector3d right_W;    // MuJoCo camera x
  Eigen::Vector3d up_W;       // MuJoCo camera y
  Eigen::Vector3d forward_W;  // MuJoCo camera -z
  if (view.IsFixed()) {
    // cam_xmat is row-major with the camera axes as columns.
    const int c = view.fixed_camera_id;
    const mjtNum* R = d.cam_xmat + 9 * c;
    p_WC = Eigen::Vector3d(d.cam_xpos[3 * c], d.cam_xpos[3 * c + 1], d.cam_xpos[3 * c + 2]);
    right_W = Eigen::Vector3d(R[0], R[3], R[6]);
    up_W = Eigen::Vector3d(R[1], R[4], R[7]);
    forward_W = -Eigen::Vector3d(R[2], R[5], R[8]);
  } else {
    // MuJoCo's free camera: forward from azimuth/elevation, placed distance behind lookat.
    (void)m;
    const double az = view.azimuth_deg * M_PI / 180.0;
    const double el = view.elevation_deg * M_PI / 180.0;
    forward_W = Eigen::Vector3d(std::cos(el) * std::cos(az), std::cos(el) * std::sin(az), std::sin(el));
    up_W = Eigen::Vector3d(-std::sin(el) * std::cos(az), -std::sin(el) * std::sin(az), std::cos(el));
    right_W = forward_W.cross(up_W);
    p_WC = view.lookat_W_m - view.distance_m * forward_W;
  }
  // OpenCV camera frame: x right, y down, z forward.
  Eigen::Matrix3d R_WC;
  R_WC.col(0) = right_W;
  R_WC.col(1) = -up_W;
  R_WC.col(2) = forward_W;
  Eigen::Isometry3d X_WC = Eigen::Isometry3d::Identity();
  X_WC.linear() = R_WC;
  X_WC.translation() = p_WC;
  return X_WC;
}

double DepthBufferToMetres(double d, double near_m, double far_m) {
  return near_m / (1.0 - d * (1.0 - near_m / far_m));
}

Eigen::Vector2d ProjectToPixel(const CameraIntrinsics& k, const Eigen::Isometry3d& X_WC,
                               const Eigen::Vector3d& p_W_m, double* z_C_m) {
  const Eigen::Vector3d p_C = X_WC.inverse() * p_W_m;
  if (z_C_m != nullptr) *z_C_m = p_C.z();
  return Eigen::Vector2d(k.fx_px * p_C.x() / p_C.z() + k.cx_px, k.fy_px * p_C.y() / p_C.z() + k.cy_px);
}

std::vector<Eigen::Vector3d> BackProjectToWorld(const cv::Mat& depth_m, const CameraIntrinsics& k,
                                                const Eigen::Isometry3d& X_WC, const cv::Mat& mask,
                                                unsigned short label) {
  // Inputs must match the intrinsics' image size.
  if (depth_m.type() != CV_32FC1 || depth_m.cols != k.width_px || depth_m.rows != k.height_px) {
    throw std::invalid_argument("BackProjectToWorld: depth must be CV_32FC1 of the intrinsics' size");
  }
  const bool use_mask = !mask.empty();
  if (use_mask && (mask.type() != CV_16UC1 || mask.size() != depth_m.size())) {
    throw std::invalid_argument("BackProjectToWorld: mask must be CV_16UC1 of the depth image's size");
  }
  // p_C = z ((u - cx) / fx, (v - cy) / fy, 1), then p_W = X_WC p_C.
  std::vector<Eigen::Vector3d> points_W;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* depth_row = depth_m.ptr<float>(v);
    const std::uint16_t* mask_row = use_mask ? mask.ptr<std::uint16_t>(v) : nullptr;
    for (int u = 0; u < depth_m.cols; ++u) {
      const double z = depth_row[u];
      if (!(z > 0.0)) continue;
      if (use_mask && mask_row[u] != label) continue;
      const Eigen::Vector3d p_C(z * (u - k.cx_px) / k.fx_px, z * (v - k.cy_px) / k.fy_px, z);
      points_W.push_back(X_WC * p_C);
    }
  }
  return points_W;
}

}  // namespace twinpick::render
