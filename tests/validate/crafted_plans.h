#pragma once
// Crafted plans for the validation tests: smooth quintic joint moves (zero velocity and
// acceleration at both ends) sampled at a knot period, and edits of a real plan.
#include <array>
#include <cmath>

#include "twin/gripper_state.h"
#include "common/trajectory.h"

namespace twinpick::testing {

inline std::array<double, 7> Ready() {
  std::array<double, 7> q{};
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

// Rest at q0 for 0.2 s, a quintic move to q1 over duration_s, rest 0.2 s; knots every dt_s.
inline twinpick::JointTrajectory QuinticMove(const std::array<double, 7>& q0, const std::array<double, 7>& q1,
                                         double duration_s, double dt_s, double gripper = 0.0) {
  twinpick::JointTrajectory plan;
  const double rest = 0.2, total = duration_s + 2 * rest;
  const int n = static_cast<int>(std::round(total / dt_s));
  for (int i = 0; i <= n; ++i) {
    const double t = i * dt_s;
    const double tau = std::clamp((t - rest) / duration_s, 0.0, 1.0);
    const double s = tau * tau * tau * (10 - 15 * tau + 6 * tau * tau);
    twinpick::TrajectoryPoint p;
    p.t_s = t;
    for (int j = 0; j < 7; ++j) p.q_rad[j] = q0[j] + s * (q1[j] - q0[j]);
    p.gripper = gripper;
    plan.push_back(p);
  }
  return plan;
}

// Scale the plan's time by factor (< 1: faster).
inline twinpick::JointTrajectory TimeScaled(twinpick::JointTrajectory plan, double factor) {
  for (auto& p : plan) p.t_s *= factor;
  return plan;
}

}  // namespace twinpick::testing
