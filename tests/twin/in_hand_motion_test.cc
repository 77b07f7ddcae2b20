// The in-hand analysis of a drop or tip from executed samples: an object carried rigidly that
// starts turning during the transfer, one that slides out while lifting, one never lifted.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "tests/twin/cell_fixture.h"
#include "twin/in_hand_motion.h"

namespace twinpick::twin {
namespace {

PoseWxyz ToPose(const Eigen::Isometry3d& X) {
  PoseWxyz p;
  p.p_m = {X.translation().x(), X.translation().y(), X.translation().z()};
  const Eigen::Quaterniond q(X.linear());
  p.quat_wxyz = {q.w(), q.x(), q.y(), q.z()};
  return p;
}

// The plan closes at 1 s and opens at 5 s; the TCP lifts 0.2 m over [1.6, 2.6] s, moves 0.3 m
// sideways over [2.6, 4.0] s. in_hand(t) is the object's pose in the TCP frame.
struct Motion {
  JointTrajectory plan;
  std::vector<ExecutedSample> samples;
};
template <typename InHand>
Motion Make(const InHand& in_hand) {
  Motion out;
  for (double t : {0.0, 1.0, 5.0, 6.0}) {
    TrajectoryPoint p;
    p.t_s = t;
    p.gripper = (t >= 1.0 && t < 5.0) ? 1.0 : 0.0;
    out.plan.push_back(p);
  }
  for (int i = 0; i <= 300; ++i) {
    const double t = i * 0.02;
    // Minimum-jerk progress of the lift and the sideways move.
    const auto smooth = [](double x) { x = std::clamp(x, 0.0, 1.0); return x * x * x * (10.0 - 15.0 * x + 6.0 * x * x); };
    const double lift = smooth((t - 1.6) / 1.0), side = smooth((t - 2.6) / 1.4);
    Eigen::Isometry3d X_WT = Eigen::Isometry3d::Identity();
    X_WT.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;  // top-down
    X_WT.translation() = Eigen::Vector3d(0.5, 0.3 * side, 0.05 + 0.2 * lift);
    ExecutedSample s;
    s.t_s = t;
    s.X_WT = ToPose(X_WT);
    s.X_WO.push_back(ToPose(X_WT * in_hand(t)));
    out.samples.push_back(s);
  }
  return out;
}

class InHandMotionTest : public ::testing::Test {
 protected:
  ModelPtr m = testing::CellWith(testing::CylinderObjectXml(0, 0.03, 0.10, 0.5, "0.5 0 0"));
  CellIndex idx = CellIndex::Resolve(*m);
  // Object origin 5 cm below the TCP (its base), COM 5 cm above its origin: held at the COM.
  static Eigen::Isometry3d Held() {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() << 1, 0, 0, 0, -1, 0, 0, 0, -1;
    X.translation() = Eigen::Vector3d(0, 0, 0.05);
    return X;
  }
};

TEST_F(InHandMotionTest, TurningDuringTheTransferIsFoundWithItsPhase) {
  const Motion mo = Make([](double t) {
    const double turn = t > 3.0 ? (t - 3.0) * 30.0 * M_PI / 180.0 : 0.0;  // 30 deg/s about y_T from 3 s
    return Eigen::Isometry3d(Eigen::AngleAxisd(turn, Eigen::Vector3d::UnitY())) * Held();
  });
  const InHandMotion r = AnalyseInHandMotion(*m, idx, 0, mo.plan, mo.samples);
  EXPECT_EQ(r.mode, "turned in hand");
  EXPECT_EQ(r.onset_phase, "transfer");
  EXPECT_NEAR(r.onset_t_s, 3.0 + 5.0 / 30.0, 0.03);
  EXPECT_NEAR(r.max_turn_deg, 60.0, 1.0);  // 3.0 .. 5.0 s at 30 deg/s
  EXPECT_LT(r.grasp_com_offset_m, 1e-6);
  // Its weight plus the lift's peak 1.15 m/s^2: 0.5 kg x 10.96 m/s^2 (50 Hz differences).
  EXPECT_NEAR(r.load_peak_N, 0.5 * (9.81 + 1.15), 0.2);
  EXPECT_NE(Describe(r, 12.0).find("predicted rejection 12.0 N"), std::string::npos);
}

TEST_F(InHandMotionTest, SlidingOutWhileLiftingAndNeverLifted) {
  // Slides 2 cm/s along the approach axis from 2.0 s (lifting).
  const Motion slide = Make([](double t) {
    Eigen::Isometry3d X = Held();
    X.translation().z() += t > 2.0 ? 0.02 * (t - 2.0) : 0.0;
    return X;
  });
  const InHandMotion s = AnalyseInHandMotion(*m, idx, 0, slide.plan, slide.samples);
  EXPECT_EQ(s.mode, "slid in hand");
  EXPECT_EQ(s.onset_phase, "lift");
  // The object stays on the table while the hand rises: never lifted.
  Motion stay = Make([](double) { return Held(); });
  for (auto& smp : stay.samples) smp.X_WO[0].p_m = {0.5, 0.0, 0.0};
  EXPECT_EQ(AnalyseInHandMotion(*m, idx, 0, stay.plan, stay.samples).mode, "never lifted");
}

}  // namespace
}  // namespace twinpick::twin
