#pragma once
// The 2F-85 as three boxes in the hand frame H at a given opening: two fingers and the palm.
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/grasp/antipodal_sampler.h"

namespace twinpick::planner::grasp {

// A box in the hand frame: centre and half extents [m], axes = hand axes.
struct HandBox {
  Eigen::Vector3d centre_H = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_H = Eigen::Vector3d::Zero();
};

// [0] finger on +y, [1] finger on -y, [2] palm. Fingers: |x| <= pad_width/2, from the pad
// plane |y| = width/2 + inner_offset_m out to width/2 + finger_thickness, z from -finger_depth
// to +pad_length/2. Palm: |x|, |y| <= palm_half_width, z from -finger_depth - palm_length to
// -finger_depth.
std::array<HandBox, 3> GripperBoxes(const GripperGeometry& gripper, double width_m,
                                    double inner_offset_m);

// Lowest world z of the boxes' corners at hand pose X_WH [m].
double LowestCornerZ(const std::array<HandBox, 3>& boxes, const Eigen::Isometry3d& X_WH);

}  // namespace twinpick::planner::grasp
