#pragma once
// How far a real cell may be from its twin (issue 14, docs/validation.md "Uncertainty"): one
// JSON file per cell gives the spread of the target object's pose, mass and friction, the pads'
// friction, the camera extrinsics, the gripper's close timing, the servo gains and the joint
// offsets. SamplePerturbation draws one perturbed cell from it, from (seed, trial) alone, so a
// Monte Carlo run gives the same trials whatever the thread count.
#include <array>
#include <cstdint>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

namespace twinpick::twin {

// Defaults from FACTS §10 (object pose from depth + pose estimation: a few mm, a few degrees;
// hand-eye calibration 1-5 mm; household friction against rubber 0.4-1.0; catalogue masses
// +-20 %; gripper timing tens of ms; Panda repeatability +-0.1 mm).
struct UncertaintyModel {
  double object_position_sigma_m = 0.003;  // target's horizontal position, per axis (Gaussian), [0, 0.05]
  double object_yaw_sigma_deg = 3.0;       // about world z (Gaussian), [0, 45]
  double object_tilt_sigma_deg = 1.0;      // about a random horizontal axis (|Gaussian|), [0, 15]
  double object_mass_rel_sigma = 0.2;      // mass x (1 + N(0, s)), clipped to [0.3, 3], [0, 1]
  double object_friction_min = 0.4;        // sliding friction, uniform in [min, max], (0, 2]
  double object_friction_max = 1.0;
  double pad_friction_rel_min = 0.8;       // pad friction x uniform [min, max], [0.1, 3]
  double pad_friction_rel_max = 1.2;
  double camera_offset_sigma_m = 0.002;    // hand-eye calibration: every object shifted together, per horizontal axis, [0, 0.05]
  double gripper_close_delay_max_s = 0.05; // the close and open commands act late by uniform [0, max], [0, 1]
  double servo_gain_rel_sigma = 0.05;      // each joint's kp and kv x (1 + N(0, s)), clipped to [0.5, 1.5], [0, 0.5]
  double joint_offset_sigma_rad = 0.0005;  // each joint's zero offset (calibration), Gaussian, [0, 0.05]

  void Validate(const std::string& source) const;  // InputError(source, field, allowed range)
};

// The defaults, or a file: a JSON object of the fields above (any subset; the rest keep their
// defaults). InputError naming the file, the field and the allowed range for a bad value, an
// unknown field or a malformed file.
UncertaintyModel LoadUncertaintyModel(const std::string& path);
nlohmann::json ToJson(const UncertaintyModel& model);

// One perturbed cell.
struct Perturbation {
  Eigen::Vector2d object_shift_W_m = Eigen::Vector2d::Zero();  // target, world x/y
  double object_yaw_rad = 0.0;
  Eigen::Vector2d object_tilt_axis_W = Eigen::Vector2d::UnitX();  // horizontal unit axis
  double object_tilt_rad = 0.0;
  double object_mass_scale = 1.0;
  double object_friction = -1.0;         // < 0: the object's own
  double pad_friction_scale = 1.0;
  Eigen::Vector2d camera_shift_W_m = Eigen::Vector2d::Zero();  // every object, world x/y
  double gripper_delay_s = 0.0;
  std::array<double, 7> servo_gain_scale{1, 1, 1, 1, 1, 1, 1};
  std::array<double, 7> joint_offset_rad{};
};

// Trial `trial` of a run seeded with `seed` (independent of every other trial).
Perturbation SamplePerturbation(const UncertaintyModel& model, std::uint64_t seed, int trial);

// The perturbation as named scalars for the influence analysis, with units: the target's
// total shift (object + camera) split into "further from the robot" (along the robot base ->
// object direction, radial_W) and "sideways", the yaw, the tilt, mass, frictions, delay, and
// the largest servo gain change and joint offset.
struct PerturbationFeature {
  std::string name;   // e.g. "object further from the robot than seen"
  std::string unit;   // "mm", "deg", "x", "", "ms"
  double value = 0.0;
};
std::vector<PerturbationFeature> PerturbationFeatures(const Perturbation& p, const Eigen::Vector2d& radial_W);

nlohmann::json ToJson(const Perturbation& p);

}  // namespace twinpick::twin
