#pragma once
// Reading the 2F-85's state from a simulated cell, and putting the robot into its ready pose.
#include <array>

#include <mujoco/mujoco.h>

#include "twin/cell_model.h"

namespace twinpick::twin {

// The Panda's "ready" configuration [rad] (Franka's common start pose, FACTS §4); the flange
// is then at (0.3069, 0, 0.5903) m in the base frame, pointing straight down.
inline constexpr std::array<double, 7> kReadyPoseRad = {0.0, -0.78539816339744831, 0.0,
                                                        -2.3561944901923448, 0.0,
                                                        1.5707963267948966, 0.78539816339744831};

// Distance [m] between the inner faces of the two pads along the closing axis (the tcp site's
// y axis): about 0.085 fully open, about 0 fully closed. Needs d's kinematics to be current
// (after mj_forward, mj_kinematics or mj_step).
double GripperOpeningM(const mjModel& m, const mjData& d, const CellIndex& idx);

// Arm joints and their position targets to kReadyPoseRad, arm velocities to zero, gripper
// command to 0 (open); then mj_forward. Call it after mj_resetData, which leaves the gripper's
// joints at their open configuration (qpos0). Works in every scene (the MJCF keyframe "ready"
// in mjcf/panda_keyframes.xml only fits models without extra degrees of freedom).
void SetReadyPose(const mjModel& m, mjData& d, const CellIndex& idx);

}  // namespace twinpick::twin
