#pragma once
// Internal to planner/kinematics: convex hull faces (from MuJoCo's compiled hull) and FCL convex shapes.
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <fcl/fcl.h>
#include <mujoco/mujoco.h>

namespace twinpick::planner::kinematics {

// Hull faces of a compiled mesh, FCL layout (3, i0, i1, i2, 3, ...), ids into its vertices.
std::vector<int> HullFacesFromMeshGraph(const mjModel& m, int mesh);
// Hull faces of a point set (ids into `vertices`); throws twinpick::InputError when degenerate.
std::vector<int> HullFaces(const std::vector<Eigen::Vector3d>& vertices, const std::string& name);
// An FCL convex shape over vertices (shape frame) and FCL-layout faces.
std::shared_ptr<fcl::Convexd> MakeFclConvex(const std::vector<Eigen::Vector3d>& vertices_S,
                                            const std::vector<int>& faces);

}  // namespace twinpick::planner::kinematics
