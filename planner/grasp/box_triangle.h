#pragma once
// Exact overlap test of a triangle with an axis-aligned box centred at the origin
// (separating-axis theorem, 13 axes). Frame: the box's own frame B.
#include <Eigen/Core>
#include <Eigen/Geometry>

namespace twinpick::planner::grasp {

// True when triangle (v0_B, v1_B, v2_B) and the box |x| <= half_B (componentwise) overlap.
bool TriangleOverlapsCentredBox(const Eigen::Vector3d& half_B, const Eigen::Vector3d& v0_B,
                                const Eigen::Vector3d& v1_B, const Eigen::Vector3d& v2_B);

}  // namespace twinpick::planner::grasp
