#include "planner/pickplace/planning_world.h"

#include <string>

#include "twin/gripper_state.h"
#include "twin/input_error.h"

namespace twinpick::planner::pickplace {

Eigen::Isometry3d BodyPoseW(const mjData& d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
  X.linear() = Eigen::Quaterniond(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2],
                                  d.xquat[4 * body + 3]).toRotationMatrix();
  return X;
}

PlanningWorld BuildPlanningWorld(const mjModel& m, const mjData& d, const twin::CellIndex& idx,
                                 const twin::Scene& scene) {
  const int target = scene.target_object;
  if (target < 0 || target >= static_cast<int>(idx.object_bodies.size()) ||
      target >= static_cast<int>(scene.objects.size()))
    throw twin::InputError("scene", "target_object", "must index one of the scene's objects");
  PlanningWorld w;
  w.kin = std::make_unique<kinematics::ArmKinematics>(m, idx);
  w.collision = std::make_unique<kinematics::CollisionModel>(m, d, idx, *w.kin);
  // Every object as MuJoCo's compiled hull of its mesh geom.
  for (size_t i = 0; i < idx.object_bodies.size(); ++i)
    for (int g = 0; g < m.ngeom; ++g)
      if (m.geom_bodyid[g] == idx.object_bodies[i] && m.geom_type[g] == mjGEOM_MESH) {
        const int shape = w.collision->AddCompiledMeshHull(m, d, g, "obj_" + std::to_string(i));
        if (static_cast<int>(i) == target) w.target_shape = shape;
      }
  if (w.target_shape < 0)
    throw twin::InputError("scene", "target_object", "the target body has no mesh geom to plan against");
  w.X_WO_pick = BodyPoseW(d, idx.object_bodies[target]);
  w.upright_axis_O = scene.objects[target].descriptor.upright_axis_O.normalized();
  for (int j = 0; j < 7; ++j) w.q_ready_rad[j] = twin::kReadyPoseRad[j];
  return w;
}

}  // namespace twinpick::planner::pickplace
