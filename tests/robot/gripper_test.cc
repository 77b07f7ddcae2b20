// The 2F-85 in the full cell: stroke, parallel pinch, holding cylinders through a fast transfer,
// and the power wrap when the proximal phalanges are blocked first.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "tests/robot/robot_sim.h"
#include "twin/gripper_state.h"

namespace twinpick::twin {
namespace {

using testing::Mat3;
using testing::RobotSim;
using testing::Vec3;

// Absolute inward rotation [rad] of a finger's follower relative to the gripper base.
double FollowerAngleRad(const mjModel& m, const mjData& d, const char* side) {
  const std::string prefix = std::string("gripper_") + side;
  const int spring = mj_name2id(&m, mjOBJ_JOINT, (prefix + "_spring_link").c_str());
  const int follower = mj_name2id(&m, mjOBJ_JOINT, (prefix + "_follower").c_str());
  return d.qpos[m.jnt_qposadr[spring]] + d.qpos[m.jnt_qposadr[follower]];
}

// Pad centre's coordinate along the TCP's approach axis [m] (relative to the TCP).
double PadApproachOffsetM(const mjData& d, const CellIndex& idx) {
  const mjtNum* p_T = d.site_xpos + 3 * idx.tcp_site;
  const mjtNum* R = d.site_xmat + 9 * idx.tcp_site;
  const mjtNum* p_P = d.geom_xpos + 3 * idx.left_pad_geom;
  return (p_P[0] - p_T[0]) * R[2] + (p_P[1] - p_T[1]) * R[5] + (p_P[2] - p_T[2]) * R[8];
}

// Which finger links of one side touch the geom `other`: proximal (spring link) and distal (follower).
struct SideContacts {
  bool proximal = false;
  bool distal = false;
};
SideContacts Touching(const mjModel& m, const mjData& d, const char* side, int other) {
  const std::string prefix = std::string("gripper_") + side;
  const int spring_body = mj_name2id(&m, mjOBJ_BODY, (prefix + "_spring_link").c_str());
  const int follower_body = mj_name2id(&m, mjOBJ_BODY, (prefix + "_follower").c_str());
  SideContacts s;
  for (int i = 0; i < d.ncon; ++i) {
    const mjContact& c = d.contact[i];
    if (c.geom1 != other && c.geom2 != other) continue;
    const int b = m.geom_bodyid[c.geom1 == other ? c.geom2 : c.geom1];
    s.proximal |= b == spring_body;
    s.distal |= b == follower_body;
  }
  return s;
}

TEST(Gripper, StrokeIsParallelAndSpans85mm) {
  RobotSim sim;
  const double open_m = GripperOpeningM(*sim.model, *sim.data, sim.idx);
  const double z_open_m = PadApproachOffsetM(*sim.data, sim.idx);
  double worst_tilt_rad = 0.0;
  // Close fully while watching the fingertips stay parallel.
  sim.data->ctrl[sim.idx.gripper_actuator] = 1.0;
  for (int i = 0; i < 750; ++i) {
    sim.Step();
    for (const char* side : {"left", "right"})
      worst_tilt_rad = std::max(worst_tilt_rad, std::abs(FollowerAngleRad(*sim.model, *sim.data, side)));
  }
  const double closed_m = GripperOpeningM(*sim.model, *sim.data, sim.idx);
  const double drop_m = PadApproachOffsetM(*sim.data, sim.idx) - z_open_m;
  // Half open, then open again.
  sim.Grip(0.5, 1.0);
  const double half_m = GripperOpeningM(*sim.model, *sim.data, sim.idx);
  sim.Grip(0.0, 1.5);
  const double reopened_m = GripperOpeningM(*sim.model, *sim.data, sim.idx);
  RecordProperty("open_mm", std::to_string(open_m * 1e3));
  RecordProperty("closed_mm", std::to_string(closed_m * 1e3));
  RecordProperty("drop_mm", std::to_string(drop_m * 1e3));
  std::printf("stroke: open %.2f mm, closed %.2f mm, half %.2f mm, fingertip drop %.2f mm, tilt %.4f rad\n",
              open_m * 1e3, closed_m * 1e3, half_m * 1e3, drop_m * 1e3, worst_tilt_rad);
  EXPECT_NEAR(open_m, 0.085, 0.002);
  EXPECT_NEAR(closed_m, 0.0, 0.002);
  EXPECT_NEAR(reopened_m, 0.085, 0.002);
  EXPECT_GT(half_m, 0.030);
  EXPECT_LT(half_m, 0.060);
  EXPECT_NEAR(drop_m, 0.013, 0.003);     // fingertips move ~13 mm along the approach axis
  EXPECT_LT(worst_tilt_rad, 0.01);       // parallel pinch in free motion
}

// Pick a standing 60 mm cylinder, lift 20 cm, swing 30 cm sideways and back; returns slip [m].
struct TransferResult {
  double slip_m = 1.0;
  double peak_accel_mps2 = 0.0;
  double final_height_m = 0.0;
  double opening_m = 0.0;
  double pad_force_n = 0.0;
};
TransferResult PickAndSwing(double mass_kg) {
  char scene[512];
  std::snprintf(scene, sizeof(scene),
                "<worldbody><body name=\"obj_0\" pos=\"0.5 0 0.05\"><freejoint/>"
                "<geom name=\"obj_0_geom\" type=\"cylinder\" size=\"0.03 0.05\" mass=\"%g\"/>"
                "</body></worldbody>",
                mass_kg);
  RobotSim sim(scene);
  const mjModel& m = *sim.model;
  mjData& d = *sim.data;
  const int obj = sim.idx.object_bodies.at(0);
  const int obj_geom = m.body_geomadr[obj];
  const Mat3 R = testing::TopDownRotation();
  TransferResult r;
  // Settle, approach from above, descend to the grasp height (pads on the upper half).
  sim.Hold(0.3);
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0, 0.25}, R, 1.0));
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0, 0.08}, R, 0.8));
  sim.Hold(0.2);
  sim.Grip(1.0, 0.8);
  // Object position in the TCP frame, its reference after the grip settled.
  auto p_TO = [&]() {
    const mjtNum* p = d.site_xpos + 3 * sim.idx.tcp_site;
    const mjtNum* Rt = d.site_xmat + 9 * sim.idx.tcp_site;
    const mjtNum v[3] = {d.xpos[3 * obj] - p[0], d.xpos[3 * obj + 1] - p[1], d.xpos[3 * obj + 2] - p[2]};
    return Vec3{Rt[0] * v[0] + Rt[3] * v[1] + Rt[6] * v[2], Rt[1] * v[0] + Rt[4] * v[1] + Rt[7] * v[2],
                Rt[2] * v[0] + Rt[5] * v[1] + Rt[8] * v[2]};
  };
  for (int i = 0; i < d.ncon; ++i) {
    if (d.contact[i].geom1 != sim.idx.left_pad_geom && d.contact[i].geom2 != sim.idx.left_pad_geom) continue;
    if (d.contact[i].geom1 != obj_geom && d.contact[i].geom2 != obj_geom) continue;
    mjtNum f[6];
    mj_contactForce(&m, &d, i, f);
    r.pad_force_n = f[0];
  }
  const Vec3 ref = p_TO();
  double slip_m = 0.0;
  std::vector<Vec3> tcp_path;
  auto watch = [&]() {
    const Vec3 now = p_TO();
    slip_m = std::max(slip_m, std::hypot(now[0] - ref[0], now[1] - ref[1], now[2] - ref[2]));
    tcp_path.push_back(sim.TcpPos());
  };
  auto hold_watching = [&](double duration_s) {
    for (int i = 0; i < static_cast<int>(duration_s / m.opt.timestep); ++i) {
      sim.Step();
      watch();
    }
  };
  // Lift 20 cm (0.6 s), 30 cm sideways (0.6 s), back 30 cm (0.6 s), short rests between;
  // minimum-jerk peaks 3.2 and 4.8 m/s^2.
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0, 0.28}, R, 0.6, watch));
  hold_watching(0.2);
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0.3, 0.28}, R, 0.6, watch));
  hold_watching(0.2);
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0.0, 0.28}, R, 0.6, watch));
  hold_watching(0.5);
  // Peak TCP acceleration from second differences over 20 ms.
  const int h = 10;
  const double dt = m.opt.timestep;
  for (size_t i = h; i + h < tcp_path.size(); ++i) {
    double a2 = 0.0;
    for (int k = 0; k < 3; ++k) {
      const double a = (tcp_path[i + h][k] - 2 * tcp_path[i][k] + tcp_path[i - h][k]) / (h * dt * h * dt);
      a2 += a * a;
    }
    r.peak_accel_mps2 = std::max(r.peak_accel_mps2, std::sqrt(a2));
  }
  r.slip_m = slip_m;
  r.final_height_m = d.xpos[3 * obj + 2];
  r.opening_m = GripperOpeningM(m, d, sim.idx);
  for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d.warning[i].number, 0) << "warning " << i;
  return r;
}

class GripperHold : public ::testing::TestWithParam<double> {};

TEST_P(GripperHold, HoldsCylinderThroughLiftAndSwing) {
  const double mass_kg = GetParam();
  const TransferResult r = PickAndSwing(mass_kg);
  std::printf("%.1f kg: slip %.2f mm, peak TCP accel %.2f m/s^2, pad force %.1f N, final z %.3f m, opening %.1f mm\n",
              mass_kg, r.slip_m * 1e3, r.peak_accel_mps2, r.pad_force_n, r.final_height_m, r.opening_m * 1e3);
  RecordProperty("slip_mm", std::to_string(r.slip_m * 1e3));
  RecordProperty("peak_accel_mps2", std::to_string(r.peak_accel_mps2));
  // The move is Panda-like (a few m/s^2 at the TCP) ...
  EXPECT_GT(r.peak_accel_mps2, 3.0);
  EXPECT_LT(r.peak_accel_mps2, 10.0);
  // ... the grip force realistic, and the cylinder held with little slip.
  EXPECT_GT(r.pad_force_n, 20.0);
  EXPECT_LT(r.pad_force_n, 235.0);
  EXPECT_GT(r.final_height_m, 0.2);
  EXPECT_NEAR(r.opening_m, 0.060, 0.003);
  EXPECT_LE(r.slip_m, 0.010);
}

INSTANTIATE_TEST_SUITE_P(Masses, GripperHold, ::testing::Values(0.5, 1.0));

TEST(Gripper, WrapsA40mmBarWhenTheProximalPhalangesTouchFirst) {
  // A fixed 40 mm bar along the gripper's pin axis, grasped deep (between the proximal links).
  RobotSim sim(
      "<worldbody><body name=\"wrap_bar\" pos=\"0.5 0 0.15\"><geom name=\"wrap_bar_geom\" type=\"cylinder\""
      " size=\"0.02 0.05\" quat=\"0.70710678 0 0.70710678 0\"/></body></worldbody>");
  const mjModel& m = *sim.model;
  mjData& d = *sim.data;
  const int bar = mj_name2id(&m, mjOBJ_GEOM, "wrap_bar_geom");
  const Mat3 R = testing::TopDownRotation();
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0, 0.30}, R, 1.0));
  EXPECT_TRUE(sim.MoveTcpLinear({0.5, 0, 0.118}, R, 1.0));
  sim.Hold(0.2);
  ASSERT_EQ(d.ncon, 0);
  // Close; record the first contact and the follower angle at that moment.
  d.ctrl[sim.idx.gripper_actuator] = 1.0;
  bool first_seen = false;
  SideContacts first_left, first_right;
  double tilt_at_first_rad = 1.0;
  for (int i = 0; i < 750; ++i) {
    sim.Step();
    if (!first_seen && d.ncon > 0) {
      first_seen = true;
      first_left = Touching(m, d, "left", bar);
      first_right = Touching(m, d, "right", bar);
      tilt_at_first_rad = std::max(std::abs(FollowerAngleRad(m, d, "left")), std::abs(FollowerAngleRad(m, d, "right")));
    }
  }
  ASSERT_TRUE(first_seen);
  // The proximal links touch first, while the fingertips are still parallel.
  EXPECT_TRUE(first_left.proximal && first_right.proximal);
  EXPECT_FALSE(first_left.distal || first_right.distal);
  EXPECT_LT(tilt_at_first_rad, 0.02);
  // Then the fingertips turn inward and both phalanges of both fingers hold the bar.
  const double left_rad = FollowerAngleRad(m, d, "left");
  const double right_rad = FollowerAngleRad(m, d, "right");
  const SideContacts left = Touching(m, d, "left", bar);
  const SideContacts right = Touching(m, d, "right", bar);
  std::printf("wrap: fingertips turned inward %.3f / %.3f rad; contacts L(prox %d, dist %d) R(prox %d, dist %d)\n",
              left_rad, right_rad, left.proximal, left.distal, right.proximal, right.distal);
  EXPECT_GT(left_rad, 0.3);
  EXPECT_GT(right_rad, 0.3);
  EXPECT_TRUE(left.proximal && left.distal);
  EXPECT_TRUE(right.proximal && right.distal);
}

}  // namespace
}  // namespace twinpick::twin
