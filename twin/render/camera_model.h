#pragma once
// Pinhole model of a MuJoCo camera in the OpenCV convention (x right, y down, z forward),
// and the projections between pixels, depth images and world points. No GL needed.
//
// Pixel convention: pixel (u, v) = (column, row) of a top-down image, its centre at integer
// coordinates (OpenCV). MuJoCo renders pixel u's centre at u + 0.5 of a [0, W] image plane,
// so the principal point of a centred frustum is (W/2 - 0.5, H/2 - 0.5).
// Frame conversion: MuJoCo's camera frame has x right, y up and looks along -z; the OpenCV
// camera frame is R_WC_cv = R_WC_mj * diag(1, -1, -1) with the same origin.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>
#include <opencv2/core.hpp>

namespace twinpick::render {

// Intrinsics of a pinhole camera, in pixels.
struct CameraIntrinsics {
  int width_px = 0;
  int height_px = 0;
  double fx_px = 0.0;
  double fy_px = 0.0;
  double cx_px = 0.0;
  double cy_px = 0.0;

  Eigen::Matrix3d K() const;
};

// Which viewpoint to render: a camera of the model (mjCAMERA_FIXED) or MuJoCo's free camera.
struct CameraView {
  int fixed_camera_id = -1;                  // >= 0: model camera id; -1: the free camera below
  Eigen::Vector3d lookat_W_m{0.0, 0.0, 0.0};  // free camera: point looked at (world, m)
  double distance_m = 1.5;                   // free camera: distance from lookat
  double azimuth_deg = 90.0;                 // free camera: MuJoCo azimuth (deg)
  double elevation_deg = -45.0;              // free camera: MuJoCo elevation (deg, < 0 looks down)

  // The model camera called name; throws twinpick::InputError("<model>", "camera", ...) if absent.
  static CameraView Fixed(const mjModel& m, const std::string& name);
  // The model camera with this id; throws twinpick::InputError if out of [0, m.ncam).
  static CameraView Fixed(const mjModel& m, int camera_id);
  static CameraView Free(const Eigen::Vector3d& lookat_W_m, double distance_m, double azimuth_deg,
                         double elevation_deg);
  bool IsFixed() const { return fixed_camera_id >= 0; }
};

// Intrinsics for rendering view at width x height: fy = (H/2) / tan(fovy/2), fx = fy (MuJoCo
// sets the frustum width from the viewport's aspect ratio), principal point at the centre.
// fovy: m.cam_fovy for a fixed camera, m.vis.global.fovy for the free camera.
CameraIntrinsics ViewIntrinsics(const mjModel& m, const CameraView& view, int width_px, int height_px);

// Camera pose in world, OpenCV camera frame (X_WC maps camera-frame points to world). A fixed
// camera reads d.cam_xpos / d.cam_xmat (needs mj_kinematics or mj_forward on d); the free
// camera follows MuJoCo's azimuth / elevation / distance about lookat.
Eigen::Isometry3d ViewPose(const mjModel& m, const mjData& d, const CameraView& view);

// Depth buffer value d in [0, 1] (as mjr_readPixels returns it) -> distance along the optical
// axis in metres: near / (1 - d (1 - near / far)), near = znear * extent, far = zfar * extent.
double DepthBufferToMetres(double d, double near_m, double far_m);

// Pixel (u, v) of the point p_W (world, m); z_C_m receives its depth along the optical axis.
Eigen::Vector2d ProjectToPixel(const CameraIntrinsics& k, const Eigen::Isometry3d& X_WC,
                               const Eigen::Vector3d& p_W_m, double* z_C_m = nullptr);

// World points (m) of every pixel with depth > 0 (CV_32FC1, metres along the optical axis).
// With a CV_16UC1 mask, only pixels whose label equals label are kept.
std::vector<Eigen::Vector3d> BackProjectToWorld(const cv::Mat& depth_m, const CameraIntrinsics& k,
                                                const Eigen::Isometry3d& X_WC, const cv::Mat& mask = cv::Mat(),
                                                unsigned short label = 0);

}  // namespace twinpick::render
