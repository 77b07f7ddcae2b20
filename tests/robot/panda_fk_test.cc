// Panda kinematics of the MJCF against an independent modified-DH implementation (FACTS §4).
#include <array>
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Franka's modified DH parameters a, alpha, d (metres, radians), joints 1..7 then the flange.
struct DhRow {
  double a_m, alpha_rad, d_m;
};
constexpr std::array<DhRow, 8> kDh = {{{0, 0, 0.333},
                                       {0, -kPi / 2, 0},
                                       {0, kPi / 2, 0.316},
                                       {0.0825, kPi / 2, 0},
                                       {-0.0825, -kPi / 2, 0.384},
                                       {0, kPi / 2, 0},
                                       {0.088, kPi / 2, 0},
                                       {0, 0, 0.107}}};
constexpr std::array<double, 7> kQMin = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
constexpr std::array<double, 7> kQMax = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};

// Flange pose X_WF = prod_i RotX(alpha_i) TransX(a_i) TransZ(d_i) RotZ(q_i), q_8 = 0.
Eigen::Isometry3d DhFlange(const std::array<double, 7>& q) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int i = 0; i < 8; ++i) {
    const double qi = i < 7 ? q[i] : 0.0;
    X = X * Eigen::AngleAxisd(kDh[i].alpha_rad, Eigen::Vector3d::UnitX()) *
        Eigen::Translation3d(kDh[i].a_m, 0, 0) * Eigen::Translation3d(0, 0, kDh[i].d_m) *
        Eigen::AngleAxisd(qi, Eigen::Vector3d::UnitZ());
  }
  return X;
}

class PandaFk : public ::testing::Test {
 protected:
  void SetUp() override {
    model_ = LoadCellModel(MjcfDir());
    data_ = MakeData(*model_);
    idx_ = CellIndex::Resolve(*model_);
  }
  // MuJoCo's flange site pose at arm configuration q.
  Eigen::Isometry3d MujocoFlange(const std::array<double, 7>& q) {
    for (int j = 0; j < 7; ++j) data_->qpos[idx_.arm_qpos[j]] = q[j];
    mj_kinematics(model_.get(), data_.get());
    return SitePose(idx_.flange_site);
  }
  Eigen::Isometry3d SitePose(int site) const {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    for (int r = 0; r < 3; ++r) {
      X.translation()(r) = data_->site_xpos[3 * site + r];
      for (int c = 0; c < 3; ++c) X.linear()(r, c) = data_->site_xmat[9 * site + 3 * r + c];
    }
    return X;
  }
  ModelPtr model_;
  DataPtr data_;
  CellIndex idx_;
};

double RotationErrorRad(const Eigen::Matrix3d& A, const Eigen::Matrix3d& B) {
  return Eigen::AngleAxisd(A.transpose() * B).angle();
}

TEST_F(PandaFk, FlangeMatchesModifiedDhAtRandomConfigurations) {
  std::mt19937 rng(20240611);
  double worst_pos_m = 0, worst_rot_rad = 0;
  for (int n = 0; n < 200; ++n) {
    // Uniform configuration inside the joint limits.
    std::array<double, 7> q{};
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(kQMin[j], kQMax[j])(rng);
    const Eigen::Isometry3d X_dh = DhFlange(q);
    const Eigen::Isometry3d X_mj = MujocoFlange(q);
    worst_pos_m = std::max(worst_pos_m, (X_dh.translation() - X_mj.translation()).norm());
    worst_rot_rad = std::max(worst_rot_rad, RotationErrorRad(X_dh.linear(), X_mj.linear()));
  }
  EXPECT_LE(worst_pos_m, 1e-5);
  EXPECT_LE(worst_rot_rad, 1e-5);
}

TEST_F(PandaFk, ReferenceFlangePositions) {
  // FACTS §4: three configurations with known flange positions; the flange z axis points down.
  struct Ref {
    std::array<double, 7> q;
    Eigen::Vector3d p_WF_m;
  };
  const std::array<Ref, 3> refs = {{{{0, 0, 0, 0, 0, 0, 0}, {0.088, 0, 0.926}},
                                    {{0, 0, 0, -kPi / 2, 0, kPi / 2, kPi / 4}, {0.5545, 0, 0.6245}},
                                    {kReadyPoseRad, {0.3069, 0, 0.5903}}}};
  for (const Ref& ref : refs) {
    const Eigen::Isometry3d X_mj = MujocoFlange(ref.q);
    EXPECT_LE((X_mj.translation() - ref.p_WF_m).norm(), 1e-4) << X_mj.translation().transpose();
    EXPECT_NEAR(X_mj.linear()(2, 2), -1.0, 1e-9);
    EXPECT_LE((DhFlange(ref.q).translation() - ref.p_WF_m).norm(), 1e-4);
  }
}

TEST_F(PandaFk, TcpIsTheDocumentedOffsetFromTheFlange) {
  // docs/cell_model.md: X_FT = RotZ(-pi/4) * TransZ(0.160) at every configuration.
  std::mt19937 rng(7);
  for (int n = 0; n < 20; ++n) {
    std::array<double, 7> q{};
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(kQMin[j], kQMax[j])(rng);
    const Eigen::Isometry3d X_WF = MujocoFlange(q);
    const Eigen::Isometry3d X_WT = SitePose(idx_.tcp_site);
    const Eigen::Isometry3d X_FT_expected =
        Eigen::Isometry3d(Eigen::AngleAxisd(-kPi / 4, Eigen::Vector3d::UnitZ())) * Eigen::Translation3d(0, 0, 0.160);
    const Eigen::Isometry3d X_FT = X_WF.inverse() * X_WT;
    EXPECT_LE((X_FT.translation() - X_FT_expected.translation()).norm(), 1e-9);
    EXPECT_LE(RotationErrorRad(X_FT.linear(), X_FT_expected.linear()), 1e-9);
  }
}

TEST_F(PandaFk, ReadyPoseHasTheTcpPointingDownWithClosingAxisAlongWorldY) {
  mj_resetData(model_.get(), data_.get());
  SetReadyPose(*model_, *data_, idx_);
  const Eigen::Isometry3d X_WT = SitePose(idx_.tcp_site);
  EXPECT_NEAR(X_WT.linear()(2, 2), -1.0, 1e-9);               // z_T = -z_W
  EXPECT_NEAR(std::abs(X_WT.linear()(1, 1)), 1.0, 1e-9);      // y_T = +-y_W
  EXPECT_NEAR(X_WT.translation()(2), 0.5903 - 0.160, 1e-4);  // flange height minus 0.160 m
}

}  // namespace
}  // namespace twinpick::twin
