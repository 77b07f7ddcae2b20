// The 2F-85's pad contact patch in the full cell: a 1 kg bottle lying on the table, grasped
// top-down 5 cm off its centre of mass, turns <= 5 deg in the hand through a Panda-speed
// transfer; a grasp whose gravity torque the real pads cannot resist still turns.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include <Eigen/Dense>
#include <gtest/gtest.h>

#include "tests/robot/robot_sim.h"

namespace twinpick::twin {
namespace {

using testing::Mat3;
using testing::RobotSim;

struct TurnResult {
  double max_turn_deg = 0.0;   // largest rotation of the object in the hand after the grip settled
  double final_height_m = 0.0; // object centre height after the transfer
  double torque_Nm = 0.0;      // static gravity torque about the grasp axis
};

Eigen::Matrix3d Rot(const mjtNum* R) {
  Eigen::Matrix3d out;
  for (int i = 0; i < 9; ++i) out(i / 3, i % 3) = R[i];
  return out;
}

// A cylinder "bottle" (radius 35 mm, 24 cm long) lying along x_W, grasped top-down (closing
// along y_W) offset_m along its axis from the centre; lift 20 cm, 30 cm sideways and back.
TurnResult GraspOffCentreAndTransfer(double mass_kg, double offset_m) {
  char scene[512];
  std::snprintf(scene, sizeof(scene),
                "<worldbody><body name=\"obj_0\" pos=\"0.5 0 0.035\" quat=\"0.7071068 0 0.7071068 0\"><freejoint/>"
                "<geom name=\"obj_0_geom\" type=\"cylinder\" size=\"0.035 0.12\" mass=\"%g\" condim=\"4\" "
                "friction=\"0.8 0.005 0.0001\"/></body></worldbody>",
                mass_kg);
  RobotSim sim(scene);
  const mjModel& m = *sim.model;
  mjData& d = *sim.data;
  const int obj = sim.idx.object_bodies.at(0);
  const Mat3 R = testing::TopDownRotation();
  const double x = 0.5 + offset_m;
  sim.Hold(0.3);
  EXPECT_TRUE(sim.MoveTcpLinear({x, 0, 0.25}, R, 1.0));
  EXPECT_TRUE(sim.MoveTcpLinear({x, 0, 0.04}, R, 0.8));
  sim.Hold(0.2);
  sim.Grip(1.0, 0.8);
  // The object's orientation in the TCP frame once gripped, then its largest change.
  const auto R_TO = [&]() -> Eigen::Matrix3d { return Rot(d.site_xmat + 9 * sim.idx.tcp_site).transpose() * Rot(d.xmat + 9 * obj); };
  const Eigen::Matrix3d R_TO_grasped = R_TO();
  TurnResult r;
  const auto watch = [&]() {
    const double turn_rad = Eigen::AngleAxisd(Eigen::Matrix3d(R_TO() * R_TO_grasped.transpose())).angle();
    r.max_turn_deg = std::max(r.max_turn_deg, turn_rad * 180.0 / M_PI);
  };
  const auto hold_watching = [&](double s) {
    for (int i = 0; i < static_cast<int>(s / m.opt.timestep); ++i) {
      sim.Step();
      watch();
    }
  };
  EXPECT_TRUE(sim.MoveTcpLinear({x, 0, 0.28}, R, 0.6, watch));
  hold_watching(0.2);
  EXPECT_TRUE(sim.MoveTcpLinear({x, 0.3, 0.28}, R, 0.6, watch));
  hold_watching(0.2);
  EXPECT_TRUE(sim.MoveTcpLinear({x, 0.0, 0.28}, R, 0.6, watch));
  hold_watching(2.0);  // held about 4.5 s in all, as long as a plan's transfer and place
  r.final_height_m = d.xpos[3 * obj + 2];
  r.torque_Nm = mass_kg * 9.81 * offset_m;
  return r;
}

TEST(PadPatch, OneKgBottleGraspedFiveCmOffItsCentreTurnsAtMostFiveDegrees) {
  const TurnResult r = GraspOffCentreAndTransfer(1.0, 0.05);
  std::printf("1 kg, 5 cm off: gravity torque %.2f N m, turned %.2f deg, final z %.3f m\n", r.torque_Nm,
              r.max_turn_deg, r.final_height_m);
  RecordProperty("turn_deg", std::to_string(r.max_turn_deg));
  EXPECT_GT(r.final_height_m, 0.2);
  EXPECT_LE(r.max_turn_deg, 5.0);
}

TEST(PadPatch, AGraspBeyondThePadsTorqueTurnsInTheHand) {
  // 2 kg, 11 cm off: 2.2 N m static, ~2.9 N m while lifting, beyond what ~100 N on two rubber
  // patches resists (2 x mu r_mean F ~ 2 N m).
  const TurnResult r = GraspOffCentreAndTransfer(2.0, 0.11);
  std::printf("2 kg, 11 cm off: gravity torque %.2f N m, turned %.2f deg, final z %.3f m\n", r.torque_Nm,
              r.max_turn_deg, r.final_height_m);
  EXPECT_GT(r.max_turn_deg, 15.0);
}

}  // namespace
}  // namespace twinpick::twin
