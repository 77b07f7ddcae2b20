#pragma once
// What the robot's sensors report of a twin state (issue 10): the twin renders cam_pick, applies
// the depth-camera noise model (twin/render/depth_noise.h), keeps only the target's mask (as a
// segmentation network would give it: 1 = target, 0 = anything else) and reports the target pose
// through a pose estimator's error (twin/pose_estimate.h). The result is everything a perception
// planner's request may hold besides the static cell; ground truth stays here, in the twin.
#include <cstdint>
#include <string>
#include <vector>

#include <mujoco/mujoco.h>

#include "planner/pickplace/pick_place_planner.h"
#include "twin/pose_estimate.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"
#include "twin/static_cell.h"

namespace twinpick::workflows {

struct SensorSettings {
  std::string depth_noise = "none";              // render::DepthNoiseByName: none, kinect, d435
  twin::PoseErrorModel pose_error{0.0, 0.0, 0.0};
  std::uint64_t seed = 0;                        // mixed with the scene state into each capture's seed
  // "depth <model>, pose error <mm>,<deg>,<deg> (sigma: position mm, yaw deg, tilt deg)".
  std::string Describe() const;
  void Validate() const;                         // InputError("--depth-noise", ...) for an unknown model
};

struct SensorCapture {
  std::vector<planner::perception::DepthImage> frames;  // cam_pick; mask 1 = target, 0 = other
  planner::pickplace::TargetPoseEstimate target;
  // The same noisy cam_pick frame with every object's label (an instance segmentation, as a
  // frames folder holds it; for the perceived twin) and the target's label in it.
  render::SensorFrame labelled_frame;
  std::uint16_t target_label = 1;
};

// Captures object target_index of scene (its descriptor gives the estimator's upright axis) in
// state d of model m (after mj_forward) with renderer. Seed: settings.seed mixed with the
// scene's seed, the number of objects and the target (deterministic for one state).
SensorCapture CaptureSensors(render::OffscreenRenderer& renderer, const mjModel& m, const mjData& d,
                             const twin::Scene& scene, int target_index, const SensorSettings& settings);

// A frame whose mask keeps only label (-> 1); every other pixel 0.
planner::perception::DepthImage TargetOnlyImage(const render::SensorFrame& frame, int label);

// The static cell of a scene's layout (scenario, obstacles), compiled once per process and layout.
const twin::StaticCell& CachedStaticCell(const twin::Scene& scene);
const twin::StaticCell& CachedStaticCell(int scenario);

}  // namespace twinpick::workflows
