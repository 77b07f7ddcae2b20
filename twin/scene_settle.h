#pragma once
// Letting a scene's objects come to rest on the table with physics while the robot is held
// still at its initial configuration (qpos0).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include <mujoco/mujoco.h>

namespace twinpick::twin {

struct SettleResult {
  std::vector<Eigen::Vector3d> p_WO_m;      // per object: body origin in world [m]
  std::vector<Eigen::Quaterniond> R_WO;     // per object: body orientation
  std::vector<Eigen::Vector3d> p_WCom_m;    // per object: centre of mass in world [m]
  double max_linear_speed_m_s = 0.0;        // largest object speed at the end [m/s]
  double max_angular_speed_rad_s = 0.0;     // largest object angular speed at the end [rad/s]
  int steps = 0;                            // physics steps taken
  bool at_rest = false;                     // speeds stayed below the rest thresholds
  bool buffer_overflow = false;             // MuJoCo reported a full contact/constraint buffer
};

// Step the model from qpos0 for up to max_time_s. Every non-object joint is pinned at qpos0
// (positions restored, velocities zeroed after each step). Stops early once every object
// moved slower than 2 mm/s and 0.05 rad/s for 0.1 s (and at least 0.2 s passed). Objects are the bodies "obj_<i>".
SettleResult SettleObjects(const mjModel& m, double max_time_s);

}  // namespace twinpick::twin
