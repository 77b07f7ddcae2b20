#pragma once
// A timed joint trajectory: what a planner hands the twin to execute.
#include <array>
#include <vector>

namespace twinpick {

// One knot: time from the start [s], 7 arm joint targets [rad], gripper command in [0, 1]
// (0 = fully open, 85 mm; 1 = fully closed). The executor interpolates q linearly between
// knots and holds the gripper command of the latest knot reached.
struct TrajectoryPoint {
  double t_s = 0.0;
  std::array<double, 7> q_rad{};
  double gripper = 0.0;
};

using JointTrajectory = std::vector<TrajectoryPoint>;

}  // namespace twinpick
