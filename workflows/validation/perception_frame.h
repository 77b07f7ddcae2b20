#pragma once
// From the twin's sensor frames to the planner's perception input: a render::SensorFrame (OpenCV
// images) becomes a plain perception::DepthImage, and PerceiveTarget renders cam_pick and builds
// the two TSDF volumes + the target cloud around a scene object.
#include <mujoco/mujoco.h>

#include "planner/perception/tsdf.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"

namespace twinpick::workflows {

inline constexpr double kTableTopZ_m = 0.0;  // the cell's table top (mjcf/cell.xml)

// Exact copy of depth (CV_32FC1, m) and mask (CV_16UC1; an empty cv::Mat gives an empty mask),
// intrinsics and X_WC (OpenCV frame). Throws twinpick::InputError for other image types or sizes.
planner::perception::DepthImage ToDepthImage(const render::SensorFrame& frame);

// The perception input for object target_index of frame (mask label target_index + 1), the cube
// around the object's ground-truth pose position (frame.objects), after filling depth holes
// within fill_holes_px (planner/perception/depth_holes.h; 0 = none). Throws twinpick::InputError when
// the frame has no such object or no mask.
planner::perception::PerceptionInput PerceiveTarget(const render::SensorFrame& frame, int target_index,
                                                    int fill_holes_px = 0);
// The same from image, the frame's depth as the caller already prepared it (e.g. hole-filled once
// for several uses); the cube's position and the errors as above.
planner::perception::PerceptionInput PerceiveTarget(const render::SensorFrame& frame,
                                                    const planner::perception::DepthImage& image, int target_index);

// Renders cam_pick (the top-down depth camera) with renderer from d (after mj_forward; m is the
// renderer's model) and builds the input for body "obj_<target_index>". Use a 640 x 480 renderer
// for the VGN intrinsics (f = 540 px).
planner::perception::PerceptionInput PerceiveTarget(render::OffscreenRenderer& renderer, const mjModel& m,
                                                    const mjData& d, int target_index);

}  // namespace twinpick::workflows
