#pragma once
// The names every part of the project uses to find things in the cell's MJCF (mjcf/*.xml).
// Changing a name here means changing it in the MJCF too.

namespace twinpick::twin::names {

// Arm: joints panda_joint1..7, position actuators panda_act1..7, bodies panda_link0..7.
inline constexpr const char* kArmJointPrefix = "panda_joint";     // + "1".."7"
inline constexpr const char* kArmActuatorPrefix = "panda_act";    // + "1".."7"
inline constexpr const char* kArmBodyPrefix = "panda_link";       // + "0".."7"
inline constexpr const char* kFlangeSite = "flange";              // Franka flange frame (DH "flange")
// Gripper: one actuator, ctrl in [0, 1] (0 = open 85 mm, 1 = fully closed); bodies start with "gripper_".
inline constexpr const char* kGripperActuator = "gripper_act";
inline constexpr const char* kGripperBodyPrefix = "gripper_";
inline constexpr const char* kLeftPadGeom = "gripper_left_pad";
inline constexpr const char* kRightPadGeom = "gripper_right_pad";
inline constexpr const char* kTcpSite = "tcp";                    // pad centre, z along the approach axis
// Environment.
inline constexpr const char* kTableGeom = "table_top";
inline constexpr const char* kRackBody = "rack";
inline constexpr const char* kRackPlaceSite = "rack_place";       // target place point on the rack's top face
inline constexpr const char* kPickCamera = "cam_pick";            // depth camera over the pick area
inline constexpr const char* kRackCamera = "cam_rack";            // depth camera at the rack
inline constexpr const char* kOverviewCamera = "cam_overview";    // default video camera
// Scene content added per scene: bodies "obj_<index>" (free joint), boxes "obstacle_<index>".
inline constexpr const char* kObjectBodyPrefix = "obj_";
inline constexpr const char* kObstacleBodyPrefix = "obstacle_";
// Geoms that only collide (an object's collision boxes, the table's top face): hidden from the
// renderers (MuJoCo draws groups 0-2) and inside what a body's drawn geoms already cover.
inline constexpr int kCollisionOnlyGroup = 3;

inline constexpr int kArmDof = 7;

}  // namespace twinpick::twin::names
