// BodyMeshW / BodyComW on a compiled model: MuJoCo recentres the mesh, the geom frame puts
// it back where the body says.
#include <gtest/gtest.h>

#include <sstream>

#include "grasp_test_meshes.h"
#include "planner/grasp/body_mesh.h"
#include "twin/cell_model.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

// MJCF with one free body carrying `mesh` (in the body frame) at pos/quat, plus a box body.
std::string ModelXml(const MeshW& mesh, const std::string& pos, const std::string& quat) {
  std::ostringstream xml;
  xml.precision(12);
  xml << "<mujoco><asset><mesh name=\"m\" vertex=\"";
  for (const auto& v : mesh.vertices_W) xml << v.x() << " " << v.y() << " " << v.z() << " ";
  xml << "\" face=\"";
  for (const auto& f : mesh.faces) xml << f[0] << " " << f[1] << " " << f[2] << " ";
  xml << "\"/></asset><worldbody>"
      << "<body name=\"obj\" pos=\"" << pos << "\" quat=\"" << quat << "\"><freejoint/>"
      << "<geom type=\"mesh\" mesh=\"m\" density=\"500\"/></body>"
      << "<body name=\"plain\" pos=\"0 0 1\"><geom type=\"box\" size=\"0.1 0.1 0.1\"/></body>"
      << "</worldbody></mujoco>";
  return xml.str();
}

TEST(BodyMesh, WorldMeshIsTheBodyPoseAppliedToTheOriginalMesh) {
  // An off-centre box in the body frame: MuJoCo moves it to its inertial frame internally.
  const MeshW mesh_B = testing::Box({0.01, -0.02, 0.0}, {0.06, 0.07, 0.15});
  const twin::ModelPtr m = twin::LoadMjcfString(ModelXml(mesh_B, "0.4 0.1 0.02", "0.9238795 0 0 0.3826834"));
  twin::DataPtr d = twin::MakeData(*m);
  mj_forward(m.get(), d.get());
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "obj");
  const MeshW mesh_W = BodyMeshW(*m, *d, body);
  ASSERT_EQ(mesh_W.faces.size(), mesh_B.faces.size());
  ASSERT_EQ(mesh_W.vertices_W.size(), mesh_B.vertices_W.size());
  // X_WB: the body pose from the MJCF (45 degrees about z).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = Eigen::AngleAxisd(M_PI / 4, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  X_WB.translation() = Eigen::Vector3d(0.4, 0.1, 0.02);
  for (const auto& v_B : mesh_B.vertices_W) {
    const Eigen::Vector3d v_W = X_WB * v_B;
    double nearest = 1e9;
    for (const auto& w : mesh_W.vertices_W) nearest = std::min(nearest, (w - v_W).norm());
    EXPECT_LT(nearest, 1e-6);
  }
  // Same orientation of the faces (outward), same volume, COM at the box centre.
  const double volume_B = 0.05 * 0.09 * 0.15;
  double volume_W = 0.0;
  for (const auto& f : mesh_W.faces) {
    volume_W += mesh_W.vertices_W[f[0]].dot(mesh_W.vertices_W[f[1]].cross(mesh_W.vertices_W[f[2]])) / 6.0;
  }
  EXPECT_NEAR(volume_W, volume_B, 1e-8);
  const Eigen::Vector3d com_W = BodyComW(*m, *d, body);
  EXPECT_LT((com_W - X_WB * Eigen::Vector3d(0.035, 0.025, 0.075)).norm(), 1e-6);
  EXPECT_LT((testing::VolumeCentroid(mesh_W) - com_W).norm(), 1e-6);
}

TEST(BodyMesh, GraspsOnACompiledCylinderBody) {
  const MeshW mesh_B = testing::Cylinder(0.03, 0.12);
  const twin::ModelPtr m = twin::LoadMjcfString(ModelXml(mesh_B, "0.5 -0.1 0", "1 0 0 0"));
  twin::DataPtr d = twin::MakeData(*m);
  mj_forward(m.get(), d.get());
  const int body = mj_name2id(m.get(), mjOBJ_BODY, "obj");
  const auto candidates = SampleAntipodalGrasps(BodyMeshW(*m, *d, body), BodyComW(*m, *d, body), {}, {});
  ASSERT_FALSE(candidates.empty());
  for (const auto& c : candidates) {
    EXPECT_NEAR(c.width_m, 0.060 * std::cos(M_PI / 48), 1e-4);
    // The grasp centre lies within half a facet of the cylinder's axis at (0.5, -0.1).
    const Eigen::Vector2d off(c.X_WH.translation().x() - 0.5, c.X_WH.translation().y() + 0.1);
    EXPECT_LE(off.norm(), 0.03 * std::sin(M_PI / 48) + 1e-6);
  }
}

TEST(BodyMesh, BodiesWithoutMeshOrOutOfRangeThrow) {
  const twin::ModelPtr m = twin::LoadMjcfString(ModelXml(testing::Cylinder(0.03, 0.12), "0 0 0", "1 0 0 0"));
  twin::DataPtr d = twin::MakeData(*m);
  mj_forward(m.get(), d.get());
  EXPECT_THROW(BodyMeshW(*m, *d, mj_name2id(m.get(), mjOBJ_BODY, "plain")), twinpick::InputError);
  EXPECT_THROW(BodyMeshW(*m, *d, m->nbody), twinpick::InputError);
  EXPECT_THROW(BodyComW(*m, *d, -1), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::grasp
