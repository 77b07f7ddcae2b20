#pragma once
// The reference the executor tracks: the plan's joint positions (linear between knots, as the
// plan defines them) with the velocity and acceleration of the smooth motion through the knots,
// for the controller's feed-forward.
#include <array>
#include <vector>

#include "common/trajectory.h"

namespace twinpick::twin {

struct ReferenceState {
  std::array<double, 7> q_rad{};      // the plan's position (linear between knots)
  std::array<double, 7> qd_rad_s{};   // velocity: knot velocities (3-point differences), linear between knots
  std::array<double, 7> qdd_rad_s2{}; // acceleration: slope of that velocity (constant within a knot interval)
  double gripper = 0.0;               // command of the latest knot reached
};

// The arm's joint target at time t: linear between knots, held before the first and after
// the last. The gripper command is that of the latest knot with t_i <= t.
TrajectoryPoint SampleTrajectory(const JointTrajectory& plan, double t_s);

class TrajectoryReference {
 public:
  // plan: at least 2 knots, strictly increasing times; the plan starts and ends at rest.
  explicit TrajectoryReference(const JointTrajectory& plan);
  // The reference at time t_s (held at the first / last knot outside the plan's span).
  ReferenceState At(double t_s) const;

 private:
  JointTrajectory plan_;
  std::vector<std::array<double, 7>> knot_velocity_rad_s_;
};

}  // namespace twinpick::twin
