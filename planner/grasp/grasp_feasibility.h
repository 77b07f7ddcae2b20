#pragma once
// Geometric checks of one grasp pose against the object mesh: gripper boxes vs. triangles,
// and how much of each pad the object backs.
#include <array>
#include <vector>

#include <Eigen/Geometry>

#include "planner/grasp/gripper_boxes.h"
#include "planner/grasp/mesh_bvh.h"

namespace twinpick::planner::grasp {

// True when any triangle of the mesh overlaps any of the boxes placed at X_WH.
// scratch: reused index buffer.
bool HandBoxesHitMesh(const TriangleBvh& mesh, const std::array<HandBox, 3>& boxes,
                      const Eigen::Isometry3d& X_WH, std::vector<int>* scratch);

// Fraction in [0, 1] of 3 x 3 probe lines per pad (parallel to the closing axis y, spread over
// 70 % of the pad's x/z extent) whose outermost crossing lies within tolerance_m of the pad
// plane |y| = width/2 (inward) or width/2 + slack_m (outward).
double PadSupportFraction(const TriangleBvh& mesh, const Eigen::Isometry3d& X_WH, double width_m,
                          const GripperGeometry& gripper, double slack_m, double tolerance_m,
                          std::vector<LineHit>* scratch);

}  // namespace twinpick::planner::grasp
