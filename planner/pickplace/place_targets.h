#pragma once
// Place targets (issue 5): a single pose, a set of discrete poses, "upright, any yaw" and
// "anywhere in a region", turned into the coupled QP's place specs (the object's desired pose and
// the place cost's free directions, FACTS §1), and the check that a solved place meets its target.
#include <vector>

#include <Eigen/Geometry>

#include "planner/diffik/diffik.h"
#include "planner/pickplace/pick_place_planner.h"

namespace twinpick::planner::pickplace {

// One place spec a candidate is solved against.
struct ResolvedPlace {
  Eigen::Isometry3d X_WO_place = Eigen::Isometry3d::Identity();
  diffik::PlaceMode mode = diffik::PlaceMode::kUprightAnyYaw;
  Eigen::Vector2d region_half_extent_m = Eigen::Vector2d::Zero();
  int index = 0;  // kDiscretePoses: index into discrete_X_WO
};

// The object's upright pose at p_target_W: its upright axis turned onto world +z (the smallest
// rotation from its current orientation X_WO, so the current yaw is kept), base point at
// p_target_W raised by clearance_m (the object frame's origin is its base centre).
Eigen::Isometry3d UprightPlacePose(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& upright_axis_O,
                                   const Eigen::Vector3d& p_target_W_m, double clearance_m);

// The specs for a target: one for single/any-yaw/region, one per pose for discrete.
// Throws twinpick::InputError("--place-target", field, ...) for an empty discrete set, non-rigid
// poses or negative region extents.
std::vector<ResolvedPlace> ResolvePlaceTargets(const PlaceTarget& target, const Eigen::Isometry3d& X_WO_pick,
                                               const Eigen::Vector3d& upright_axis_O,
                                               const Eigen::Vector3d& p_place_target_W_m);

// Whether the solved object place pose X_WO meets the spec within the tolerances: single and
// discrete: the full pose; any-yaw: position and the upright axis; region: z, the upright axis
// and x, y within the region.
bool PlaceMeetsSpec(const ResolvedPlace& spec, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& upright_axis_O,
                    double position_tol_m = 2e-3, double rotation_tol_rad = 2e-2);

}  // namespace twinpick::planner::pickplace
