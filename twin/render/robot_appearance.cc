#include "twin/render/robot_appearance.h"

#include <stdexcept>
#include <string>

#include "twin/cell_model.h"
#include "twin/robot_visual_meshes.h"
#include "twin/scene_mjcf.h"

namespace twinpick::render {
namespace {

constexpr const char* kMeshPrefix = "visual_";

// MuJoCo re-centres every mesh (vertices in its inertial frame) but keeps the vertex order:
// recover the rigid map compiled = T * original from the two point sets (Umeyama, no scale).
Eigen::Isometry3d CompiledFromOriginal(const twin::TriangleMesh& original, const mjModel& m, int mesh) {
  const int n = m.mesh_vertnum[mesh];
  if (n != static_cast<int>(original.vertices_m.size()))
    throw std::runtime_error("robot visual mesh " + std::to_string(mesh) + ": MuJoCo changed its vertex count");
  Eigen::Matrix3Xd src(3, n), dst(3, n);
  for (int i = 0; i < n; ++i) {
    src.col(i) = original.vertices_m[i];
    for (int k = 0; k < 3; ++k) dst(k, i) = m.mesh_vert[3 * (m.mesh_vertadr[mesh] + i) + k];
  }
  Eigen::Isometry3d T;
  T.matrix() = Eigen::umeyama(src, dst, false);
  return T;
}

}  // namespace

twin::ModelPtr LoadSceneDrawingModel(const twin::Scene& scene, const std::string& mjcf_dir) {
  // The scene's own MJCF, then one more <asset> block with the robot's meshes.
  std::string assets = "  <asset>\n";
  for (const twin::RobotVisualPart& p : twin::RobotVisualParts()) assets += twin::MeshAssetXml(kMeshPrefix + p.name, p.mesh_B);
  assets += "  </asset>\n";
  return twin::LoadCellModel(mjcf_dir, twin::SceneToMjcfWithMeshes(scene, twin::LoadSceneMeshes(scene)) + assets);
}

RobotAppearance::RobotAppearance(const mjModel& m) : m_(m) {
  const twin::CellIndex idx = twin::CellIndex::Resolve(m);
  // Parts: body, mesh, the re-centring undone.
  for (const twin::RobotVisualPart& p : twin::RobotVisualParts()) {
    Part part;
    part.body = mj_name2id(&m, mjOBJ_BODY, p.body.c_str());
    part.mesh = mj_name2id(&m, mjOBJ_MESH, (kMeshPrefix + p.name).c_str());
    if (part.body < 0 || part.mesh < 0)
      throw std::runtime_error("robot appearance: the model has no body " + p.body + " or mesh " + kMeshPrefix + p.name +
                               " (use render::LoadSceneDrawingModel)");
    part.X_BM = CompiledFromOriginal(p.mesh_B, m, part.mesh).inverse();
    part.rgba = p.rgba;
    parts_.push_back(part);
  }
  // The geoms they replace.
  robot_geom_.assign(static_cast<size_t>(m.ngeom), 0);
  for (int g = 0; g < m.ngeom; ++g) robot_geom_[g] = idx.IsRobotBody(m, m.geom_bodyid[g]) ? 1 : 0;
}

void RobotAppearance::Decorate(const mjData& d, mjvScene& scene) const {
  // Drop the robot's collision geoms (keep order of the rest).
  int kept = 0;
  for (int i = 0; i < scene.ngeom; ++i) {
    const mjvGeom& g = scene.geoms[i];
    const bool robot = g.objtype == mjOBJ_GEOM && g.objid >= 0 && g.objid < m_.ngeom && robot_geom_[g.objid];
    if (!robot) scene.geoms[kept++] = g;
  }
  scene.ngeom = kept;
  // Add every visual part at X_WB * X_BM.
  for (const Part& p : parts_) {
    if (scene.ngeom >= scene.maxgeom) break;
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = Eigen::Map<const Eigen::Vector3d>(d.xpos + 3 * p.body);
    X_WB.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.xmat + 9 * p.body);
    const Eigen::Isometry3d X_WM = X_WB * p.X_BM;
    mjtNum pos[3], mat[9], size[3] = {1, 1, 1};
    for (int k = 0; k < 3; ++k) pos[k] = X_WM.translation()[k];
    for (int r = 0; r < 3; ++r)
      for (int c = 0; c < 3; ++c) mat[3 * r + c] = X_WM.linear()(r, c);
    mjvGeom& g = scene.geoms[scene.ngeom++];
    mjv_initGeom(&g, mjGEOM_MESH, size, pos, mat, p.rgba.data());
    g.dataid = 2 * p.mesh;  // MuJoCo 2.2.2 uploads two display lists per mesh (the mesh, its convex hull)
    g.objtype = mjOBJ_BODY;
    g.objid = p.body;
    g.category = mjCAT_DYNAMIC;
    g.specular = 0.35f;
    g.shininess = 0.6f;
  }
}

}  // namespace twinpick::render
