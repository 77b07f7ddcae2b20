// The analytic capsule distances against MuJoCo's own collision functions (mjCOLLISIONFUNC with
// a large margin gives signed distances), analytic cases, and the normal as the gradient.
#include <array>
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "planner/kinematics/collision_model.h"
#include "twin/cell_model.h"

namespace twinpick::planner::kinematics {
namespace {

// Two mocap bodies: a box and a capsule (sizes rewritten per trial) for MuJoCo's collision functions.
constexpr const char* kPairXml = R"(
<mujoco><worldbody>
  <body name="A" mocap="true"><geom name="box" type="box" size="0.1 0.05 0.03"/></body>
  <body name="B" mocap="true"><geom name="cap" type="capsule" size="0.02 0.05"/></body>
  <body name="C" mocap="true"><geom name="cap2" type="capsule" size="0.02 0.05"/></body>
  <geom name="plane" type="plane" size="1 1 0.1" pos="0 0 -0.2" quat="0.95 0.2 0.1 0"/>
</worldbody></mujoco>)";

struct Mj {
  twin::ModelPtr m = twin::LoadMjcfString(kPairXml, "pair");
  twin::DataPtr d = twin::MakeData(*m);
  int box = mj_name2id(m.get(), mjOBJ_GEOM, "box"), cap = mj_name2id(m.get(), mjOBJ_GEOM, "cap");
  int cap2 = mj_name2id(m.get(), mjOBJ_GEOM, "cap2"), plane = mj_name2id(m.get(), mjOBJ_GEOM, "plane");
  // Smallest signed distance MuJoCo reports for geoms g1, g2 (normal from g1 to g2), margin 1 m.
  double Distance(int g1, int g2, Eigen::Vector3d* n_12 = nullptr) {
    std::array<mjContact, mjMAXCONPAIR> con{};
    const int type1 = m->geom_type[g1], type2 = m->geom_type[g2];
    const int k = mjCOLLISIONFUNC[type1][type2](m.get(), d.get(), con.data(), g1, g2, 1.0);
    double best = INFINITY;
    for (int i = 0; i < k; ++i) {
      if (con[i].dist < best) {
        best = con[i].dist;
        if (n_12) *n_12 = Eigen::Vector3d(con[i].frame[0], con[i].frame[1], con[i].frame[2]);
      }
    }
    return best;
  }
  Eigen::Vector3d GeomPos(int g) const { return Eigen::Vector3d(d->geom_xpos + 3 * g); }
  Eigen::Matrix3d GeomRot(int g) const { return Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d->geom_xmat + 9 * g); }
  // Segment of capsule geom g in the world.
  void Segment(int g, Eigen::Vector3d* a, Eigen::Vector3d* b) const {
    const Eigen::Vector3d z = GeomRot(g).col(2);
    *a = GeomPos(g) - m->geom_size[3 * g + 1] * z;
    *b = GeomPos(g) + m->geom_size[3 * g + 1] * z;
  }
};

Eigen::Quaterniond RandomRotation(std::mt19937& rng) {
  std::normal_distribution<double> n(0, 1);
  return Eigen::Quaterniond(n(rng), n(rng), n(rng), n(rng)).normalized();
}

void SetMocap(mjData* d, int i, const Eigen::Vector3d& p, const Eigen::Quaterniond& q) {
  for (int k = 0; k < 3; ++k) d->mocap_pos[3 * i + k] = p[k];
  d->mocap_quat[4 * i] = q.w();
  d->mocap_quat[4 * i + 1] = q.x();
  d->mocap_quat[4 * i + 2] = q.y();
  d->mocap_quat[4 * i + 3] = q.z();
}

TEST(PrimitiveDistance, CapsuleBoxMatchesMujocoIncludingShallowPenetration) {
  Mj mj;
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  int separated = 0, penetrating = 0;
  for (int trial = 0; trial < 3000; ++trial) {
    SetMocap(mj.d.get(), 0, Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.2, RandomRotation(rng));
    SetMocap(mj.d.get(), 1, Eigen::Vector3d(u(rng), u(rng), u(rng)), RandomRotation(rng));
    mj.m->geom_size[3 * mj.cap] = 0.005 + 0.05 * std::abs(u(rng));
    mj.m->geom_size[3 * mj.cap + 1] = 0.25 * std::abs(u(rng));
    mj_kinematics(mj.m.get(), mj.d.get());
    Eigen::Vector3d a, b, n_mj = Eigen::Vector3d::Zero();
    mj.Segment(mj.cap, &a, &b);
    Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
    X_WB.translation() = mj.GeomPos(mj.box);
    X_WB.linear() = mj.GeomRot(mj.box);
    const Eigen::Vector3d half(mj.m->geom_size + 3 * mj.box);
    const double r = mj.m->geom_size[3 * mj.cap];
    const PrimitiveDistance ours = CapsuleBoxDistance(a, b, r, X_WB, half);
    const double theirs = mj.Distance(mj.cap, mj.box, &n_mj);
    // Witness points: as far apart as the distance, along the normal.
    ASSERT_NEAR((ours.p_capsule_W - ours.p_other_W).dot(ours.normal_W), ours.distance_m, 1e-12);
    ASSERT_NEAR((ours.p_capsule_W - ours.p_other_W).norm(), std::abs(ours.distance_m), 1e-12);
    if (ours.distance_m > -r + 1e-6 && ours.distance_m < 0.9) {
      // Separated, or only the capsule's skin inside: the same exact signed distance as MuJoCo.
      ASSERT_LT(theirs, 1.0) << "trial " << trial;
      ASSERT_NEAR(ours.distance_m, theirs, 1e-6) << "trial " << trial;
      if (std::abs(ours.distance_m) > 1e-6) {
        ASSERT_LT((ours.normal_W + n_mj).norm(), 1e-5) << "trial " << trial;
      }
      (ours.distance_m < 0 ? penetrating : separated)++;
    }
  }
  EXPECT_GT(separated, 500);
  EXPECT_GT(penetrating, 20);
}

TEST(PrimitiveDistance, DeepPenetrationIsTheDeepestAxisPointsDepth) {
  // A vertical capsule poking 2 cm into a 5 cm thick slab (top face z = 0).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.45, 0, -0.025);
  const Eigen::Vector3d half(0.6, 0.7, 0.025);
  const PrimitiveDistance d =
      CapsuleBoxDistance(Eigen::Vector3d(0.3, 0.1, 0.05), Eigen::Vector3d(0.3, 0.1, -0.02), 0.01, X_WB, half);
  EXPECT_NEAR(d.distance_m, -0.03, 1e-12);
  EXPECT_LT((d.normal_W - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  EXPECT_LT((d.p_other_W - Eigen::Vector3d(0.3, 0.1, 0.0)).norm(), 1e-12);
  EXPECT_LT((d.p_capsule_W - Eigen::Vector3d(0.3, 0.1, -0.03)).norm(), 1e-12);
  // Lying flat 1 cm inside the top face: the whole axis is deepest, depth 1 cm + radius.
  const PrimitiveDistance flat =
      CapsuleBoxDistance(Eigen::Vector3d(0.2, 0, -0.01), Eigen::Vector3d(0.4, 0, -0.01), 0.02, X_WB, half);
  EXPECT_NEAR(flat.distance_m, -0.03, 1e-12);
  EXPECT_LT((flat.normal_W - Eigen::Vector3d::UnitZ()).norm(), 1e-12);
  // Through the slab's middle sideways near an edge: pushed out through the nearer side face.
  const PrimitiveDistance edge =
      CapsuleBoxDistance(Eigen::Vector3d(1.04, -0.1, -0.02), Eigen::Vector3d(1.04, 0.1, -0.03), 0.005, X_WB, half);
  EXPECT_NEAR(edge.distance_m, -0.01 - 0.005, 1e-12);
  EXPECT_LT((edge.normal_W - Eigen::Vector3d::UnitX()).norm(), 1e-12);
}

TEST(PrimitiveDistance, CapsuleCapsuleAndHalfspaceMatchMujoco) {
  Mj mj;
  std::mt19937 rng(2);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  for (int trial = 0; trial < 2000; ++trial) {
    SetMocap(mj.d.get(), 1, Eigen::Vector3d(u(rng), u(rng), u(rng)), RandomRotation(rng));
    SetMocap(mj.d.get(), 2, Eigen::Vector3d(u(rng), u(rng), u(rng)), RandomRotation(rng));
    mj.m->geom_size[3 * mj.cap + 1] = trial % 10 == 0 ? 0.0 : 0.2 * std::abs(u(rng));  // spheres too
    mj_kinematics(mj.m.get(), mj.d.get());
    Eigen::Vector3d a, b, c, e, n_mj = Eigen::Vector3d::Zero();
    mj.Segment(mj.cap, &a, &b);
    mj.Segment(mj.cap2, &c, &e);
    const double r = mj.m->geom_size[3 * mj.cap], r2 = mj.m->geom_size[3 * mj.cap2];
    // Capsule-capsule: normal from cap2 to cap = minus MuJoCo's (cap -> cap2).
    const PrimitiveDistance cc = CapsuleCapsuleDistance(a, b, r, c, e, r2);
    const double mj_cc = mj.Distance(mj.cap, mj.cap2, &n_mj);
    if (cc.distance_m < 0.9) {
      ASSERT_NEAR(cc.distance_m, mj_cc, 1e-9) << "trial " << trial;
      if (cc.distance_m > -r) {
        ASSERT_LT((cc.normal_W + n_mj).norm(), 1e-6) << "trial " << trial;
      }
    }
    // Capsule-plane (MuJoCo: plane first, normal from the plane to the capsule).
    const PrimitiveDistance hp = CapsuleHalfspaceDistance(a, b, r, mj.GeomPos(mj.plane), mj.GeomRot(mj.plane).col(2));
    const double mj_hp = mj.Distance(mj.plane, mj.cap, &n_mj);
    ASSERT_NEAR(hp.distance_m, mj_hp, 1e-9) << "trial " << trial;
    ASSERT_LT((hp.normal_W - n_mj).norm(), 1e-9);
  }
}

TEST(PrimitiveDistance, MovingTheCapsuleAlongTheNormalIncreasesTheDistanceAtRateOne) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.15, 0.15);
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.linear() = RandomRotation(rng).toRotationMatrix();
  const Eigen::Vector3d half(0.1, 0.05, 0.03);
  const Eigen::Vector3d c(0.05, -0.02, 0.01), e(-0.03, 0.04, 0.06);
  const Eigen::Vector3d p_plane(0, 0, -0.2), n_plane = Eigen::Vector3d(0.1, 0.2, 1).normalized();
  const double eps = 1e-6, r = 0.02;
  int checked = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d a(u(rng), u(rng), u(rng)), b = a + Eigen::Vector3d(u(rng), u(rng), u(rng));
    const auto box = [&](const Eigen::Vector3d& s) { return CapsuleBoxDistance(a + s, b + s, r, X_WB, half); };
    const auto cap = [&](const Eigen::Vector3d& s) { return CapsuleCapsuleDistance(a + s, b + s, r, c, e, 0.01); };
    const auto pla = [&](const Eigen::Vector3d& s) { return CapsuleHalfspaceDistance(a + s, b + s, r, p_plane, n_plane); };
    for (int kind = 0; kind < 3; ++kind) {
      const auto f = [&](const Eigen::Vector3d& s) { return kind == 0 ? box(s) : kind == 1 ? cap(s) : pla(s); };
      const PrimitiveDistance d0 = f(Eigen::Vector3d::Zero());
      // Separated and shallow penetration (deep box penetration is not smooth where faces tie).
      if (d0.distance_m <= -r + 1e-4 || std::abs(d0.distance_m) < 1e-5) continue;
      const double rate = (f(eps * d0.normal_W).distance_m - f(-eps * d0.normal_W).distance_m) / (2 * eps);
      ASSERT_NEAR(rate, 1.0, 1e-6) << "kind " << kind << " trial " << trial;
      ++checked;
    }
  }
  EXPECT_GT(checked, 3000);
}

}  // namespace
}  // namespace twinpick::planner::kinematics
