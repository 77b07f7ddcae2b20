// Validation of the gripper geometry and the sampler options.
#include <cmath>
#include <string>

#include "planner/grasp/antipodal_sampler.h"

namespace twinpick::planner::grasp {
namespace {

// Sets *why and returns false when value is not finite or outside [lo, hi].
bool InRange(double value, double lo, double hi, const char* field, std::string* why) {
  if (std::isfinite(value) && value >= lo && value <= hi) return true;
  if (why) {
    *why = std::string(field) + " = " + std::to_string(value) + " outside [" + std::to_string(lo) +
           ", " + std::to_string(hi) + "]";
  }
  return false;
}

}  // namespace

bool GripperGeometry::IsValid(std::string* why) const {
  if (!InRange(min_width_m, 0.0, 1.0, "min_width_m", why)) return false;
  if (!InRange(max_width_m, min_width_m, 1.0, "max_width_m (>= min_width_m)", why)) return false;
  if (!InRange(pad_length_m, 1e-4, 1.0, "pad_length_m", why)) return false;
  if (!InRange(pad_width_m, 1e-4, 1.0, "pad_width_m", why)) return false;
  if (!InRange(finger_depth_m, 0.0, 1.0, "finger_depth_m", why)) return false;
  if (!InRange(palm_half_width_m, 0.0, 1.0, "palm_half_width_m", why)) return false;
  if (!InRange(finger_thickness_m, 1e-4, 1.0, "finger_thickness_m", why)) return false;
  if (!InRange(palm_length_m, 0.0, 1.0, "palm_length_m", why)) return false;
  return true;
}

bool AntipodalOptions::IsValid(std::string* why) const {
  if (!InRange(num_surface_samples, 1, 1e7, "num_surface_samples", why)) return false;
  if (!InRange(approach_angles, 1, 3600, "approach_angles", why)) return false;
  if (!InRange(max_pad_offset_m, 0.0, 0.012, "max_pad_offset_m", why)) return false;
  if (!InRange(friction_coefficient, 1e-6, 10.0, "friction_coefficient", why)) return false;
  if (!InRange(table_z_m, -1e3, 1e3, "table_z_m", why)) return false;
  if (!InRange(table_clearance_m, 0.0, 1.0, "table_clearance_m", why)) return false;
  if (!InRange(min_approach_up, -1.0, 1.0, "min_approach_up", why)) return false;
  if (!InRange(max_candidates, 1, 1e6, "max_candidates", why)) return false;
  if (!InRange(contact_slack_m, 0.0, 0.05, "contact_slack_m", why)) return false;
  if (!InRange(support_tolerance_m, 0.0, 0.05, "support_tolerance_m", why)) return false;
  if (!InRange(com_scale_m, 1e-6, 10.0, "com_scale_m", why)) return false;
  if (!InRange(dedup_distance_m, 0.0, 1.0, "dedup_distance_m", why)) return false;
  if (!InRange(dedup_angle_rad, 0.0, M_PI, "dedup_angle_rad", why)) return false;
  const GraspScoreWeights& w = weights;
  if (!InRange(w.antipodal, 0.0, 100.0, "weights.antipodal", why)) return false;
  if (!InRange(w.com, 0.0, 100.0, "weights.com", why)) return false;
  if (!InRange(w.vertical, 0.0, 100.0, "weights.vertical", why)) return false;
  if (!InRange(w.support, 0.0, 100.0, "weights.support", why)) return false;
  return true;
}

}  // namespace twinpick::planner::grasp
