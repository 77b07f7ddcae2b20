#pragma once
// A body's world-frame triangle mesh and centre of mass from a compiled scene (MuJoCo).
#include <mujoco/mujoco.h>

#include <Eigen/Core>

#include "planner/grasp/antipodal_sampler.h"

namespace twinpick::planner::grasp {

// All mesh geoms of `body` (mesh_vert / mesh_face, MuJoCo's recentred mesh frame = the geom
// frame) placed by d.geom_xpos / d.geom_xmat; needs d's kinematics (mj_forward or
// mj_kinematics). Throws twinpick::InputError when body is out of range or has no mesh geom.
MeshW BodyMeshW(const mjModel& m, const mjData& d, int body);

// The body's centre of mass in the world frame (d.xipos) [m]. Throws twinpick::InputError when
// body is out of range.
Eigen::Vector3d BodyComW(const mjModel& m, const mjData& d, int body);

}  // namespace twinpick::planner::grasp
