#include "planner/kinematics/arm_kinematics.h"

#include <cmath>
#include <string>

#include "common/input_error.h"

namespace twinpick::planner::kinematics {
namespace {

// Body frame in its parent at qpos0, from body_pos (x, y, z) and body_quat (w, x, y, z).
Eigen::Isometry3d BodyInParent(const mjModel& m, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const mjtNum* p = m.body_pos + 3 * body;
  const mjtNum* q = m.body_quat + 4 * body;
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  return X;
}

// Id of body "panda_link<i>", or throws.
int ArmBody(const mjModel& m, int i) {
  const std::string name = "panda_link" + std::to_string(i);
  const int b = mj_name2id(&m, mjOBJ_BODY, name.c_str());
  if (b < 0) throw twinpick::InputError("<model>", name, "body missing from the compiled model");
  return b;
}

// Rotation by angle about a unit axis (Rodrigues), written out for speed.
inline Eigen::Matrix3d AxisRotation(const Eigen::Vector3d& u, double angle_rad) {
  const double c = std::cos(angle_rad), s = std::sin(angle_rad), t = 1.0 - c;
  Eigen::Matrix3d R;
  R << t * u.x() * u.x() + c, t * u.x() * u.y() - s * u.z(), t * u.x() * u.z() + s * u.y(),
      t * u.x() * u.y() + s * u.z(), t * u.y() * u.y() + c, t * u.y() * u.z() - s * u.x(),
      t * u.x() * u.z() - s * u.y(), t * u.y() * u.z() + s * u.x(), t * u.z() * u.z() + c;
  return R;
}

}  // namespace

Eigen::Isometry3d BodyInAncestor(const mjModel& m, int body, int ancestor) {
  // Compose parent-relative frames up the tree until the ancestor is reached.
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  int b = body;
  while (b != ancestor) {
    if (b <= 0) {
      throw twinpick::InputError("<model>", "body " + std::to_string(body),
                             "body " + std::to_string(ancestor) + " is not its ancestor");
    }
    X = BodyInParent(m, b) * X;
    b = m.body_parentid[b];
  }
  return X;
}

ArmKinematics::ArmKinematics(const mjModel& m, const twin::CellIndex& idx) {
  // Base: panda_link0 in the world, through any fixed bodies above it.
  const int link0 = ArmBody(m, 0);
  X_WL0_ = BodyInAncestor(m, link0, 0);
  // The chain: each panda_link<i> is a child of panda_link<i-1> with one hinge panda_joint<i>.
  int parent = link0;
  for (int i = 0; i < 7; ++i) {
    const int body = ArmBody(m, i + 1);
    const int jnt = idx.arm_joint[i];
    const std::string jname = "panda_joint" + std::to_string(i + 1);
    if (m.body_parentid[body] != parent) {
      throw twinpick::InputError("<model>", "panda_link" + std::to_string(i + 1), "is not a child of the previous link");
    }
    if (m.jnt_bodyid[jnt] != body || m.jnt_type[jnt] != mjJNT_HINGE || m.body_jntnum[body] != 1) {
      throw twinpick::InputError("<model>", jname, "must be the only joint of its link, a hinge");
    }
    X_PL_[i] = BodyInParent(m, body);
    axis_L_[i] = Eigen::Vector3d(m.jnt_axis[3 * jnt], m.jnt_axis[3 * jnt + 1], m.jnt_axis[3 * jnt + 2]).normalized();
    anchor_L_[i] = Eigen::Vector3d(m.jnt_pos[3 * jnt], m.jnt_pos[3 * jnt + 1], m.jnt_pos[3 * jnt + 2]);
    q_ref_rad_[i] = m.qpos0[m.jnt_qposadr[jnt]];
    // Joint ranges (an unlimited joint gets +-inf).
    if (m.jnt_limited[jnt]) {
      q_min_rad_[i] = m.jnt_range[2 * jnt];
      q_max_rad_[i] = m.jnt_range[2 * jnt + 1];
    } else {
      q_min_rad_[i] = -INFINITY;
      q_max_rad_[i] = INFINITY;
    }
    parent = body;
  }
  // TCP: the site's frame in its body, then that body in link 7 (gripper joints at qpos0).
  const int site = idx.tcp_site;
  Eigen::Isometry3d X_BT = Eigen::Isometry3d::Identity();
  const mjtNum* sq = m.site_quat + 4 * site;
  X_BT.linear() = Eigen::Quaterniond(sq[0], sq[1], sq[2], sq[3]).normalized().toRotationMatrix();
  X_BT.translation() = Eigen::Vector3d(m.site_pos[3 * site], m.site_pos[3 * site + 1], m.site_pos[3 * site + 2]);
  X_L7T_ = BodyInAncestor(m, m.site_bodyid[site], parent) * X_BT;
  proxies_ = ReadRobotProxies(m, idx);
}

void ArmKinematics::ComputeFrames(const Vector7d& q_rad, Frames* frames) const {
  // Walk the chain: X_WL[i+1] = X_WL[i] * X_PL * (rotation about the hinge at its anchor).
  frames->X_WL[0] = X_WL0_;
  for (int i = 0; i < 7; ++i) {
    const Eigen::Isometry3d& X_WP = frames->X_WL[i];
    Eigen::Isometry3d& X_WL = frames->X_WL[i + 1];
    const Eigen::Matrix3d R_WJ = X_WP.linear() * X_PL_[i].linear();  // link frame before turning
    const Eigen::Vector3d p_WJ = X_WP * X_PL_[i].translation();
    const Eigen::Matrix3d R_J = AxisRotation(axis_L_[i], q_rad[i] - q_ref_rad_[i]);
    X_WL.linear() = R_WJ * R_J;
    // The anchor stays put: p_WL = p_WJ + R_WJ a - R_WL a.
    X_WL.translation() = p_WJ + R_WJ * anchor_L_[i] - X_WL.linear() * anchor_L_[i];
    frames->axis_W[i] = R_WJ * axis_L_[i];
    frames->origin_W[i] = p_WJ + R_WJ * anchor_L_[i];
  }
  frames->X_WT = frames->X_WL[7] * X_L7T_;
}

Eigen::Isometry3d ArmKinematics::TcpPose(const Vector7d& q_rad) const {
  Frames f;
  ComputeFrames(q_rad, &f);
  return f.X_WT;
}

void ArmKinematics::TcpPoseAndJacobian(const Vector7d& q_rad, Eigen::Isometry3d* X_WT, Jacobian6x7* J) const {
  // Frames, then the geometric Jacobian at the TCP: column i = [a_i; a_i x (p_T - o_i)].
  Frames f;
  ComputeFrames(q_rad, &f);
  *X_WT = f.X_WT;
  const Eigen::Vector3d p_WT = f.X_WT.translation();
  for (int i = 0; i < 7; ++i) {
    J->block<3, 1>(0, i) = f.axis_W[i];
    J->block<3, 1>(3, i) = f.axis_W[i].cross(p_WT - f.origin_W[i]);
  }
}

Jacobian3x7 ArmKinematics::PointJacobian(const Frames& frames, int link, const Eigen::Vector3d& p_W) const {
  // Joints 1..link move a point on link `link`; the others (and the fixed base) do not.
  if (link < 0 || link > 7) throw twinpick::InputError("PointJacobian", "link", "must be 0..7, got " + std::to_string(link));
  Jacobian3x7 J = Jacobian3x7::Zero();
  for (int i = 0; i < link; ++i) J.col(i) = frames.axis_W[i].cross(p_W - frames.origin_W[i]);
  return J;
}

Jacobian6x7 ArmKinematics::FrameJacobian(const Frames& frames, int link, const Eigen::Vector3d& p_W) const {
  if (link < 0 || link > 7) throw twinpick::InputError("FrameJacobian", "link", "must be 0..7, got " + std::to_string(link));
  Jacobian6x7 J = Jacobian6x7::Zero();
  for (int i = 0; i < link; ++i) {
    J.block<3, 1>(0, i) = frames.axis_W[i];
    J.block<3, 1>(3, i) = frames.axis_W[i].cross(p_W - frames.origin_W[i]);
  }
  return J;
}

}  // namespace twinpick::planner::kinematics
