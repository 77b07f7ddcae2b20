#pragma once
// The robot's visual meshes (Panda links, Robotiq 2F-85), generated from public dimensions:
// drawn in videos and the 3D replay, never used for collision or mass (docs/rendering.md).
#include <array>
#include <string>
#include <vector>

#include "twin/object_catalog.h"

namespace twinpick::twin {

struct RobotVisualPart {
  std::string body;            // MJCF body it moves with, e.g. "panda_link3", "gripper_left_follower"
  std::string name;            // unique, e.g. "panda_link3_shell", "panda_link3_cap"
  TriangleMesh mesh_B;         // in that body's frame [m]; closed and outward-oriented
  std::array<float, 4> rgba;   // colour, alpha 1
};

// Every visual part of the arm (panda_link0..panda_link7) and the gripper (gripper_base and the
// eight finger bodies), deterministic; built once and cached (thread-safe static).
const std::vector<RobotVisualPart>& RobotVisualParts();

}  // namespace twinpick::twin
