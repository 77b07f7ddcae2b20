#pragma once
// Checks on a scene in a freshly compiled model: objects at their poses, on the table, inside
// the pick square, not interpenetrating.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/scene.h"

namespace twinpick::twin::testing {

// Loads the scene into a new model (from the saved poses) and checks it at rest.
inline void ExpectSceneAtRest(const Scene& scene) {
  const ModelPtr m = LoadSceneModel(scene, MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  ASSERT_EQ(idx.object_bodies.size(), scene.objects.size());
  ASSERT_EQ(idx.obstacle_bodies.size(), scene.obstacles.size());
  DataPtr d = MakeData(*m);
  mj_forward(m.get(), d.get());
  const double half = 0.5 * scene.pick_area_side_m;
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    SCOPED_TRACE("object " + std::to_string(i) + " " + scene.objects[i].descriptor.name);
    const int b = idx.object_bodies[i];
    // qpos0 holds the scene pose.
    const double* q = m->qpos0 + m->jnt_qposadr[m->body_jntadr[b]];
    EXPECT_NEAR((Eigen::Vector3d(q[0], q[1], q[2]) - scene.objects[i].p_WO_m).norm(), 0.0, 1e-12);
    EXPECT_NEAR(std::abs(Eigen::Quaterniond(q[3], q[4], q[5], q[6]).dot(scene.objects[i].R_WO)), 1.0, 1e-9);
    // Centre of mass inside the square, and the lowest hull point on the table.
    const Eigen::Vector3d com(d->xipos + 3 * b);
    EXPECT_LE(std::abs(com.x() - scene.pick_area_centre_W_m.x()), half);
    EXPECT_LE(std::abs(com.y() - scene.pick_area_centre_W_m.y()), half);
    const int g = m->body_geomadr[b];
    const int mesh = m->geom_dataid[g];
    double z_min = INFINITY;
    const Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>> R_WG(d->geom_xmat + 9 * g);
    const Eigen::Vector3d p_WG(d->geom_xpos + 3 * g);
    for (int v = m->mesh_vertadr[mesh]; v < m->mesh_vertadr[mesh] + m->mesh_vertnum[mesh]; ++v) {
      const Eigen::Vector3d p_G(m->mesh_vert[3 * v], m->mesh_vert[3 * v + 1], m->mesh_vert[3 * v + 2]);
      z_min = std::min(z_min, (p_WG + R_WG * p_G).z());
    }
    EXPECT_GT(z_min, -0.001);
    EXPECT_LT(z_min, 0.002);
  }
  // Every contact of an object is shallower than 1 mm.
  auto is_object = [&](int geom) {
    const char* name = mj_id2name(m.get(), mjOBJ_BODY, m->geom_bodyid[geom]);
    return name != nullptr && std::string(name).rfind(names::kObjectBodyPrefix, 0) == 0;
  };
  for (int c = 0; c < d->ncon; ++c) {
    const mjContact& con = d->contact[c];
    if (!is_object(con.geom1) && !is_object(con.geom2)) continue;
    EXPECT_GT(con.dist, -0.001) << mj_id2name(m.get(), mjOBJ_GEOM, con.geom1) << " / "
                                << mj_id2name(m.get(), mjOBJ_GEOM, con.geom2);
  }
}

}  // namespace twinpick::twin::testing
