#pragma once
// Joint position, velocity, acceleration and jerk limits of a timed plan, checked with finite
// differences of the trajectory the executor commands (linear interpolation between knots,
// at rest before the first knot and after the last). docs/validation.md gives the formulas.
#include <array>
#include <vector>

#include "planner/validation/check_result.h"
#include "common/trajectory.h"

namespace twinpick::planner::validation {

// Per-joint limits, joint i+1 at index i.
struct KinematicLimits {
  std::array<double, 7> q_min_rad{};
  std::array<double, 7> q_max_rad{};
  std::array<double, 7> v_max_rad_s{};
  std::array<double, 7> a_max_rad_s2{};
  std::array<double, 7> j_max_rad_s3{};
  // Franka Panda datasheet (FACTS §4): velocity 2.175 (joints 1-4) / 2.61 rad/s, acceleration
  // 15/7.5/10/12.5/15/20/20 rad/s^2, jerk 7500/3750/5000/6250/7500/10000/10000 rad/s^3; the
  // position range is taken from the model (jnt_range), passed in here.
  static KinematicLimits Panda(const std::array<double, 7>& q_min_rad, const std::array<double, 7>& q_max_rad);
};

// Finite-difference derivatives of the commanded trajectory (N knots):
//   velocity v_k on segment k (k = 0..N-2) at the segment's midpoint time;
//   acceleration a_i at knot i (i = 0..N-1): (v_i - v_{i-1}) / h_i with v_{-1} = v_{N-1} = 0
//     (at rest before and after), h_i = mean of the adjacent segment durations (one at the ends);
//   jerk j_i between knots i and i+1 (i = 0..N-2): (a_{i+1} - a_i) / (t_{i+1} - t_i), at the midpoint.
struct JointDerivatives {
  std::vector<double> t_v_s, t_a_s, t_j_s;
  std::vector<std::array<double, 7>> v_rad_s, a_rad_s2, j_rad_s3;
};
JointDerivatives ComputeDerivatives(const twinpick::JointTrajectory& plan);

// The four limit checks (ids "position", "velocity", "acceleration", "jerk"). The plan must
// be structurally valid (>= 2 knots, finite, strictly increasing time: app/plan_input.h).
std::vector<CheckResult> CheckKinematicLimits(const twinpick::JointTrajectory& plan, const KinematicLimits& limits,
                                              const JointDerivatives& derivatives);

}  // namespace twinpick::planner::validation
