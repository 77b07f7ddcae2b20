// ArmKinematics against MuJoCo (link frames, TCP site, joint axes, mj_jacSite) and against
// finite differences (TCP, point and frame Jacobians).
#include "planner/kinematics/arm_kinematics.h"

#include <memory>
#include <vector>

#include <gtest/gtest.h>

#include "tests/kinematics/kin_test_support.h"
#include "common/input_error.h"

namespace twinpick::planner::kinematics {
namespace {

using testing::MujocoKinematics;
using testing::Pose;
using testing::RandomConfiguration;

class ArmKinematicsTest : public ::testing::Test {
 protected:
  // One compiled cell for the whole suite (compiling takes most of a test's time).
  static void SetUpTestSuite() {
    model_ = twin::LoadCellModel(twin::MjcfDir()).release();
    idx_ = twin::CellIndex::Resolve(*model_);
    kin_ = new ArmKinematics(*model_, idx_);
  }
  static void TearDownTestSuite() {
    delete kin_;
    mj_deleteModel(model_);
  }
  void SetUp() override { data_ = twin::MakeData(*model_); }
  int LinkBody(int i) const {
    return mj_name2id(model_, mjOBJ_BODY, ("panda_link" + std::to_string(i)).c_str());
  }
  static inline mjModel* model_ = nullptr;
  static inline twin::CellIndex idx_;
  static inline ArmKinematics* kin_ = nullptr;
  twin::DataPtr data_;
};

// Rotation vector of R (log map).
Eigen::Vector3d Log(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

TEST_F(ArmKinematicsTest, JointLimitsAreTheModelsRanges) {
  for (int j = 0; j < 7; ++j) {
    const int jid = idx_.arm_joint[j];
    EXPECT_DOUBLE_EQ(kin_->q_min_rad()[j], model_->jnt_range[2 * jid]);
    EXPECT_DOUBLE_EQ(kin_->q_max_rad()[j], model_->jnt_range[2 * jid + 1]);
  }
}

TEST_F(ArmKinematicsTest, EveryLinkAndTheTcpMatchMujocoAtRandomConfigurations) {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 200; ++trial) {
    const Vector7d q = RandomConfiguration(*kin_, rng);
    MujocoKinematics(*model_, *data_, idx_, q);
    ArmKinematics::Frames f;
    kin_->ComputeFrames(q, &f);
    // Link frames 0..7.
    for (int i = 0; i <= 7; ++i) {
      const int b = LinkBody(i);
      const Eigen::Isometry3d X_mj = Pose(data_->xpos + 3 * b, data_->xmat + 9 * b);
      ASSERT_LT((f.X_WL[i].translation() - X_mj.translation()).norm(), 1e-9) << "link " << i;
      ASSERT_LT((f.X_WL[i].linear() - X_mj.linear()).norm(), 1e-9) << "link " << i;
    }
    // Joint axes and anchors.
    for (int j = 0; j < 7; ++j) {
      const int jid = idx_.arm_joint[j];
      ASSERT_LT((f.axis_W[j] - Eigen::Vector3d(data_->xaxis + 3 * jid)).norm(), 1e-9);
      ASSERT_LT((f.origin_W[j] - Eigen::Vector3d(data_->xanchor + 3 * jid)).norm(), 1e-9);
    }
    // TCP site, also through TcpPose and TcpPoseAndJacobian.
    const int s = idx_.tcp_site;
    const Eigen::Isometry3d X_mj = Pose(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
    ASSERT_LT((f.X_WT.translation() - X_mj.translation()).norm(), 1e-9);
    ASSERT_LT((f.X_WT.linear() - X_mj.linear()).norm(), 1e-9);
    ASSERT_LT((kin_->TcpPose(q).matrix() - f.X_WT.matrix()).norm(), 1e-15);
    Eigen::Isometry3d X_WT;
    Jacobian6x7 J;
    kin_->TcpPoseAndJacobian(q, &X_WT, &J);
    ASSERT_LT((X_WT.matrix() - f.X_WT.matrix()).norm(), 1e-15);
  }
}

TEST_F(ArmKinematicsTest, TcpInLinkSevenIsTheSiteAtTheGrippersOpenConfiguration) {
  // At qpos0 (gripper open), MuJoCo's site in link 7 equals X_L7T.
  mj_kinematics(model_, data_.get());
  const int b7 = LinkBody(7), s = idx_.tcp_site;
  const Eigen::Isometry3d X_L7T = Pose(data_->xpos + 3 * b7, data_->xmat + 9 * b7).inverse() *
                                  Pose(data_->site_xpos + 3 * s, data_->site_xmat + 9 * s);
  EXPECT_LT((X_L7T.matrix() - kin_->X_L7T().matrix()).norm(), 1e-12);
  // The flange is 0.107 m along link 7's z and the TCP 0.160 m beyond it (mjcf/robotiq_2f85_body.xml).
  EXPECT_NEAR(kin_->X_L7T().translation().z(), 0.107 + 0.160, 1e-12);
}

TEST_F(ArmKinematicsTest, TcpJacobianMatchesMujocoJacSite) {
  std::mt19937 rng(11);
  std::vector<mjtNum> jacp(3 * model_->nv), jacr(3 * model_->nv);
  for (int trial = 0; trial < 100; ++trial) {
    const Vector7d q = RandomConfiguration(*kin_, rng);
    MujocoKinematics(*model_, *data_, idx_, q);
    mj_jacSite(model_, data_.get(), jacp.data(), jacr.data(), idx_.tcp_site);
    Eigen::Isometry3d X_WT;
    Jacobian6x7 J;
    kin_->TcpPoseAndJacobian(q, &X_WT, &J);
    for (int j = 0; j < 7; ++j) {
      for (int k = 0; k < 3; ++k) {
        ASSERT_NEAR(J(k, j), jacr[k * model_->nv + idx_.arm_dof[j]], 1e-9) << "angular row " << k << " col " << j;
        ASSERT_NEAR(J(3 + k, j), jacp[k * model_->nv + idx_.arm_dof[j]], 1e-9) << "linear row " << k << " col " << j;
      }
    }
  }
}

TEST_F(ArmKinematicsTest, TcpJacobianMatchesFiniteDifferences) {
  std::mt19937 rng(13);
  const double h = 1e-6;
  for (int trial = 0; trial < 50; ++trial) {
    const Vector7d q = RandomConfiguration(*kin_, rng);
    Eigen::Isometry3d X;
    Jacobian6x7 J;
    kin_->TcpPoseAndJacobian(q, &X, &J);
    for (int j = 0; j < 7; ++j) {
      // Central differences: v from the position, w from the rotation (R+ R-^T = exp(2h w)).
      Vector7d qp = q, qm = q;
      qp[j] += h;
      qm[j] -= h;
      const Eigen::Isometry3d Xp = kin_->TcpPose(qp), Xm = kin_->TcpPose(qm);
      const Eigen::Vector3d v = (Xp.translation() - Xm.translation()) / (2 * h);
      const Eigen::Vector3d w = Log(Xp.linear() * Xm.linear().transpose()) / (2 * h);
      ASSERT_LT((J.block<3, 1>(0, j) - w).norm(), 1e-7) << "angular col " << j;
      ASSERT_LT((J.block<3, 1>(3, j) - v).norm(), 1e-7) << "linear col " << j;
    }
  }
}

TEST_F(ArmKinematicsTest, PointAndFrameJacobiansMatchFiniteDifferences) {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(-0.2, 0.2);
  const double h = 1e-6;
  for (int trial = 0; trial < 20; ++trial) {
    const Vector7d q = RandomConfiguration(*kin_, rng);
    ArmKinematics::Frames f;
    kin_->ComputeFrames(q, &f);
    for (int link = 0; link <= 7; ++link) {
      // A point fixed on the link, followed through +-h joint steps.
      const Eigen::Vector3d p_L(u(rng), u(rng), u(rng));
      const Eigen::Vector3d p_W = f.X_WL[link] * p_L;
      const Jacobian3x7 Jp = kin_->PointJacobian(f, link, p_W);
      const Jacobian6x7 Jf = kin_->FrameJacobian(f, link, p_W);
      ASSERT_LT((Jf.bottomRows<3>() - Jp).norm(), 1e-15);
      for (int j = 0; j < 7; ++j) {
        Vector7d qp = q, qm = q;
        qp[j] += h;
        qm[j] -= h;
        ArmKinematics::Frames fp, fm;
        kin_->ComputeFrames(qp, &fp);
        kin_->ComputeFrames(qm, &fm);
        const Eigen::Vector3d v = (fp.X_WL[link] * p_L - fm.X_WL[link] * p_L) / (2 * h);
        const Eigen::Vector3d w = Log(fp.X_WL[link].linear() * fm.X_WL[link].linear().transpose()) / (2 * h);
        ASSERT_LT((Jp.col(j) - v).norm(), 1e-7) << "link " << link << " joint " << j;
        ASSERT_LT((Jf.block<3, 1>(0, j) - w).norm(), 1e-7) << "link " << link << " joint " << j;
      }
    }
  }
  ArmKinematics::Frames f;
  kin_->ComputeFrames(testing::ReadyConfiguration(), &f);
  EXPECT_THROW(kin_->PointJacobian(f, 8, Eigen::Vector3d::Zero()), twinpick::InputError);
  EXPECT_THROW(kin_->FrameJacobian(f, -1, Eigen::Vector3d::Zero()), twinpick::InputError);
}

TEST_F(ArmKinematicsTest, ReadyPoseFlangeIsFrankasReference) {
  // FACTS §4: the flange at (0.3069, 0, 0.5903) m pointing straight down in the ready pose.
  ArmKinematics::Frames f;
  kin_->ComputeFrames(testing::ReadyConfiguration(), &f);
  const Eigen::Vector3d p_flange = f.X_WL[7] * Eigen::Vector3d(0, 0, 0.107);
  EXPECT_NEAR(p_flange.x(), 0.3069, 1e-4);
  EXPECT_NEAR(p_flange.y(), 0.0, 1e-9);
  EXPECT_NEAR(p_flange.z(), 0.5903, 1e-4);
  EXPECT_NEAR(f.X_WT.linear().col(2).z(), -1.0, 1e-9);
}

}  // namespace
}  // namespace twinpick::planner::kinematics
