// SensorFrame -> DepthImage, and cam_pick -> PerceptionInput.
#include "workflows/validation/perception_frame.h"

#include <cstring>
#include <string>

#include "planner/perception/depth_holes.h"
#include "twin/cell_names.h"
#include "common/input_error.h"

namespace twinpick::workflows {

planner::perception::DepthImage ToDepthImage(const render::SensorFrame& frame) {
  const std::string source = "sensor frame " + frame.camera_name;
  if (frame.depth_m.type() != CV_32FC1) throw twinpick::InputError(source, "depth_m", "must be CV_32FC1 (metres)");
  if (!frame.mask.empty() && frame.mask.type() != CV_16UC1) throw twinpick::InputError(source, "mask", "must be CV_16UC1 or empty");
  if (!frame.mask.empty() && frame.mask.size() != frame.depth_m.size()) {
    throw twinpick::InputError(source, "mask", "size differs from depth_m's");
  }
  if (frame.intrinsics.width_px != frame.depth_m.cols || frame.intrinsics.height_px != frame.depth_m.rows) {
    throw twinpick::InputError(source, "intrinsics", "size " + std::to_string(frame.intrinsics.width_px) + " x " +
                                                     std::to_string(frame.intrinsics.height_px) + " differs from the image's");
  }
  planner::perception::DepthImage image;
  image.width_px = frame.depth_m.cols;
  image.height_px = frame.depth_m.rows;
  image.fx_px = frame.intrinsics.fx_px;
  image.fy_px = frame.intrinsics.fy_px;
  image.cx_px = frame.intrinsics.cx_px;
  image.cy_px = frame.intrinsics.cy_px;
  image.X_WC = frame.X_WC;
  // Row by row: the cv::Mat may have padding between rows.
  const int w = image.width_px, h = image.height_px;
  image.depth_m.resize(static_cast<std::size_t>(w) * h);
  for (int v = 0; v < h; ++v) std::memcpy(&image.depth_m[static_cast<std::size_t>(v) * w], frame.depth_m.ptr<float>(v), w * sizeof(float));
  if (!frame.mask.empty()) {
    image.mask.resize(static_cast<std::size_t>(w) * h);
    for (int v = 0; v < h; ++v) {
      std::memcpy(&image.mask[static_cast<std::size_t>(v) * w], frame.mask.ptr<std::uint16_t>(v), w * sizeof(std::uint16_t));
    }
  }
  return image;
}

planner::perception::PerceptionInput PerceiveTarget(const render::SensorFrame& frame, int target_index,
                                                    int fill_holes_px) {
  return PerceiveTarget(frame, planner::perception::FillDepthHoles(ToDepthImage(frame), fill_holes_px), target_index);
}

planner::perception::PerceptionInput PerceiveTarget(const render::SensorFrame& frame,
                                                    const planner::perception::DepthImage& image, int target_index) {
  for (const render::ObjectPose& pose : frame.objects) {
    if (pose.index != target_index) continue;
    return planner::perception::BuildPerceptionInput(image, target_index, pose.p_WO_m, kTableTopZ_m);
  }
  throw twinpick::InputError("sensor frame " + frame.camera_name, "target_index",
                         "no body obj_" + std::to_string(target_index) + " among the frame's " +
                             std::to_string(frame.objects.size()) + " object(s)");
}

planner::perception::PerceptionInput PerceiveTarget(render::OffscreenRenderer& renderer, const mjModel& m,
                                                    const mjData& d, int target_index) {
  const std::string body = twin::names::kObjectBodyPrefix + std::to_string(target_index);
  if (target_index < 0 || mj_name2id(&m, mjOBJ_BODY, body.c_str()) < 0) {
    throw twinpick::InputError("scene model", "target_index", "no body " + body);
  }
  const render::SensorFrame frame = render::CaptureSensorFrame(renderer, d, twin::names::kPickCamera);
  return PerceiveTarget(frame, target_index);
}

}  // namespace twinpick::workflows
