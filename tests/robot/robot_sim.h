#pragma once
// Test helper: the full cell with a scene fragment, stepped with gravity compensation, the arm
// driven through its position servos along Cartesian TCP paths solved by damped least squares.
#include <array>
#include <functional>
#include <string>

#include "twin/cell_model.h"
#include "twin/mujoco_handles.h"

namespace twinpick::twin::testing {

using Vec3 = std::array<double, 3>;
using Mat3 = std::array<double, 9>;  // row-major rotation matrix
using ArmQ = std::array<double, 7>;  // arm joint angles [rad]

// The loaded cell (LoadCellModel(MjcfDir(), scene)), its index and one mjData in the ready pose.
struct RobotSim {
  explicit RobotSim(const std::string& scene_xml = "");
  ModelPtr model;
  DataPtr data;
  DataPtr scratch;  // IK scratch data (never stepped)
  CellIndex idx;

  // One mj_step with the arm's gravity feed-forward in qfrc_applied.
  void Step();
  // Hold the current commands for duration_s.
  void Hold(double duration_s);
  // Gripper command in [0, 1], then hold for duration_s.
  void Grip(double ctrl, double duration_s);
  // Current arm configuration and TCP pose (world).
  ArmQ ArmQpos() const;
  Vec3 TcpPos() const;
  Mat3 TcpRot() const;
  // Move the TCP from its current position to p_end_W with fixed orientation R_WT along a
  // minimum-jerk straight line lasting duration_s; each control step solves IK from the last
  // solution and writes it to the arm servos. on_step runs after every physics step.
  // Returns false when IK failed to converge somewhere on the path.
  bool MoveTcpLinear(const Vec3& p_end_W, const Mat3& R_WT, double duration_s,
                     const std::function<void()>& on_step = nullptr);
};

// Damped least squares IK on the tcp site (mj_jacSite) for position p_W and rotation R_WT,
// starting at q_init and staying inside the joint limits. Uses `scratch` (qpos of non-arm
// joints copied from `state`). Returns true when |dp| < 1e-5 m and |drot| < 1e-4 rad.
bool SolveTcpIk(const mjModel& m, const mjData& state, mjData& scratch, const CellIndex& idx,
                const Vec3& p_W, const Mat3& R_WT, const ArmQ& q_init, ArmQ* q_out);

// The gripper-down orientation used by the tests: approach = -z_W, closing axis y_T = -y_W
// (the TCP orientation of the ready pose).
Mat3 TopDownRotation();

// Peak TCP acceleration of a minimum-jerk move of length distance_m over duration_s [m/s^2].
double MinJerkPeakAccel(double distance_m, double duration_s);

}  // namespace twinpick::twin::testing
