// The noise process: schedule, displacement targets with the gripper symmetry, ApplyTwist, and the
// reverse process driven by the exact targets landing on the grasp.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "planner/learning/diffusion_process.h"
#include "planner/learning/grasp_networks.h"

namespace twinpick::planner::learning {
namespace {

Eigen::Isometry3d Pose(const Eigen::Vector3d& p, const Eigen::Matrix3d& R) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = p;
  return X;
}

TEST(ApplyTwist, PureRotationTurnsAboutTheTcp) {
  const Eigen::Isometry3d X = Pose(Eigen::Vector3d(0.5, 0.1, 0.2), Eigen::Matrix3d::Identity());
  Vector6d V = Vector6d::Zero();
  V[2] = M_PI / 2;  // about z_W
  const Eigen::Isometry3d Y = ApplyTwist(X, V, 1.0);
  EXPECT_TRUE(Y.translation().isApprox(X.translation()));
  EXPECT_TRUE((Y.linear() * Eigen::Vector3d::UnitX()).isApprox(Eigen::Vector3d::UnitY(), 1e-12));
  // Half the time, half the angle.
  const Eigen::Isometry3d H = ApplyTwist(X, V, 0.5);
  EXPECT_NEAR(Eigen::AngleAxisd(H.linear()).angle(), M_PI / 4, 1e-12);
}

TEST(ApplyTwist, PureTranslationAndComposition) {
  const Eigen::Matrix3d R = Eigen::AngleAxisd(0.3, Eigen::Vector3d(1, 2, 3).normalized()).toRotationMatrix();
  const Eigen::Isometry3d X = Pose(Eigen::Vector3d(0.1, 0.2, 0.3), R);
  Vector6d V = Vector6d::Zero();
  V.tail<3>() = Eigen::Vector3d(0.01, -0.02, 0.03);
  const Eigen::Isometry3d Y = ApplyTwist(X, V, 2.0);
  EXPECT_TRUE(Y.linear().isApprox(R));
  EXPECT_TRUE(Y.translation().isApprox(Eigen::Vector3d(0.12, 0.16, 0.36)));
  // Two steps of dt/2 of a twist with a fixed world axis equal one step of dt.
  Vector6d W;
  W << 0.2, -0.1, 0.4, 0.01, 0.02, -0.03;
  const Eigen::Isometry3d A = ApplyTwist(ApplyTwist(X, W, 0.5), W, 0.5), B = ApplyTwist(X, W, 1.0);
  EXPECT_TRUE(A.matrix().isApprox(B.matrix(), 1e-12));
}

TEST(DiffusionProcess, ScheduleEndsAndStepFractions) {
  EXPECT_EQ(ScheduleFraction(0), 0.0);
  EXPECT_EQ(ScheduleFraction(kDiffusionSteps), 1.0);
  EXPECT_DOUBLE_EQ(StepFraction(1), 1.0);
  EXPECT_NEAR(StepFraction(kDiffusionSteps), 1.0 / kDiffusionSteps, 1e-12);
  EXPECT_EQ(NoiseRotationStd_rad(0), 0.0);
}

TEST(DiffusionProcess, ReverseScheduleSpansTheKStepScheduleEvenly) {
  // Every k for K steps; fewer steps: descending from K to >= 1, distinct, evenly spaced.
  const std::vector<int> all = ReverseSchedule(kDiffusionSteps);
  ASSERT_EQ(all.size(), static_cast<size_t>(kDiffusionSteps));
  for (int j = 0; j < kDiffusionSteps; ++j) EXPECT_EQ(all[j], kDiffusionSteps - j);
  EXPECT_EQ(ReverseSchedule(50).front(), 100);
  EXPECT_EQ(ReverseSchedule(50)[1], 98);
  EXPECT_EQ(ReverseSchedule(50).back(), 2);
  EXPECT_EQ(ReverseSchedule(1), std::vector<int>{100});
  for (const int n : {1, 7, 25, 33, 34, 99}) {
    const std::vector<int> k = ReverseSchedule(n);
    ASSERT_EQ(k.size(), static_cast<size_t>(n));
    EXPECT_EQ(k.front(), kDiffusionSteps);
    EXPECT_GE(k.back(), 1);
    for (int j = 1; j < n; ++j) {
      EXPECT_LT(k[j], k[j - 1]) << n;
      EXPECT_LE(k[j - 1] - k[j], (kDiffusionSteps + n - 1) / n) << n;
    }
  }
}

TEST(DiffusionProcess, AStridedStepCoversTheSkippedSteps) {
  // ReverseTwist(D, k, k - 1) is the one-step twist, noise included (same generator).
  Vector6d D;
  D << 0.3, -0.2, 0.1, 0.04, 0.02, -0.01;
  std::mt19937_64 a(5), b(5);
  EXPECT_EQ(ReverseTwist(D, 40, 39, &a), ReverseTwist(D, 40, &b));
  // From k to k_next the fraction is 1 - s_next / s_k: the product of the skipped steps' (1 - f).
  double remaining = 1.0;
  for (int k = 40; k > 30; --k) remaining *= 1.0 - StepFraction(k);
  EXPECT_NEAR(ReverseTwist(D, 40, 30, nullptr)[0], (1.0 - remaining) * D[0], 1e-12);
  // To k_next = 0 the whole displacement, without noise.
  std::mt19937_64 c(5);
  EXPECT_EQ(ReverseTwist(D, 3, 0, &c), D);
}

TEST(DiffusionProcess, StridedExactReverseStepsFromNoiseLandOnTheGrasp) {
  // With the exact displacement, 25 strided steps reach X_0 as the 100 single ones do.
  std::mt19937_64 rng(4);
  const Eigen::Vector3d c(0.5, 0.0, 0.15);
  const Eigen::Isometry3d X0 = Pose(Eigen::Vector3d(0.48, -0.02, 0.07), UniformRotation(rng));
  Eigen::Isometry3d X = SampleNoisePose(c, rng);
  const std::vector<int> k = ReverseSchedule(25);
  for (size_t j = 0; j < k.size(); ++j)
    X = ApplyTwist(X, ReverseTwist(DisplacementToGrasp(X0, X), k[j], j + 1 < k.size() ? k[j + 1] : 0, &rng), 1.0);
  EXPECT_LT((X.translation() - X0.translation()).norm(), 1e-9);
  const Eigen::Matrix3d R = NearestSymmetricRotation(X0.linear(), X.linear());
  EXPECT_LT(RotationLog(R * X.linear().transpose()).norm(), 1e-9);
}

TEST(DiffusionProcess, DisplacementUsesTheNearerSymmetricGrasp) {
  const Eigen::Matrix3d R0 = Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitX()).toRotationMatrix();
  const Eigen::Isometry3d X0 = Pose(Eigen::Vector3d(0.1, 0, 0.05), R0);
  // A pose turned 170 deg about the approach axis: its nearest twin is only 10 deg away.
  const Eigen::Matrix3d Rk = R0 * Eigen::AngleAxisd(170.0 * M_PI / 180.0, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Vector6d D = DisplacementToGrasp(X0, Pose(Eigen::Vector3d::Zero(), Rk));
  EXPECT_NEAR(D.head<3>().norm(), 10.0 * M_PI / 180.0, 1e-9);
  EXPECT_TRUE(D.tail<3>().isApprox(Eigen::Vector3d(0.1, 0, 0.05)));
  // Applying D lands on the twin grasp (same approach axis, same point).
  const Eigen::Isometry3d Y = ApplyTwist(Pose(Eigen::Vector3d::Zero(), Rk), D, 1.0);
  EXPECT_TRUE(Y.linear().col(2).isApprox(R0.col(2), 1e-9));
  EXPECT_TRUE(Y.linear().isApprox(HalfTurnAboutApproach(R0), 1e-9));
}

TEST(DiffusionProcess, ExactReverseStepsFromNoiseLandOnTheGrasp) {
  // With the exact displacement in place of the network, K steps of f_k D reach X_0.
  std::mt19937_64 rng(3);
  const Eigen::Vector3d c(0.5, 0.0, 0.15);
  const Eigen::Isometry3d X0 = Pose(Eigen::Vector3d(0.52, 0.01, 0.08), UniformRotation(rng));
  Eigen::Isometry3d X = SampleNoisePose(c, rng);
  for (int k = kDiffusionSteps; k >= 1; --k) X = ApplyTwist(X, ReverseTwist(DisplacementToGrasp(X0, X), k, &rng), 1.0);
  EXPECT_LT((X.translation() - X0.translation()).norm(), 1e-9);
  const Eigen::Matrix3d R = NearestSymmetricRotation(X0.linear(), X.linear());
  EXPECT_LT(RotationLog(R * X.linear().transpose()).norm(), 1e-9);
}

TEST(DiffusionProcess, NoisyPoseLiesBetweenGraspAndNoise) {
  std::mt19937_64 rng(5);
  const Eigen::Vector3d c(0.5, 0.0, 0.15);
  const Eigen::Isometry3d X0 = Pose(Eigen::Vector3d(0.5, 0.0, 0.05), Eigen::Matrix3d::Identity());
  double near_sum = 0, far_sum = 0;
  int near_n = 0, far_n = 0;
  for (int i = 0; i < 2000; ++i) {
    const NoisyPose s = SampleNoisyPose(X0, c, rng);
    ASSERT_GE(s.k, 1);
    ASSERT_LE(s.k, kDiffusionSteps);
    EXPECT_TRUE(s.target_D.isApprox(DisplacementToGrasp(X0, s.X_Wk)));
    if (s.k <= 10) { near_sum += s.target_D.norm(); ++near_n; }
    if (s.k >= 90) { far_sum += s.target_D.norm(); ++far_n; }
  }
  ASSERT_GT(near_n, 0);
  ASSERT_GT(far_n, 0);
  EXPECT_LT(near_sum / near_n, 0.3 * far_sum / far_n);
}

TEST(DiffusionProcess, PoseEncodingIsNinePointsOfACubeOfEdgeTwoUnits) {
  const Eigen::Isometry3d X = Pose(Eigen::Vector3d(0.6, 0.1, 0.2), Eigen::Matrix3d::Identity());
  float e[kPoseEncodingSize];
  EncodePose(X, Eigen::Vector3d(0.5, 0.0, 0.15), e);
  // Units of 0.1 m: the TCP at (1, 1, 0.5); first corner (-1, -1, -1) units from it, last (+1, +1, +1).
  EXPECT_NEAR(e[0], 1.0, 1e-6);
  EXPECT_NEAR(e[2], 0.5, 1e-6);
  EXPECT_NEAR(e[3], 1.0 - 1.0, 1e-6);
  EXPECT_NEAR(e[26], 0.5 + 1.0, 1e-6);
}

}  // namespace
}  // namespace twinpick::planner::learning
