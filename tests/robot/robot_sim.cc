#include "tests/robot/robot_sim.h"

#include <algorithm>
#include <cmath>
#include <vector>

#include <Eigen/Dense>

#include "twin/data_paths.h"
#include "twin/gravity_compensation.h"
#include "twin/gripper_state.h"

namespace twinpick::twin::testing {
namespace {

// Minimum-jerk progress s(tau), tau in [0, 1].
double MinJerk(double tau) {
  tau = std::clamp(tau, 0.0, 1.0);
  return tau * tau * tau * (10.0 - 15.0 * tau + 6.0 * tau * tau);
}

// Rotation error vector (axis * angle) taking R_cur to R_des, both row-major, in world.
Eigen::Vector3d RotationError(const Mat3& R_des, const mjtNum* R_cur) {
  Eigen::Matrix3d Rd, Rc;
  for (int i = 0; i < 9; ++i) {
    Rd(i / 3, i % 3) = R_des[i];
    Rc(i / 3, i % 3) = R_cur[i];
  }
  const Eigen::AngleAxisd aa(Rd * Rc.transpose());
  return aa.axis() * aa.angle();
}

}  // namespace

RobotSim::RobotSim(const std::string& scene_xml)
    : model(LoadCellModel(MjcfDir(), scene_xml)),
      data(MakeData(*model)),
      scratch(MakeData(*model)),
      idx(CellIndex::Resolve(*model)) {
  mj_resetData(model.get(), data.get());
  SetReadyPose(*model, *data, idx);
}

void RobotSim::Step() {
  // Gravity feed-forward from the state the step starts in (kinematics current after mj_step).
  ApplyArmGravityCompensation(*model, *data, idx);
  mj_step(model.get(), data.get());
}

void RobotSim::Hold(double duration_s) {
  const int n = static_cast<int>(std::lround(duration_s / model->opt.timestep));
  for (int i = 0; i < n; ++i) Step();
}

void RobotSim::Grip(double ctrl, double duration_s) {
  data->ctrl[idx.gripper_actuator] = ctrl;
  Hold(duration_s);
}

ArmQ RobotSim::ArmQpos() const {
  ArmQ q{};
  for (int j = 0; j < 7; ++j) q[j] = data->qpos[idx.arm_qpos[j]];
  return q;
}

Vec3 RobotSim::TcpPos() const {
  const mjtNum* p = data->site_xpos + 3 * idx.tcp_site;
  return {p[0], p[1], p[2]};
}

Mat3 RobotSim::TcpRot() const {
  Mat3 R{};
  for (int i = 0; i < 9; ++i) R[i] = data->site_xmat[9 * idx.tcp_site + i];
  return R;
}

bool RobotSim::MoveTcpLinear(const Vec3& p_end_W, const Mat3& R_WT, double duration_s,
                             const std::function<void()>& on_step) {
  const Vec3 p_start = TcpPos();
  // Start IK from the commanded configuration (the servo targets).
  ArmQ q{};
  for (int j = 0; j < 7; ++j) q[j] = data->ctrl[idx.arm_actuator[j]];
  const double dt = model->opt.timestep;
  const int n = static_cast<int>(std::lround(duration_s / dt));
  bool ok = true;
  for (int i = 1; i <= n; ++i) {
    // Waypoint on the line, IK from the previous solution, servo targets.
    const double s = MinJerk(static_cast<double>(i) / n);
    Vec3 p{};
    for (int k = 0; k < 3; ++k) p[k] = p_start[k] + s * (p_end_W[k] - p_start[k]);
    ArmQ q_next{};
    ok = SolveTcpIk(*model, *data, *scratch, idx, p, R_WT, q, &q_next) && ok;
    q = q_next;
    for (int j = 0; j < 7; ++j) data->ctrl[idx.arm_actuator[j]] = q[j];
    Step();
    if (on_step) on_step();
  }
  return ok;
}

bool SolveTcpIk(const mjModel& m, const mjData& state, mjData& scratch, const CellIndex& idx,
                const Vec3& p_W, const Mat3& R_WT, const ArmQ& q_init, ArmQ* q_out) {
  // Scratch state: every joint as in `state`, the arm at q_init.
  for (int i = 0; i < m.nq; ++i) scratch.qpos[i] = state.qpos[i];
  ArmQ q = q_init;
  std::vector<mjtNum> jacp(3 * static_cast<size_t>(m.nv)), jacr(3 * static_cast<size_t>(m.nv));
  const double lambda2 = 1e-6;  // damping^2 [m^2]
  for (int iter = 0; iter < 50; ++iter) {
    // Pose error at q.
    for (int j = 0; j < 7; ++j) scratch.qpos[idx.arm_qpos[j]] = q[j];
    mj_kinematics(&m, &scratch);
    mj_comPos(&m, &scratch);
    const mjtNum* p = scratch.site_xpos + 3 * idx.tcp_site;
    Eigen::Matrix<double, 6, 1> e;
    e << p_W[0] - p[0], p_W[1] - p[1], p_W[2] - p[2],
        RotationError(R_WT, scratch.site_xmat + 9 * idx.tcp_site);
    if (e.head<3>().norm() < 1e-5 && e.tail<3>().norm() < 1e-4) {
      *q_out = q;
      return true;
    }
    // Arm columns of the site Jacobian; damped least squares step dq = J^T (J J^T + l^2 I)^-1 e.
    mj_jacSite(&m, &scratch, jacp.data(), jacr.data(), idx.tcp_site);
    Eigen::Matrix<double, 6, 7> J;
    for (int j = 0; j < 7; ++j) {
      for (int k = 0; k < 3; ++k) {
        J(k, j) = jacp[k * m.nv + idx.arm_dof[j]];
        J(3 + k, j) = jacr[k * m.nv + idx.arm_dof[j]];
      }
    }
    const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + lambda2 * Eigen::Matrix<double, 6, 6>::Identity();
    const Eigen::Matrix<double, 7, 1> dq = J.transpose() * A.ldlt().solve(e);
    // Step inside the joint limits.
    for (int j = 0; j < 7; ++j) {
      const mjtNum* range = m.jnt_range + 2 * idx.arm_joint[j];
      q[j] = std::clamp(q[j] + dq(j), range[0], range[1]);
    }
  }
  *q_out = q;
  return false;
}

Mat3 TopDownRotation() {
  // The ready pose's TCP orientation: x_T = +x_W, y_T = -y_W, z_T = -z_W (row-major).
  return {1, 0, 0,   //
          0, -1, 0,  //
          0, 0, -1};
}

double MinJerkPeakAccel(double distance_m, double duration_s) {
  // max |s''| = 10 / sqrt(3) at tau = 1/2 -/+ sqrt(3)/6.
  return 10.0 / std::sqrt(3.0) * distance_m / (duration_s * duration_s);
}

}  // namespace twinpick::twin::testing
