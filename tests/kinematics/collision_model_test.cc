// CollisionModel on the cell: the environment it reads, ClosePairs against MuJoCo's collision
// functions between the same geoms (distance and completeness of the culling), clouds against
// brute force, convex hulls, joint-space distance rates, self-collision, SetIgnored.
#include "planner/kinematics/collision_model.h"

#include <array>
#include <map>
#include <memory>
#include <set>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/kinematics/kin_test_support.h"
#include "tests/twin/cell_fixture.h"
#include "common/input_error.h"

namespace twinpick::planner::kinematics {
namespace {

using testing::MujocoKinematics;
using testing::PointSegmentDistance;

class CollisionModelTest : public ::testing::Test {
 protected:
  // The cell plus one obstacle box and one object (which must not become an environment shape).
  static void SetUpTestSuite() {
    const std::string xml =
        "<worldbody><body name=\"obstacle_0\" pos=\"0.40 -0.22 0.085\"><geom name=\"obstacle_0_geom\" "
        "type=\"box\" size=\"0.025 0.05 0.085\"/></body></worldbody>" +
        twinpick::testing::CylinderObjectXml(0, 0.03, 0.1, 0.2, "0.5 0.15 0");
    model_ = twinpick::testing::CellWith(xml).release();
    idx_ = twin::CellIndex::Resolve(*model_);
    kin_ = new ArmKinematics(*model_, idx_);
  }
  static void TearDownTestSuite() {
    delete kin_;
    mj_deleteModel(model_);
  }
  void SetUp() override {
    data_ = twin::MakeData(*model_);
    cm_ = std::make_unique<CollisionModel>(*model_, idx_, *kin_);
  }
  ArmKinematics::Frames FramesAt(const Vector7d& q) const {
    ArmKinematics::Frames f;
    kin_->ComputeFrames(q, &f);
    return f;
  }
  int Shape(const std::string& name) const {
    for (int s = 0; s < cm_->num_shapes(); ++s) {
      if (cm_->shape_name(s) == name) return s;
    }
    return -1;
  }
  int Geom(const std::string& name) const { return mj_name2id(model_, mjOBJ_GEOM, name.c_str()); }
  // MuJoCo's smallest signed distance between geoms g1 and g2 (margin 1 m), after kinematics.
  double MujocoDistance(int g1, int g2) {
    std::array<mjContact, mjMAXCONPAIR> con{};
    const int k = mjCOLLISIONFUNC[model_->geom_type[g1]][model_->geom_type[g2]](model_, data_.get(), con.data(), g1, g2, 1.0);
    double best = INFINITY;
    for (int i = 0; i < k; ++i) best = std::min(best, static_cast<double>(con[i].dist));
    return best;
  }
  // Configurations that bring the arm near the table: random ones with the TCP below 25 cm.
  std::vector<Vector7d> LowConfigurations(int n, unsigned seed) const {
    std::mt19937 rng(seed);
    std::vector<Vector7d> out;
    while (static_cast<int>(out.size()) < n) {
      const Vector7d q = testing::RandomConfiguration(*kin_, rng);
      if (kin_->TcpPose(q).translation().z() < 0.25) out.push_back(q);
    }
    return out;
  }
  static inline mjModel* model_ = nullptr;
  static inline twin::CellIndex idx_;
  static inline ArmKinematics* kin_ = nullptr;
  twin::DataPtr data_;
  std::unique_ptr<CollisionModel> cm_;
};

TEST_F(CollisionModelTest, EnvironmentIsTheStaticCollisionGeoms) {
  std::set<std::string> names;
  for (int s = 0; s < cm_->num_shapes(); ++s) names.insert(cm_->shape_name(s));
  EXPECT_EQ(names, (std::set<std::string>{"floor", "table_top", "rack_top", "rack_leg", "obstacle_0_geom"}));
  EXPECT_THROW(cm_->shape_name(cm_->num_shapes()), twinpick::InputError);
}

TEST_F(CollisionModelTest, ClosePairsMatchMujocoAndMissNothing) {
  // Robot capsules against the boxes and the floor: same distances as MuJoCo, and every pair
  // MuJoCo puts below the threshold is reported (the AABB culling drops nothing).
  const double threshold = 0.08;
  int compared = 0, penetrating = 0;
  for (const Vector7d& q : LowConfigurations(150, 21)) {
    MujocoKinematics(*model_, *data_, idx_, q);
    const auto pairs = cm_->ClosePairs(FramesAt(q), threshold);
    std::map<std::pair<int, int>, double> found;
    for (const ProximityPair& p : pairs) {
      ASSERT_LT(p.distance_m, threshold);
      ASSERT_TRUE(found.emplace(std::make_pair(p.proxy, p.shape), p.distance_m).second) << "duplicate pair";
      // Witness points and normal agree with the distance.
      ASSERT_NEAR((p.p_robot_W - p.p_env_W).dot(p.normal_W), p.distance_m, 1e-9);
    }
    for (int i = 0; i < static_cast<int>(kin_->proxies().size()); ++i) {
      const CapsuleProxy& proxy = kin_->proxies()[i];
      const int g = Geom(proxy.geom_name);
      if (model_->geom_type[g] != mjGEOM_CAPSULE || proxy.link == 0) continue;
      for (int s = 0; s < cm_->num_shapes(); ++s) {
        const int e = Geom(cm_->shape_name(s));
        const double mj = model_->geom_type[e] == mjGEOM_PLANE ? MujocoDistance(e, g) : MujocoDistance(g, e);
        const auto it = found.find({i, s});
        if (mj < threshold - 1e-6) {
          ASSERT_NE(it, found.end()) << proxy.geom_name << " vs " << cm_->shape_name(s) << " at " << mj;
        }
        if (it == found.end()) continue;
        // MuJoCo's depth differs only once the capsule's axis is inside the box.
        if (it->second > -proxy.radius_m) {
          ASSERT_NEAR(it->second, mj, 1e-6) << proxy.geom_name << " vs " << cm_->shape_name(s);
          ++compared;
          penetrating += it->second < 0;
        }
      }
    }
  }
  EXPECT_GT(compared, 200);
  EXPECT_GT(penetrating, 10);
}

TEST_F(CollisionModelTest, DistanceRatesAreTheNormalTimesThePointJacobian) {
  // d(q + h e_j) - d(q - h e_j) = 2 h n^T J_p e_j for every separated pair (table, rack, a
  // cloud and a hull), i.e. what differential IK assumes.
  const Vector7d q_ready = testing::ReadyConfiguration();
  const Eigen::Vector3d p_T = kin_->TcpPose(q_ready).translation();
  std::vector<Eigen::Vector3d> cloud, hull;
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> u(-0.04, 0.04);
  for (int k = 0; k < 400; ++k) cloud.push_back(p_T + Eigen::Vector3d(0.12 + u(rng), u(rng), -0.1 + u(rng)));
  for (int k = 0; k < 30; ++k) hull.push_back(p_T + Eigen::Vector3d(-0.12 + u(rng), u(rng), -0.08 + u(rng)));
  cm_->AddPointCloud(cloud, 0.01, "cloud");
  cm_->AddConvexHull(hull, "hull");
  std::set<std::string> kinds;
  std::mt19937 rq(5);
  std::uniform_real_distribution<double> dq(-0.3, 0.3);
  for (int trial = 0; trial < 40; ++trial) {
    Vector7d q = q_ready;
    for (int j = 0; j < 7; ++j) q[j] += dq(rq);
    const ArmKinematics::Frames f = FramesAt(q);
    for (const ProximityPair& p : cm_->ClosePairs(f, 0.15)) {
      if (p.distance_m < 1e-4) continue;
      const Jacobian3x7 J = kin_->PointJacobian(f, kin_->proxies()[p.proxy].link, p.p_robot_W);
      // GJK's iterative distance needs a longer step than the closed forms.
      const bool gjk = cm_->shape_name(p.shape) == "hull";
      const double h = gjk ? 1e-4 : 1e-6, tol = gjk ? 1e-3 : 1e-6;  // GJK witnesses: ~1e-3 rad
      for (int j = 0; j < 7; ++j) {
        Vector7d qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        double dp = NAN, dm = NAN;
        for (const ProximityPair& x : cm_->ClosePairs(FramesAt(qp), 0.2)) {
          if (x.proxy == p.proxy && x.shape == p.shape) dp = x.distance_m;
        }
        for (const ProximityPair& x : cm_->ClosePairs(FramesAt(qm), 0.2)) {
          if (x.proxy == p.proxy && x.shape == p.shape) dm = x.distance_m;
        }
        ASSERT_NEAR((dp - dm) / (2 * h), p.normal_W.dot(J.col(j)), tol)
            << kin_->proxies()[p.proxy].geom_name << " vs " << cm_->shape_name(p.shape) << " joint " << j;
      }
      kinds.insert(cm_->shape_name(p.shape));
    }
  }
  EXPECT_TRUE(kinds.count("cloud") && kinds.count("hull")) << "the test never reached both objects";
}

TEST_F(CollisionModelTest, CloudPairsMatchBruteForceOverTheDownsampledPoints) {
  // A 6 cm cube's surface under the gripper, 3000 raw points, 1 cm voxels.
  const Vector7d q_ready = testing::ReadyConfiguration();
  const Eigen::Vector3d c = kin_->TcpPose(q_ready).translation() - Eigen::Vector3d(0, 0, 0.06);
  std::mt19937 rng(6);
  std::uniform_real_distribution<double> u(-0.03, 0.03);
  std::vector<Eigen::Vector3d> raw;
  for (int k = 0; k < 3000; ++k) {
    Eigen::Vector3d p(u(rng), u(rng), u(rng));
    p[k % 3] = k % 2 ? 0.03 : -0.03;
    raw.push_back(c + p);
  }
  const double voxel = 0.01, threshold = 0.1;
  const int s = cm_->AddPointCloud(raw, voxel, "cube");
  EXPECT_EQ(cm_->shape_name(s), "cube");
  const std::vector<Eigen::Vector3d> pts = VoxelDownsample(raw, voxel);
  EXPECT_GT(pts.size(), 150u);
  EXPECT_LT(pts.size(), 400u);
  const double rp = CollisionModel::CloudPointRadius(voxel);
  std::mt19937 rq(7);
  std::uniform_real_distribution<double> dq(-0.4, 0.4);
  int reported = 0;
  for (int trial = 0; trial < 30; ++trial) {
    Vector7d q = q_ready;
    for (int j = 0; j < 7; ++j) q[j] += trial ? dq(rq) : 0.0;
    const ArmKinematics::Frames f = FramesAt(q);
    std::map<int, ProximityPair> got;
    for (const ProximityPair& p : cm_->ClosePairs(f, threshold)) {
      if (p.shape == s) got[p.proxy] = p;
    }
    for (int i = 0; i < static_cast<int>(kin_->proxies().size()); ++i) {
      const CapsuleProxy& pr = kin_->proxies()[i];
      if (pr.link == 0) continue;
      const Eigen::Vector3d a = f.X_WL[pr.link] * pr.a_L, b = f.X_WL[pr.link] * pr.b_L;
      double best = INFINITY;
      for (const Eigen::Vector3d& x : pts) best = std::min(best, PointSegmentDistance(x, a, b) - pr.radius_m - rp);
      const auto it = got.find(i);
      ASSERT_EQ(best < threshold, it != got.end()) << pr.geom_name << " brute " << best;
      if (it != got.end()) {
        ASSERT_NEAR(it->second.distance_m, best, 1e-12);
        ++reported;
      }
    }
  }
  EXPECT_GT(reported, 50);
}

TEST_F(CollisionModelTest, VoxelDownsampleAveragesEachOccupiedVoxel) {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-0.1, 0.1);
  std::vector<Eigen::Vector3d> raw;
  for (int k = 0; k < 2000; ++k) raw.emplace_back(u(rng), u(rng), u(rng));
  const double voxel = 0.03;
  // Brute force: group by voxel index.
  std::map<std::array<long, 3>, std::pair<Eigen::Vector3d, int>> cells;
  for (const Eigen::Vector3d& p : raw) {
    auto& cell = cells[{static_cast<long>(std::floor(p.x() / voxel)), static_cast<long>(std::floor(p.y() / voxel)),
                        static_cast<long>(std::floor(p.z() / voxel))}];
    if (cell.second == 0) cell.first.setZero();
    cell.first += p;
    cell.second++;
  }
  const std::vector<Eigen::Vector3d> out = VoxelDownsample(raw, voxel);
  ASSERT_EQ(out.size(), cells.size());
  size_t k = 0;
  for (const auto& [key, sum] : cells) ASSERT_LT((out[k++] - sum.first / sum.second).norm(), 1e-12);
  EXPECT_EQ(VoxelDownsample(raw, 0.0).size(), raw.size());
  EXPECT_THROW(VoxelDownsample(raw, -0.01), twinpick::InputError);
}

TEST_F(CollisionModelTest, ConvexHullOfABoxMatchesTheBoxIncludingPenetration) {
  // The hull of a box's corners plus interior points is the box: same distances (GJK/EPA tolerance).
  Eigen::Isometry3d X_WB = Eigen::Isometry3d::Identity();
  X_WB.translation() = Eigen::Vector3d(0.45, 0.1, 0.05);
  X_WB.linear() = Eigen::AngleAxisd(0.4, Eigen::Vector3d(0.2, 0.3, 1).normalized()).toRotationMatrix();
  const Eigen::Vector3d half(0.04, 0.03, 0.05);
  std::vector<Eigen::Vector3d> v;
  for (int k = 0; k < 8; ++k) v.push_back(X_WB * Eigen::Vector3d(k & 1 ? half.x() : -half.x(), k & 2 ? half.y() : -half.y(), k & 4 ? half.z() : -half.z()));
  std::mt19937 rng(9);
  std::uniform_real_distribution<double> u(-0.9, 0.9);
  for (int k = 0; k < 40; ++k) v.push_back(X_WB * Eigen::Vector3d(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z()));
  const int s = cm_->AddConvexHull(v, "box_hull");
  int separated = 0, penetrating = 0;
  for (const Vector7d& q : LowConfigurations(300, 10)) {
    const ArmKinematics::Frames f = FramesAt(q);
    for (const ProximityPair& p : cm_->ClosePairs(f, 0.05)) {
      if (p.shape != s) continue;
      const CapsuleProxy& pr = kin_->proxies()[p.proxy];
      const Eigen::Vector3d a = f.X_WL[pr.link] * pr.a_L, b = f.X_WL[pr.link] * pr.b_L;
      const PrimitiveDistance ref = CapsuleBoxDistance(a, b, pr.radius_m, X_WB, half);
      if (ref.distance_m > 1e-3) {
        ASSERT_NEAR(p.distance_m, ref.distance_m, 1e-6) << pr.geom_name;
        ASSERT_LT((p.normal_W - ref.normal_W).norm(), 1e-3) << pr.geom_name;
        ++separated;
      } else if (ref.distance_m < -1e-3 && ref.distance_m > -pr.radius_m) {
        // Shallow penetration: EPA's depth is the exact one here; witnesses along the normal.
        ASSERT_NEAR(p.distance_m, ref.distance_m, 1e-4) << pr.geom_name;
        ASSERT_LT((p.normal_W - ref.normal_W).norm(), 1e-2) << pr.geom_name;
        ASSERT_NEAR((p.p_robot_W - p.p_env_W).dot(p.normal_W), p.distance_m, 1e-4) << pr.geom_name;
        ++penetrating;
      }
    }
  }
  EXPECT_GT(separated, 20);
  EXPECT_GT(penetrating, 3);
  EXPECT_THROW(cm_->AddConvexHull({Eigen::Vector3d::Zero(), Eigen::Vector3d::UnitX(), Eigen::Vector3d::UnitY()}, "flat"),
               twinpick::InputError);
}

TEST_F(CollisionModelTest, SelfCollisionReadyPoseFreeFoldedPoseReported) {
  // The checked pairs: links at least two apart, a good share of all pairs.
  const auto& proxies = kin_->proxies();
  for (const auto& [i, j] : cm_->self_pairs()) ASSERT_GE(std::abs(proxies[i].link - proxies[j].link), 2);
  EXPECT_GT(cm_->self_pairs().size(), 150u);
  // Ready: free with a margin of 5 mm, also for InCollision.
  const ArmKinematics::Frames ready = FramesAt(testing::ReadyConfiguration());
  EXPECT_TRUE(cm_->CloseSelfPairs(ready, 0.005).empty());
  EXPECT_FALSE(cm_->InCollision(ready, 0.0));
  // Random configurations: every self pair as MuJoCo's capsule-capsule distance; some collide.
  std::mt19937 rng(12);
  int colliding_configs = 0;
  for (int trial = 0; trial < 400; ++trial) {
    const Vector7d q = testing::RandomConfiguration(*kin_, rng);
    MujocoKinematics(*model_, *data_, idx_, q);
    const ArmKinematics::Frames f = FramesAt(q);
    const auto pairs = cm_->CloseSelfPairs(f, 0.02);
    bool hit = false;
    for (const SelfPair& p : pairs) {
      const int ga = Geom(proxies[p.proxy_a].geom_name), gb = Geom(proxies[p.proxy_b].geom_name);
      if (model_->geom_type[ga] != mjGEOM_CAPSULE || model_->geom_type[gb] != mjGEOM_CAPSULE) continue;
      ASSERT_NEAR(p.distance_m, MujocoDistance(ga, gb), 1e-9);
      ASSERT_NEAR((p.p_a_W - p.p_b_W).dot(p.normal_W), p.distance_m, 1e-9);
      hit = hit || p.distance_m < 0;
    }
    if (hit) {
      ++colliding_configs;
      EXPECT_TRUE(cm_->InCollision(f, 0.0));
    }
  }
  EXPECT_GT(colliding_configs, 10);
  // A hand-folded pose: elbow fully bent, the hand turned back onto the upper arm.
  Vector7d folded;
  folded << 0.0, 0.3, 0.0, -3.0, 0.0, 0.3, 0.0;
  EXPECT_FALSE(cm_->CloseSelfPairs(FramesAt(folded), 0.0).empty());
}

TEST_F(CollisionModelTest, SetIgnoredHidesAShapeFromTheChosenLinksOnly) {
  // A low configuration where link 7 (the gripper) and another link are near the table.
  const int table = Shape("table_top");
  ASSERT_GE(table, 0);
  const auto count = [&](const ArmKinematics::Frames& f, bool link7) {
    int n = 0;
    for (const ProximityPair& p : cm_->ClosePairs(f, 0.3)) {
      if (p.shape == table && (kin_->proxies()[p.proxy].link == 7) == link7) ++n;
    }
    return n;
  };
  const ArmKinematics::Frames f = FramesAt(LowConfigurations(1, 13)[0]);
  const int n7 = count(f, true), n_other = count(f, false);
  ASSERT_GT(n7, 0);
  ASSERT_GT(n_other, 0);
  cm_->SetIgnored(table, {7}, true);
  EXPECT_EQ(count(f, true), 0);
  EXPECT_EQ(count(f, false), n_other);
  cm_->SetIgnored(table, {7}, false);
  EXPECT_EQ(count(f, true), n7);
  EXPECT_THROW(cm_->SetIgnored(table, {8}, true), twinpick::InputError);
  EXPECT_THROW(cm_->SetIgnored(-1, {7}, true), twinpick::InputError);
  // The fixed base never appears: its contact with the table is by construction.
  for (const ProximityPair& p : cm_->ClosePairs(f, 1.0)) EXPECT_NE(kin_->proxies()[p.proxy].link, 0);
}

TEST_F(CollisionModelTest, PenetratingTheTableGivesANegativeDistanceAndInCollision) {
  // Find a configuration whose gripper dips 1-3 cm into the table (deterministic search).
  const int table = Shape("table_top");
  for (const Vector7d& q : LowConfigurations(400, 14)) {
    const ArmKinematics::Frames f = FramesAt(q);
    for (const ProximityPair& p : cm_->ClosePairs(f, 0.0)) {
      if (p.shape != table || p.distance_m > -0.01 || p.distance_m < -0.03) continue;
      EXPECT_TRUE(cm_->InCollision(f, 0.0));
      EXPECT_GT(p.normal_W.z(), 0.99);               // out of the table top, upward
      EXPECT_NEAR(p.p_env_W.z(), 0.0, 1e-9);         // witness on the top face
      EXPECT_NEAR(p.p_robot_W.z(), p.distance_m, 1e-9);
      return;
    }
  }
  FAIL() << "no configuration penetrating the table found";
}

}  // namespace
}  // namespace twinpick::planner::kinematics
