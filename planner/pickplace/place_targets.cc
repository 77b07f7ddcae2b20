#include "planner/pickplace/place_targets.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

bool Rigid(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return X.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         R.determinant() > 0.0;
}

double UprightTiltRad(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& upright_axis_O) {
  const Eigen::Vector3d up_W = X_WO.linear() * upright_axis_O.normalized();
  return std::acos(std::clamp(up_W.z(), -1.0, 1.0));
}

}  // namespace

const char* ToString(PlaceTargetKind kind) {
  switch (kind) {
    case PlaceTargetKind::kSinglePose: return "single";
    case PlaceTargetKind::kDiscretePoses: return "discrete";
    case PlaceTargetKind::kUprightAnyYaw: return "any-yaw";
    case PlaceTargetKind::kRegion: return "region";
  }
  return "?";
}

PlaceTargetKind ParsePlaceTargetKind(const std::string& name) {
  for (PlaceTargetKind k : {PlaceTargetKind::kSinglePose, PlaceTargetKind::kDiscretePoses,
                            PlaceTargetKind::kUprightAnyYaw, PlaceTargetKind::kRegion})
    if (name == ToString(k)) return k;
  throw twinpick::InputError("--place-target", "place target", "unknown '" + name + "'; use single, discrete, any-yaw or region");
}

Eigen::Isometry3d UprightPlacePose(const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& upright_axis_O,
                                   const Eigen::Vector3d& p_target_W_m, double clearance_m) {
  // The rotation taking the upright axis (in world) onto +z, applied to the current orientation.
  const Eigen::Vector3d up_W = X_WO.linear() * upright_axis_O.normalized();
  const Eigen::Quaterniond tilt_fix = Eigen::Quaterniond::FromTwoVectors(up_W, Eigen::Vector3d::UnitZ());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = tilt_fix.toRotationMatrix() * X_WO.linear();
  X.translation() = p_target_W_m + Eigen::Vector3d(0, 0, clearance_m);
  return X;
}

std::vector<ResolvedPlace> ResolvePlaceTargets(const PlaceTarget& target, const Eigen::Isometry3d& X_WO_pick,
                                               const Eigen::Vector3d& upright_axis_O,
                                               const Eigen::Vector3d& p_place_target_W_m) {
  if (!(target.clearance_m >= 0.0 && target.clearance_m <= 0.05))
    throw twinpick::InputError("--place-target", "clearance_m", "must be in [0, 0.05] m");
  const Eigen::Isometry3d upright = UprightPlacePose(X_WO_pick, upright_axis_O, p_place_target_W_m, target.clearance_m);
  std::vector<ResolvedPlace> out;
  ResolvedPlace r;
  r.X_WO_place = upright;
  switch (target.kind) {
    case PlaceTargetKind::kSinglePose:
      if (target.use_X_WO_place) {
        if (!Rigid(target.X_WO_place))
          throw twinpick::InputError("--place-target", "X_WO_place", "must be a finite rigid transform");
        r.X_WO_place = target.X_WO_place;
      }
      r.mode = diffik::PlaceMode::kSinglePose;
      out.push_back(r);
      break;
    case PlaceTargetKind::kDiscretePoses:
      if (target.discrete_X_WO.empty())
        throw twinpick::InputError("--place-target", "discrete_X_WO", "a discrete target needs at least one pose");
      for (size_t i = 0; i < target.discrete_X_WO.size(); ++i) {
        if (!Rigid(target.discrete_X_WO[i]))
          throw twinpick::InputError("--place-target", "discrete_X_WO[" + std::to_string(i) + "]",
                                 "must be a finite rigid transform");
        r.X_WO_place = target.discrete_X_WO[i];
        r.mode = diffik::PlaceMode::kSinglePose;
        r.index = static_cast<int>(i);
        out.push_back(r);
      }
      break;
    case PlaceTargetKind::kUprightAnyYaw:
      r.mode = diffik::PlaceMode::kUprightAnyYaw;
      out.push_back(r);
      break;
    case PlaceTargetKind::kRegion:
      if (!(target.region_half_extent_m.allFinite() && target.region_half_extent_m.minCoeff() >= 0.0 &&
            target.region_half_extent_m.maxCoeff() <= 0.5))
        throw twinpick::InputError("--place-target", "region_half_extent_m", "half extents must be in [0, 0.5] m");
      // "Anywhere in a region" keeps the object upright; its yaw stays the reference's.
      r.mode = diffik::PlaceMode::kRegion;
      r.region_half_extent_m = target.region_half_extent_m;
      out.push_back(r);
      break;
  }
  return out;
}

bool PlaceMeetsSpec(const ResolvedPlace& spec, const Eigen::Isometry3d& X_WO, const Eigen::Vector3d& upright_axis_O,
                    double position_tol_m, double rotation_tol_rad) {
  const Eigen::Vector3d d = X_WO.translation() - spec.X_WO_place.translation();
  const double tilt = UprightTiltRad(X_WO, upright_axis_O);
  const double tilt_ref = UprightTiltRad(spec.X_WO_place, upright_axis_O);
  switch (spec.mode) {
    case diffik::PlaceMode::kSinglePose: {
      const double rot = Eigen::AngleAxisd(spec.X_WO_place.linear().transpose() * X_WO.linear()).angle();
      return d.norm() <= position_tol_m && rot <= rotation_tol_rad;
    }
    case diffik::PlaceMode::kUprightAnyYaw:
      return d.norm() <= position_tol_m && std::abs(tilt - tilt_ref) <= rotation_tol_rad;
    case diffik::PlaceMode::kRegion:
      return std::abs(d.z()) <= position_tol_m && std::abs(d.x()) <= spec.region_half_extent_m.x() + position_tol_m &&
             std::abs(d.y()) <= spec.region_half_extent_m.y() + position_tol_m &&
             std::abs(tilt - tilt_ref) <= rotation_tol_rad;
  }
  return false;
}

}  // namespace twinpick::planner::pickplace
