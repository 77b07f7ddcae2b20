#pragma once
// A camera frame on disk (issue 10): the files `twinpick scene` writes for each camera, read back
// so a frame captured on a real cell (or by the twin) can be planned without any scene file.
// docs/frames_format.md documents the format for someone bringing their own camera:
//   DIR/<cam>_depth_m.tiff   float32 metres along the optical axis, 0 = no return (or
//                            DIR/<cam>_depth_mm.png uint16 millimetres when the TIFF is absent)
//   DIR/<cam>_mask.png       uint16 (or 8-bit) labels; 0 = background
//   DIR/<cam>_camera.json    intrinsics (width_px, height_px, fx_px, fy_px, cx_px, cy_px) and
//                            X_WC (row-major 4x4, OpenCV camera frame in world)
//   DIR/target.json          the target: mask label and pose estimate
//                            {"camera": "cam_pick", "mask_label": 3,
//                             "p_WO_m": [x, y, z], "quat_WO_wxyz": [w, x, y, z],
//                             "upright_axis_O": [0, 0, 1]}   (upright_axis_O optional)
// Reading validates everything and throws twinpick::InputError naming the file, the field and the
// allowed range: missing files, a depth image of another size than the camera JSON says, a mask
// whose size differs from the depth's, NaN / infinite / negative depth, no pixel with the
// target's label, a non-rigid X_WC, a target position outside the workspace box below.
#include <cstdint>
#include <string>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/render/sensor_frame.h"

namespace twinpick::render {

// Workspace box a target position must lie in (world, m): the table in front of the robot.
inline const Eigen::Vector3d kWorkspaceMin_W_m(0.15, -0.45, -0.05);
inline const Eigen::Vector3d kWorkspaceMax_W_m(0.90, 0.45, 0.40);

struct TargetSpec {
  std::string camera = "cam_pick";
  std::uint16_t mask_label = 1;
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();       // pose estimate
  Eigen::Vector3d upright_axis_O = Eigen::Vector3d::UnitZ();
};

// The camera JSON as `twinpick scene` writes it (intrinsics, X_WC; "objects" is ignored when
// read back: ground truth is never read from a frames folder).
std::string CameraJsonText(const SensorFrame& frame);

// Writes <cam>_depth_m.tiff, <cam>_depth_mm.png, <cam>_mask.png, <cam>_rgb.png (when rgb is
// not empty) and <cam>_camera.json for frame into dir (each file atomically).
void WriteSensorFrameFiles(const SensorFrame& frame, const std::string& dir);
// Writes dir/target.json.
void WriteTargetSpec(const TargetSpec& target, const std::string& dir);

// Reads camera `camera` of dir: depth, mask, intrinsics, X_WC (rgb left empty unless present,
// objects left empty). Validates as above.
SensorFrame ReadSensorFrameFiles(const std::string& dir, const std::string& camera);
// Reads dir/target.json; validates the label (1..65535), the quaternion (finite, norm > 0;
// normalised), the position (inside the workspace box), the upright axis (finite, norm > 0).
TargetSpec ReadTargetSpec(const std::string& dir);
// Checks the target's label has at least min_pixels pixels with valid depth in frame's mask
// (InputError "<dir>/<cam>_mask.png", "mask_label", "no pixel with label N ...") otherwise.
void CheckTargetVisible(const SensorFrame& frame, const TargetSpec& target, const std::string& dir, int min_pixels = 20);

}  // namespace twinpick::render
