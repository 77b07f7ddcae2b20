#pragma once
// Putting a cell model into the state of one logged sample (arm joints, the fingers, every
// object's pose), to draw a recorded run again (the 3D replay, `twinpick report`).
#include <vector>

#include <mujoco/mujoco.h>

#include "twin/cell_model.h"
#include "twin/trajectory_log.h"

namespace twinpick::twin {

class LoggedStatePoser {
 public:
  // m: the scene model the run was recorded in (or a drawing copy with the same bodies).
  LoggedStatePoser(const mjModel& m, const CellIndex& idx);

  // qpos of d from the sample, then mj_kinematics. The fingers take the logged finger joints;
  // a log from before issue 16 holds only the pads' opening, and the fingers are then posed as
  // the parallel pinch (driver = spring link = theta, follower = -theta, coupler on its stop)
  // with the theta that gives that opening: exact before the fingers touch, within a few
  // degrees in a wrap grasp.
  void Apply(const ExecutedSample& sample, mjData& d) const;

  // The finger angle theta [rad] for an opening [m] (clamped to the stroke).
  double DriverAngleForOpening(double opening_m) const;

 private:
  void SetFingers(double theta_rad, mjData& d) const;

  const mjModel& m_;
  CellIndex idx_;
  std::vector<int> object_qpos_;           // free-joint qpos address per scene object (-1: none)
  std::vector<double> table_theta_rad_;    // increasing
  std::vector<double> table_opening_m_;    // the opening at each theta (decreasing)
};

}  // namespace twinpick::twin
