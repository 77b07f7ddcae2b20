// The twin's sensors: noisy cam_pick, the target's mask, the pose estimate (sensor_capture.h).
#include "workflows/validation/sensor_capture.h"

#include <map>
#include <memory>
#include <mutex>
#include <sstream>

#include "workflows/validation/perception_frame.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/render/depth_noise.h"

namespace twinpick::workflows {

std::string SensorSettings::Describe() const {
  return "depth " + depth_noise + ", pose error " + pose_error.ToString() + " (sigma: position mm, yaw deg, tilt deg)";
}

void SensorSettings::Validate() const { render::DepthNoiseByName(depth_noise); }

planner::perception::DepthImage TargetOnlyImage(const render::SensorFrame& frame, int label) {
  planner::perception::DepthImage image = ToDepthImage(frame);
  if (image.mask.empty()) throw twinpick::InputError("sensor frame " + frame.camera_name, "mask", "the frame has no mask");
  for (std::uint16_t& l : image.mask) l = (l == label) ? 1 : 0;
  return image;
}

SensorCapture CaptureSensors(render::OffscreenRenderer& renderer, const mjModel& m, const mjData& d,
                             const twin::Scene& scene, int target_index, const SensorSettings& settings) {
  if (target_index < 0 || target_index >= static_cast<int>(scene.objects.size()))
    throw twinpick::InputError("scene", "target_object", "must index one of the scene's objects");
  // One seed per state: the settings', the scene's, how many objects are left, the target.
  const std::uint64_t seed = settings.seed * 0x9e3779b97f4a7c15ULL ^ (scene.seed << 8) ^
                             (static_cast<std::uint64_t>(scene.objects.size()) << 4) ^
                             static_cast<std::uint64_t>(target_index);
  SensorCapture out;
  render::SensorFrame frame = render::CaptureSensorFrame(renderer, d, twin::names::kPickCamera);
  const render::DepthNoiseModel noise = render::DepthNoiseByName(settings.depth_noise);
  render::ApplyDepthNoise(noise, seed, frame.intrinsics.fx_px, &frame.depth_m, &frame.mask);
  out.frames.push_back(TargetOnlyImage(frame, target_index + 1));
  // The pose estimate of the target body (true pose from the twin, estimator error added).
  const std::string body = twin::names::kObjectBodyPrefix + std::to_string(target_index);
  const int b = mj_name2id(&m, mjOBJ_BODY, body.c_str());
  if (b < 0) throw twinpick::InputError("scene model", "target_object", "no body " + body);
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  X_WO.translation() = Eigen::Vector3d(d.xpos[3 * b], d.xpos[3 * b + 1], d.xpos[3 * b + 2]);
  X_WO.linear() = Eigen::Quaterniond(d.xquat[4 * b], d.xquat[4 * b + 1], d.xquat[4 * b + 2], d.xquat[4 * b + 3])
                      .toRotationMatrix();
  out.target.X_WO = twin::EstimatePose(X_WO, settings.pose_error, seed);
  out.target.upright_axis_O = scene.objects[static_cast<size_t>(target_index)].descriptor.upright_axis_O;
  frame.objects.clear();  // ground-truth poses stay in the twin
  frame.rgb = cv::Mat();
  out.labelled_frame = std::move(frame);
  out.target_label = static_cast<std::uint16_t>(target_index + 1);
  return out;
}

const twin::StaticCell& CachedStaticCell(const twin::Scene& scene) {
  static std::mutex mutex;
  static std::map<std::string, std::unique_ptr<twin::StaticCell>> cache;
  // Key: the scenario and every obstacle's box.
  std::ostringstream key;
  key.precision(9);
  key << scene.scenario;
  for (const twin::Obstacle& o : scene.obstacles)
    key << ";" << o.p_W_m.transpose() << "," << o.half_size_m.transpose();
  std::lock_guard<std::mutex> lock(mutex);
  auto it = cache.find(key.str());
  if (it == cache.end())
    it = cache.emplace(key.str(), std::make_unique<twin::StaticCell>(
                                      twin::MakeStaticCell(scene.scenario, scene.obstacles, twin::MjcfDir()))).first;
  return *it->second;
}

const twin::StaticCell& CachedStaticCell(int scenario) {
  twin::Scene layout;
  layout.scenario = scenario;
  layout.obstacles = twin::ScenarioObstacles(scenario);
  return CachedStaticCell(layout);
}

}  // namespace twinpick::workflows
