#pragma once
// Scene objects by name: body "obj_<i>" and all its descendants are object i, label i + 1.
#include <cstdint>
#include <vector>

#include <mujoco/mujoco.h>

namespace twinpick::render {

// Object index i of a body named exactly "obj_<i>" (decimal digits only), else -1.
int ObjectIndexOfBodyName(const char* name);

// Per body id (size m.nbody): i + 1 when the body is "obj_<i>" or a descendant of it, else 0
// (world, robot, table, rack, obstacles). Indices above 65534 throw twinpick::InputError.
std::vector<std::uint16_t> BodyObjectLabels(const mjModel& m);

}  // namespace twinpick::render
