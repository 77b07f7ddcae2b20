#include "twin/uncertainty_model.h"

#include <algorithm>
#include <cmath>
#include <fstream>
#include <random>

#include "common/input_error.h"
#include "twin/scene_random.h"

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// The fields, their members and allowed ranges, in file order.
struct Field {
  const char* name;
  double UncertaintyModel::*member;
  double lo, hi;
  bool lo_open;
};
const std::vector<Field>& Fields() {
  static const std::vector<Field> fields = {
      {"object_position_sigma_m", &UncertaintyModel::object_position_sigma_m, 0.0, 0.05, false},
      {"object_yaw_sigma_deg", &UncertaintyModel::object_yaw_sigma_deg, 0.0, 45.0, false},
      {"object_tilt_sigma_deg", &UncertaintyModel::object_tilt_sigma_deg, 0.0, 15.0, false},
      {"object_mass_rel_sigma", &UncertaintyModel::object_mass_rel_sigma, 0.0, 1.0, false},
      {"object_friction_min", &UncertaintyModel::object_friction_min, 0.0, 2.0, true},
      {"object_friction_max", &UncertaintyModel::object_friction_max, 0.0, 2.0, true},
      {"pad_friction_rel_min", &UncertaintyModel::pad_friction_rel_min, 0.1, 3.0, false},
      {"pad_friction_rel_max", &UncertaintyModel::pad_friction_rel_max, 0.1, 3.0, false},
      {"camera_offset_sigma_m", &UncertaintyModel::camera_offset_sigma_m, 0.0, 0.05, false},
      {"gripper_close_delay_max_s", &UncertaintyModel::gripper_close_delay_max_s, 0.0, 1.0, false},
      {"servo_gain_rel_sigma", &UncertaintyModel::servo_gain_rel_sigma, 0.0, 0.5, false},
      {"joint_offset_sigma_rad", &UncertaintyModel::joint_offset_sigma_rad, 0.0, 0.05, false},
  };
  return fields;
}

std::string Range(const Field& f) {
  return std::string(f.lo_open ? "(" : "[") + std::to_string(f.lo).substr(0, 6) + ", " + std::to_string(f.hi).substr(0, 6) + "]";
}

// SplitMix64: a well-mixed 64-bit seed for trial `trial` of run `seed`.
std::uint64_t MixSeed(std::uint64_t seed, int trial) {
  return MixBits64(seed + 0x9E3779B97F4A7C15ull * (static_cast<std::uint64_t>(trial) + 1));
}

}  // namespace

void UncertaintyModel::Validate(const std::string& source) const {
  for (const Field& f : Fields()) {
    const double v = this->*f.member;
    const bool ok = std::isfinite(v) && (f.lo_open ? v > f.lo : v >= f.lo) && v <= f.hi;
    if (!ok) throw InputError(source, f.name, std::to_string(v) + " outside " + Range(f));
  }
  if (object_friction_min > object_friction_max)
    throw InputError(source, "object_friction_min", "must be <= object_friction_max");
  if (pad_friction_rel_min > pad_friction_rel_max)
    throw InputError(source, "pad_friction_rel_min", "must be <= pad_friction_rel_max");
}

UncertaintyModel LoadUncertaintyModel(const std::string& path) {
  UncertaintyModel model;
  if (path.empty()) return model;
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "cannot read the uncertainty file");
  nlohmann::json j;
  try {
    j = nlohmann::json::parse(in);
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("not valid JSON: ") + e.what());
  }
  if (!j.is_object()) throw InputError(path, "", "must be a JSON object of uncertainty fields (docs/validation.md)");
  for (const auto& [key, value] : j.items()) {
    if (key == "schema" || key == "comment") continue;
    const auto it = std::find_if(Fields().begin(), Fields().end(), [&](const Field& f) { return key == f.name; });
    if (it == Fields().end()) throw InputError(path, key, "unknown field (docs/validation.md lists the fields)");
    if (!value.is_number()) throw InputError(path, key, "must be a number in " + Range(*it));
    model.*(it->member) = value.get<double>();
  }
  model.Validate(path);
  return model;
}

nlohmann::json ToJson(const UncertaintyModel& model) {
  nlohmann::json j = nlohmann::json::object();
  for (const Field& f : Fields()) j[f.name] = model.*f.member;
  return j;
}

Perturbation SamplePerturbation(const UncertaintyModel& model, std::uint64_t seed, int trial) {
  std::mt19937_64 rng(MixSeed(seed, trial));
  std::normal_distribution<double> normal(0.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto uniform = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  Perturbation p;
  // Draws in a fixed order: a field added later goes at the end.
  p.object_shift_W_m = model.object_position_sigma_m * Eigen::Vector2d(normal(rng), normal(rng));
  p.object_yaw_rad = model.object_yaw_sigma_deg * kPi / 180.0 * normal(rng);
  const double axis_angle = uniform(0.0, 2.0 * kPi);
  p.object_tilt_axis_W = Eigen::Vector2d(std::cos(axis_angle), std::sin(axis_angle));
  p.object_tilt_rad = std::abs(model.object_tilt_sigma_deg * kPi / 180.0 * normal(rng));
  p.object_mass_scale = std::clamp(1.0 + model.object_mass_rel_sigma * normal(rng), 0.3, 3.0);
  p.object_friction = uniform(model.object_friction_min, model.object_friction_max);
  p.pad_friction_scale = uniform(model.pad_friction_rel_min, model.pad_friction_rel_max);
  p.camera_shift_W_m = model.camera_offset_sigma_m * Eigen::Vector2d(normal(rng), normal(rng));
  p.gripper_delay_s = uniform(0.0, model.gripper_close_delay_max_s);
  for (double& g : p.servo_gain_scale) g = std::clamp(1.0 + model.servo_gain_rel_sigma * normal(rng), 0.5, 1.5);
  for (double& q : p.joint_offset_rad) q = model.joint_offset_sigma_rad * normal(rng);
  return p;
}

std::vector<PerturbationFeature> PerturbationFeatures(const Perturbation& p, const Eigen::Vector2d& radial_W) {
  const Eigen::Vector2d r = radial_W.norm() > 1e-9 ? radial_W.normalized() : Eigen::Vector2d::UnitX();
  const Eigen::Vector2d side(-r.y(), r.x());
  const Eigen::Vector2d shift = p.object_shift_W_m + p.camera_shift_W_m;
  double gain = 0.0, offset = 0.0;
  for (int j = 0; j < 7; ++j) {
    if (std::abs(p.servo_gain_scale[j] - 1.0) > std::abs(gain)) gain = p.servo_gain_scale[j] - 1.0;
    offset = std::max(offset, std::abs(p.joint_offset_rad[j]));
  }
  return {{"object displaced from where it was seen (any direction)", "mm", 1e3 * shift.norm()},
          {"object further from the robot than seen", "mm", 1e3 * shift.dot(r)},
          {"object to the left of where it was seen (robot's view)", "mm", 1e3 * shift.dot(side)},
          {"object turned about z (either way)", "deg", std::abs(p.object_yaw_rad) * 180.0 / kPi},
          {"object turned about z (counter-clockwise)", "deg", p.object_yaw_rad * 180.0 / kPi},
          {"object tilted", "deg", p.object_tilt_rad * 180.0 / kPi},
          {"object mass", "x", p.object_mass_scale},
          {"object friction", "", p.object_friction},
          {"pad friction", "x", p.pad_friction_scale},
          {"gripper acts late by", "ms", 1e3 * p.gripper_delay_s},
          {"largest servo gain change", "x", 1.0 + gain},
          {"largest joint offset", "mrad", 1e3 * offset}};
}

nlohmann::json ToJson(const Perturbation& p) {
  return {{"object_shift_W_m", {p.object_shift_W_m.x(), p.object_shift_W_m.y()}},
          {"object_yaw_rad", p.object_yaw_rad},
          {"object_tilt_axis_W", {p.object_tilt_axis_W.x(), p.object_tilt_axis_W.y()}},
          {"object_tilt_rad", p.object_tilt_rad},
          {"object_mass_scale", p.object_mass_scale},
          {"object_friction", p.object_friction},
          {"pad_friction_scale", p.pad_friction_scale},
          {"camera_shift_W_m", {p.camera_shift_W_m.x(), p.camera_shift_W_m.y()}},
          {"gripper_delay_s", p.gripper_delay_s},
          {"servo_gain_scale", p.servo_gain_scale},
          {"joint_offset_rad", p.joint_offset_rad}};
}

}  // namespace twinpick::twin
