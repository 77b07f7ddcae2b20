#pragma once
// Drawing the robot as it looks: a drawing copy of a scene's model that also holds the robot's
// visual meshes (twin/robot_visual_meshes.h) as assets, and a decorator that, in a colour pass,
// replaces the robot's collision geoms by those meshes. Physics, collision geometry, model
// hashes and the sensor images (depth, labels) are untouched: only videos and keyframes change.
#include <array>
#include <vector>

#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "twin/mujoco_handles.h"
#include "twin/scene.h"

namespace twinpick::render {

// The scene's model plus one mesh asset "visual_<part name>" per robot visual part (no geoms:
// bodies, joints and geoms are those of twin::LoadSceneModel, so its qpos fits).
twin::ModelPtr LoadSceneDrawingModel(const twin::Scene& scene, const std::string& mjcf_dir);

class RobotAppearance {
 public:
  // drawing_model: from LoadSceneDrawingModel; it must outlive this object.
  explicit RobotAppearance(const mjModel& drawing_model);

  // After mjv_updateScene for a colour pass of d (drawing_model's data): drop the robot's
  // collision geoms from scene and add its visual meshes at the bodies' poses.
  void Decorate(const mjData& d, mjvScene& scene) const;

 private:
  struct Part {
    int body = -1;                 // body id
    int mesh = -1;                 // mesh id in the drawing model
    Eigen::Isometry3d X_BM;        // compiled (re-centred) mesh frame in the body frame
    std::array<float, 4> rgba{};
  };
  const mjModel& m_;
  std::vector<Part> parts_;
  std::vector<char> robot_geom_;   // per geom: 1 = a robot collision geom (not drawn)
};

}  // namespace twinpick::render
