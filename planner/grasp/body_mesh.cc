#include "planner/grasp/body_mesh.h"

#include <string>

#include "common/input_error.h"
#include "twin/cell_names.h"

namespace twinpick::planner::grasp {
namespace {

void CheckBody(const mjModel& m, int body) {
  if (body < 0 || body >= m.nbody) {
    throw twinpick::InputError("BodyMeshW", "body",
                           "id " + std::to_string(body) + " outside [0, " +
                               std::to_string(m.nbody - 1) + "]");
  }
}

}  // namespace

MeshW BodyMeshW(const mjModel& m, const mjData& d, int body) {
  CheckBody(m, body);
  MeshW mesh;
  // Each drawn mesh geom (not a hollow object's collision pieces): its vertices through the geom
  // pose, its faces offset to the merged list.
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] != body || m.geom_type[g] != mjGEOM_MESH) continue;
    if (m.geom_group[g] == twin::names::kCollisionOnlyGroup) continue;
    const int mesh_id = m.geom_dataid[g];
    if (mesh_id < 0) continue;
    const Eigen::Vector3d p_WG(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
    const Eigen::Map<const Eigen::Matrix<mjtNum, 3, 3, Eigen::RowMajor>> R_WG(d.geom_xmat + 9 * g);
    const int base = static_cast<int>(mesh.vertices_W.size());
    const int vert_adr = m.mesh_vertadr[mesh_id], vert_num = m.mesh_vertnum[mesh_id];
    for (int v = 0; v < vert_num; ++v) {
      const float* p = m.mesh_vert + 3 * (vert_adr + v);
      mesh.vertices_W.push_back(p_WG + R_WG * Eigen::Vector3d(p[0], p[1], p[2]));
    }
    const int face_adr = m.mesh_faceadr[mesh_id], face_num = m.mesh_facenum[mesh_id];
    for (int f = 0; f < face_num; ++f) {
      const int* idx = m.mesh_face + 3 * (face_adr + f);
      mesh.faces.emplace_back(base + idx[0], base + idx[1], base + idx[2]);
    }
  }
  if (mesh.faces.empty()) {
    const char* name = mj_id2name(&m, mjOBJ_BODY, body);
    throw twinpick::InputError("BodyMeshW", "body",
                           std::string("body '") + (name ? name : "?") + "' has no mesh geom");
  }
  return mesh;
}

Eigen::Vector3d BodyComW(const mjModel& m, const mjData& d, int body) {
  CheckBody(m, body);
  return Eigen::Vector3d(d.xipos[3 * body], d.xipos[3 * body + 1], d.xipos[3 * body + 2]);
}

}  // namespace twinpick::planner::grasp
