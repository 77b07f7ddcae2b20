#include "twin/plan_validation.h"

#include <charconv>
#include <cmath>
#include <stdexcept>

#include "twin/cell_names.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

// Shortest round-trip text, so a value just past a limit never prints as the limit itself.
std::string Num(double v) {
  char buf[32];
  const auto res = std::to_chars(buf, buf + sizeof(buf), v);
  return std::string(buf, res.ptr);
}

std::string Range(double lo, double hi, const char* unit) {
  return "[" + Num(lo) + ", " + Num(hi) + "] " + unit;
}

std::string PointField(std::size_t i, const char* leaf) {
  return "planned[" + std::to_string(i) + "]." + leaf;
}

}  // namespace

JointLimits ArmJointLimits(const mjModel& m, const CellIndex& index) {
  JointLimits out;
  for (int j = 0; j < 7; ++j) {
    const int id = index.arm_joint[j];
    const std::string name = names::kArmJointPrefix + std::to_string(j + 1);
    if (id < 0 || id >= m.njnt) throw InputError("<model>", name, "arm joint id out of range");
    if (!m.jnt_limited[id]) throw InputError("<model>", name, "arm joint has no range (limited=\"false\")");
    out.q_min_rad[j] = m.jnt_range[2 * id];
    out.q_max_rad[j] = m.jnt_range[2 * id + 1];
    if (!(out.q_min_rad[j] < out.q_max_rad[j]))
      throw InputError("<model>", name, "arm joint range is empty: " + Range(out.q_min_rad[j], out.q_max_rad[j], "rad"));
  }
  return out;
}

void ValidatePlan(const JointTrajectory& plan, const std::array<double, 7>& q_min_rad,
                  const std::array<double, 7>& q_max_rad, const std::string& source) {
  for (int j = 0; j < 7; ++j)
    if (!(q_min_rad[j] <= q_max_rad[j]))
      throw std::invalid_argument("ValidatePlan: joint limits of joint " + std::to_string(j + 1) + " are not a range: " +
                                  Range(q_min_rad[j], q_max_rad[j], "rad"));
  // Rule 1: something to interpolate.
  if (plan.size() < 2)
    throw InputError(source, "planned", "a plan needs at least 2 points, got " + std::to_string(plan.size()));
  for (std::size_t i = 0; i < plan.size(); ++i) {
    const TrajectoryPoint& p = plan[i];
    // Rule 2a: every number is finite.
    if (!std::isfinite(p.t_s)) throw InputError(source, PointField(i, "t_s"), "time must be finite, got " + Num(p.t_s));
    for (int j = 0; j < 7; ++j)
      if (!std::isfinite(p.q_rad[j]))
        throw InputError(source, PointField(i, "q_rad") + "[" + std::to_string(j) + "]",
                         "joint position must be finite, got " + Num(p.q_rad[j]));
    if (!std::isfinite(p.gripper))
      throw InputError(source, PointField(i, "gripper"), "gripper command must be finite, got " + Num(p.gripper));
    // Rules 2b-2d: time starts at or after 0, increases strictly and stays within the duration bound.
    if (i == 0 && p.t_s < 0.0)
      throw InputError(source, PointField(i, "t_s"), "the first time must be >= 0 s, got " + Num(p.t_s) + " s");
    if (i > 0 && !(p.t_s > plan[i - 1].t_s))
      throw InputError(source, PointField(i, "t_s"),
                       "time must increase strictly: " + Num(p.t_s) + " s is not after planned[" +
                           std::to_string(i - 1) + "].t_s = " + Num(plan[i - 1].t_s) + " s");
    if (p.t_s > kMaxPlanDuration_s)
      throw InputError(source, PointField(i, "t_s"),
                       "time " + Num(p.t_s) + " s exceeds the maximum plan duration " + Range(0.0, kMaxPlanDuration_s, "s"));
    // Rule 2e: joint limits, inclusive.
    for (int j = 0; j < 7; ++j)
      if (p.q_rad[j] < q_min_rad[j] || p.q_rad[j] > q_max_rad[j])
        throw InputError(source, PointField(i, "q_rad") + "[" + std::to_string(j) + "]",
                         "joint position " + Num(p.q_rad[j]) + " rad is outside the limits of " +
                             names::kArmJointPrefix + std::to_string(j + 1) + ", allowed " +
                             Range(q_min_rad[j], q_max_rad[j], "rad"));
    // Rule 2f: gripper command range.
    if (p.gripper < 0.0 || p.gripper > 1.0)
      throw InputError(source, PointField(i, "gripper"),
                       "gripper command " + Num(p.gripper) + " is outside the allowed range [0, 1] (0 open, 1 closed)");
  }
}

void ValidatePlan(const JointTrajectory& plan, const JointLimits& limits, const std::string& source) {
  ValidatePlan(plan, limits.q_min_rad, limits.q_max_rad, source);
}

}  // namespace twinpick::twin
