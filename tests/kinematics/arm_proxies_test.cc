// The robot's collision proxies: one per collision geom of the arm and gripper, each covering
// its MuJoCo geom (surface samples within the proxy), capsules and spheres exactly.
#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "planner/kinematics/arm_kinematics.h"
#include "tests/kinematics/kin_test_support.h"

namespace twinpick::planner::kinematics {
namespace {

using testing::MujocoKinematics;
using testing::PointSegmentDistance;
using testing::Pose;

// Points on the surface of MuJoCo geom g (mesh: its vertices), in the geom frame.
std::vector<Eigen::Vector3d> SurfaceSamples(const mjModel& m, int g, std::mt19937& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::normal_distribution<double> n(0.0, 1.0);
  const auto unit = [&] { return Eigen::Vector3d(n(rng), n(rng), n(rng)).normalized(); };
  const mjtNum* s = m.geom_size + 3 * g;
  std::vector<Eigen::Vector3d> pts;
  for (int k = 0; k < 200; ++k) {
    switch (m.geom_type[g]) {
      case mjGEOM_SPHERE:
        pts.push_back(s[0] * unit());
        break;
      case mjGEOM_CAPSULE: {  // the side and the two hemispherical caps
        if (k % 2 == 0) {
          const double a = 3.14159265358979 * u(rng);
          pts.emplace_back(s[0] * std::cos(a), s[0] * std::sin(a), s[1] * u(rng));
        } else {
          Eigen::Vector3d e = unit();
          const double end = k % 4 == 1 ? 1.0 : -1.0;
          e.z() = end * std::abs(e.z());
          pts.push_back(Eigen::Vector3d(0, 0, end * s[1]) + s[0] * e);
        }
        break;
      }
      case mjGEOM_CYLINDER: {  // rims, sides and caps
        const double a = 3.14159265358979 * u(rng);
        const bool cap = k % 2 == 0;
        const double rho = cap ? s[0] * std::sqrt(std::abs(u(rng))) : s[0];
        pts.emplace_back(rho * std::cos(a), rho * std::sin(a), cap ? (u(rng) > 0 ? s[1] : -s[1]) : s[1] * u(rng));
        if (k < 8) pts.emplace_back(s[0] * std::cos(a), s[0] * std::sin(a), k % 2 ? s[1] : -s[1]);
        break;
      }
      case mjGEOM_BOX: {  // faces, and the corners
        Eigen::Vector3d p(s[0] * u(rng), s[1] * u(rng), s[2] * u(rng));
        const int axis = k % 3;
        p[axis] = (u(rng) > 0 ? 1 : -1) * s[axis];
        pts.push_back(p);
        if (k < 8) pts.emplace_back(k & 1 ? s[0] : -s[0], k & 2 ? s[1] : -s[1], k & 4 ? s[2] : -s[2]);
        break;
      }
      case mjGEOM_ELLIPSOID: {
        const Eigen::Vector3d e = unit();
        pts.emplace_back(s[0] * e.x(), s[1] * e.y(), s[2] * e.z());
        break;
      }
      case mjGEOM_MESH: {  // the vertices (in the geom frame)
        const int mesh = m.geom_dataid[g];
        if (k < m.mesh_vertnum[mesh]) {
          const float* v = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + k);
          pts.emplace_back(v[0], v[1], v[2]);
        }
        break;
      }
      default:
        break;
    }
  }
  return pts;
}

// Every sample of geom g (world, MuJoCo's pose) lies within the proxy placed by X_WL.
void ExpectCovers(const mjModel& m, const mjData& d, int g, const CapsuleProxy& p, const Eigen::Isometry3d& X_WL,
                  std::mt19937& rng, bool exact) {
  const Eigen::Isometry3d X_WG = Pose(d.geom_xpos + 3 * g, d.geom_xmat + 9 * g);
  const Eigen::Vector3d a = X_WL * p.a_L, b = X_WL * p.b_L;
  const std::vector<Eigen::Vector3d> samples = SurfaceSamples(m, g, rng);
  ASSERT_GE(samples.size(), 5u) << p.geom_name;
  for (const Eigen::Vector3d& s_G : samples) {
    const double dist = PointSegmentDistance(X_WG * s_G, a, b);
    ASSERT_LE(dist, p.radius_m + 1e-9) << p.geom_name;
    // Exact proxies (capsules, spheres): the geom's surface is the proxy's surface.
    if (exact) {
      ASSERT_NEAR(dist, p.radius_m, 1e-9) << p.geom_name;
    }
  }
}

TEST(ArmProxies, OneProxyPerRobotCollisionGeomOnItsLink) {
  const auto m = twin::LoadCellModel(twin::MjcfDir());
  const auto idx = twin::CellIndex::Resolve(*m);
  const ArmKinematics kin(*m, idx);
  int expected = 0;
  for (int g = 0; g < m->ngeom; ++g) {
    if (idx.IsRobotBody(*m, m->geom_bodyid[g]) && (m->geom_contype[g] | m->geom_conaffinity[g])) ++expected;
  }
  ASSERT_EQ(static_cast<int>(kin.proxies().size()), expected);
  EXPECT_GE(expected, 20);
  for (const CapsuleProxy& p : kin.proxies()) {
    const int g = mj_name2id(m.get(), mjOBJ_GEOM, p.geom_name.c_str());
    ASSERT_GE(g, 0) << p.geom_name;
    const std::string body = mj_id2name(m.get(), mjOBJ_BODY, m->geom_bodyid[g]);
    if (idx.IsGripperBody(*m, m->geom_bodyid[g])) {
      EXPECT_EQ(p.link, 7) << p.geom_name;
    } else {
      EXPECT_EQ(body, "panda_link" + std::to_string(p.link)) << p.geom_name;
    }
  }
}

TEST(ArmProxies, ProxiesCoverTheirMujocoGeomsAtRandomConfigurations) {
  const auto m = twin::LoadCellModel(twin::MjcfDir());
  auto d = twin::MakeData(*m);
  const auto idx = twin::CellIndex::Resolve(*m);
  const ArmKinematics kin(*m, idx);
  std::mt19937 rng(3);
  for (int trial = 0; trial < 20; ++trial) {
    const Vector7d q = testing::RandomConfiguration(kin, rng);
    MujocoKinematics(*m, *d, idx, q);
    ArmKinematics::Frames f;
    kin.ComputeFrames(q, &f);
    for (const CapsuleProxy& p : kin.proxies()) {
      const int g = mj_name2id(m.get(), mjOBJ_GEOM, p.geom_name.c_str());
      const bool exact = m->geom_type[g] == mjGEOM_CAPSULE || m->geom_type[g] == mjGEOM_SPHERE;
      ExpectCovers(*m, *d, g, p, f.X_WL[p.link], rng, exact);
      // A cylinder's capsule keeps its radius and axis (it only overhangs the flat ends).
      if (m->geom_type[g] == mjGEOM_CYLINDER) {
        EXPECT_DOUBLE_EQ(p.radius_m, m->geom_size[3 * g]);
        EXPECT_NEAR((p.b_L - p.a_L).norm(), 2 * m->geom_size[3 * g + 1], 1e-12);
      }
    }
  }
}

TEST(ArmProxies, BoxesEllipsoidsCylindersAndMeshesGetCoveringCapsules) {
  // A small model with robot-named bodies and every geom type, off-axis and turned.
  const std::string xml = R"(
<mujoco><asset><mesh name="wedge" vertex="0 0 0  0.06 0 0  0 0.03 0  0 0 0.02  0.05 0.02 0.01"/></asset>
<worldbody><body name="panda_link0" pos="0.1 0.2 0.3" quat="0.9 0.1 0.3 0.2">
  <body name="panda_link1" pos="0 0.1 0.3" quat="0.8 0.3 -0.2 0.1"><joint type="hinge" axis="0 0 1"/>
    <geom name="box" type="box" size="0.02 0.05 0.03" pos="0.01 0.02 0.03" quat="0.7 0.2 0.1 0.4"/>
    <geom name="ghost" type="box" size="0.1 0.1 0.1" contype="0" conaffinity="0"/>
    <body name="gripper_base" pos="0.05 0 0.1" quat="0.6 0 0.4 0.2">
      <geom name="cyl" type="cylinder" size="0.03 0.01" pos="0 0 0.02" quat="0.9 0.3 0 0"/>
      <geom name="ell" type="ellipsoid" size="0.02 0.05 0.03" pos="0.01 0 0" quat="0.5 0.5 0.5 0.5"/>
      <geom name="mesh" type="mesh" mesh="wedge" pos="0.02 0.01 0" quat="0.9 0 0.2 0.1"/>
    </body>
  </body></body></worldbody></mujoco>)";
  const auto m = twin::LoadMjcfString(xml, "proxy_types");
  auto d = twin::MakeData(*m);
  mj_kinematics(m.get(), d.get());
  const twin::CellIndex idx;  // IsRobotBody only looks at the body names
  const std::vector<CapsuleProxy> proxies = ReadRobotProxies(*m, idx);
  ASSERT_EQ(proxies.size(), 4u);  // "ghost" does not collide
  std::mt19937 rng(5);
  const int link1 = mj_name2id(m.get(), mjOBJ_BODY, "panda_link1");
  const Eigen::Isometry3d X_WL1 = Pose(d->xpos + 3 * link1, d->xmat + 9 * link1);
  for (const CapsuleProxy& p : proxies) {
    EXPECT_EQ(p.link, 1) << p.geom_name;
    const int g = mj_name2id(m.get(), mjOBJ_GEOM, p.geom_name.c_str());
    ExpectCovers(*m, *d, g, p, X_WL1, rng, false);
  }
  // The box's capsule: along its longest side, radius the half-diagonal of the other two.
  EXPECT_NEAR(proxies[0].radius_m, std::hypot(0.02, 0.03), 1e-12);
  EXPECT_NEAR((proxies[0].b_L - proxies[0].a_L).norm(), 2 * 0.05, 1e-12);
}

}  // namespace
}  // namespace twinpick::planner::kinematics
