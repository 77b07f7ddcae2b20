#include "planner/scripted/tcp_ik.h"

#include <algorithm>
#include <vector>

namespace twinpick::planner {
namespace {

void SetArm(const mjModel& m, mjData& d, const twin::CellIndex& idx, const std::array<double, 7>& q) {
  for (int j = 0; j < 7; ++j) d.qpos[idx.arm_qpos[j]] = q[j];
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
}

Eigen::Isometry3d SitePose(const mjData& d, int site) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(d.site_xpos[3 * site], d.site_xpos[3 * site + 1], d.site_xpos[3 * site + 2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.site_xmat + 9 * site);
  return X;
}

}  // namespace

Eigen::Isometry3d TcpPose(const mjModel& m, mjData& scratch, const twin::CellIndex& idx,
                          const std::array<double, 7>& q_rad) {
  SetArm(m, scratch, idx, q_rad);
  return SitePose(scratch, idx.tcp_site);
}

TcpIkResult SolveTcpIk(const mjModel& m, mjData& d, const twin::CellIndex& idx,
                       const Eigen::Vector3d& p_WT_m, const Eigen::Matrix3d& R_WT,
                       const std::array<double, 7>& q_seed_rad, const TcpIkOptions& options) {
  TcpIkResult r;
  r.q_rad = q_seed_rad;
  std::vector<mjtNum> jacp(3 * static_cast<size_t>(m.nv)), jacr(3 * static_cast<size_t>(m.nv));
  for (r.iterations = 0; r.iterations < options.max_iterations; ++r.iterations) {
    // Pose error: position, and the rotation vector taking the current frame to the target.
    SetArm(m, d, idx, r.q_rad);
    const Eigen::Isometry3d X = SitePose(d, idx.tcp_site);
    const Eigen::Vector3d e_p = p_WT_m - X.translation();
    const Eigen::AngleAxisd aa(R_WT * X.linear().transpose());
    const Eigen::Vector3d e_r = aa.angle() * aa.axis();
    r.position_error_m = e_p.norm();
    r.rotation_error_rad = std::abs(aa.angle());
    if (r.position_error_m < options.position_tol_m && r.rotation_error_rad < options.rotation_tol_rad) {
      r.converged = true;
      break;
    }
    // 6x7 Jacobian of the arm's dofs.
    mj_jacSite(&m, &d, jacp.data(), jacr.data(), idx.tcp_site);
    Eigen::Matrix<double, 6, 7> J;
    for (int j = 0; j < 7; ++j)
      for (int k = 0; k < 3; ++k) {
        J(k, j) = jacp[k * m.nv + idx.arm_dof[j]];
        J(3 + k, j) = jacr[k * m.nv + idx.arm_dof[j]];
      }
    Eigen::Matrix<double, 6, 1> e;
    e << e_p, e_r;
    // Damped least squares step, clamped, then projected into the joint limits.
    const Eigen::Matrix<double, 6, 6> A = J * J.transpose() + options.damping * Eigen::Matrix<double, 6, 6>::Identity();
    Eigen::Matrix<double, 7, 1> dq = J.transpose() * A.ldlt().solve(e);
    const double n = dq.cwiseAbs().maxCoeff();
    if (n > options.max_step_rad) dq *= options.max_step_rad / n;
    for (int j = 0; j < 7; ++j) {
      const int jid = idx.arm_joint[j];
      r.q_rad[j] = std::clamp(r.q_rad[j] + dq[j], m.jnt_range[2 * jid] + 1e-4, m.jnt_range[2 * jid + 1] - 1e-4);
    }
  }
  return r;
}

}  // namespace twinpick::planner
