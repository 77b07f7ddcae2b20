#pragma once
// Helpers of the tests of how an object collides: the cell with one object, a top-down grasp.
#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/data_paths.h"
#include "twin/mujoco_handles.h"
#include "twin/object_generator.h"
#include "twin/scene_mjcf.h"

namespace twinpick::twin::testing {

// The cell with one generated object standing at p_WO_m.
inline ModelPtr OneObjectModel(const GeneratedObject& object, const Eigen::Vector3d& p_WO_m = Eigen::Vector3d(0.5, 0.0, 0.0)) {
  Scene scene;
  SceneObject o;
  o.descriptor = object.descriptor;
  o.p_WO_m = p_WO_m;
  scene.objects.push_back(o);
  return LoadSceneModelWithMeshes(scene, {object.mesh}, MjcfDir());
}

// A top-down hand pose (approach -z_O, closing along y_O) with its TCP at p_OH_m.
inline Eigen::Isometry3d TopDownClosingAlongY(const Eigen::Vector3d& p_OH_m) {
  Eigen::Matrix3d R;
  R.col(1) = Eigen::Vector3d::UnitY();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = R;
  X_OH.translation() = p_OH_m;
  return X_OH;
}

}  // namespace twinpick::twin::testing
