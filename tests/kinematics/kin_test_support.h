#pragma once
// Shared helpers of the kinematics tests: the cell, random configurations, MuJoCo poses.
#include <algorithm>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "planner/kinematics/arm_kinematics.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::planner::kinematics::testing {

// A random configuration inside the joint limits.
inline Vector7d RandomConfiguration(const ArmKinematics& kin, std::mt19937& rng) {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(kin.q_min_rad()[j], kin.q_max_rad()[j])(rng);
  return q;
}

inline Vector7d ReadyConfiguration() {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

// MuJoCo's kinematics at arm configuration q (other joints at qpos0).
inline void MujocoKinematics(const mjModel& m, mjData& d, const twin::CellIndex& idx, const Vector7d& q) {
  for (int i = 0; i < m.nq; ++i) d.qpos[i] = m.qpos0[i];
  for (int j = 0; j < 7; ++j) d.qpos[idx.arm_qpos[j]] = q[j];
  mj_kinematics(&m, &d);
  mj_comPos(&m, &d);
}

inline Eigen::Isometry3d Pose(const mjtNum* pos, const mjtNum* mat) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(pos[0], pos[1], pos[2]);
  X.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(mat);
  return X;
}

// Distance from a point to a segment a-b.
inline double PointSegmentDistance(const Eigen::Vector3d& p, const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  const Eigen::Vector3d d = b - a;
  const double dd = d.squaredNorm();
  const double t = dd > 0 ? std::clamp((p - a).dot(d) / dd, 0.0, 1.0) : 0.0;
  return (a + t * d - p).norm();
}

}  // namespace twinpick::planner::kinematics::testing
