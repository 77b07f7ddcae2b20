#include "planner/validation/scene_geometry.h"

#include <limits>

#include "twin/cell_names.h"

namespace twinpick::planner::validation {

SceneGeometry::SceneGeometry(const mjModel& m, const mjData& d, const twin::CellIndex& idx) {
  kin_ = std::make_unique<kinematics::ArmKinematics>(m, idx);
  collision_ = std::make_unique<kinematics::CollisionModel>(m, d, idx, *kin_);
  for (size_t i = 0; i < idx.object_bodies.size(); ++i) {
    const int body = idx.object_bodies[i];
    ObjectGeometry o;
    o.name = "obj_" + std::to_string(i);
    o.X_WO.translation() = Eigen::Vector3d(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
    o.X_WO.linear() = Eigen::Quaterniond(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2],
                                         d.xquat[4 * body + 3]).toRotationMatrix();
    o.p_W_com = Eigen::Vector3d(d.xipos[3 * body], d.xipos[3 * body + 1], d.xipos[3 * body + 2]);
    o.box_lo_O.setConstant(std::numeric_limits<double>::infinity());
    o.box_hi_O.setConstant(-std::numeric_limits<double>::infinity());
    // Every drawn mesh geom: its compiled hull in the collision model and its vertices (a hollow
    // object's hull stands for its collision pieces: conservative, up to a voxel).
    for (int g = 0; g < m.ngeom; ++g) {
      if (m.geom_bodyid[g] != body || m.geom_type[g] != mjGEOM_MESH) continue;
      if (m.geom_group[g] == twin::names::kCollisionOnlyGroup) continue;
      o.shapes.push_back(collision_->AddCompiledMeshHull(m, d, g, o.name));
      const int mesh = m.geom_dataid[g];
      const Eigen::Vector3d c(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
      const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.geom_xmat + 9 * g);
      for (int k = 0; k < m.mesh_vertnum[mesh]; ++k) {
        const float* v = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + k);
        const Eigen::Vector3d p_W = c + R * Eigen::Vector3d(v[0], v[1], v[2]);
        o.vertices_W.push_back(p_W);
        const Eigen::Vector3d p_O = o.X_WO.inverse() * p_W;
        o.box_lo_O = o.box_lo_O.cwiseMin(p_O);
        o.box_hi_O = o.box_hi_O.cwiseMax(p_O);
      }
    }
    if (o.vertices_W.empty()) o.box_lo_O = o.box_hi_O = Eigen::Vector3d::Zero();
    objects_.push_back(std::move(o));
  }
}

double DistanceToObjectBox(const ObjectGeometry& object, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_O = object.X_WO.inverse() * p_W;
  const Eigen::Vector3d outside = (object.box_lo_O - p_O).cwiseMax(p_O - object.box_hi_O).cwiseMax(0.0);
  return outside.norm();
}

}  // namespace twinpick::planner::validation
