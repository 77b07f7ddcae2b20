#pragma once
// A simple damped-least-squares IK of the TCP site on the cell's own MuJoCo model.
// (The scripted demo's IK; the motion core of a later issue replaces it with the QP Diff-IK.)
#include <array>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/cell_model.h"

namespace twinpick::planner {

struct TcpIkOptions {
  int max_iterations = 300;
  double damping = 1e-3;          // lambda^2 of the damped least squares
  double position_tol_m = 1e-4;
  double rotation_tol_rad = 1e-3;
  double max_step_rad = 0.2;      // per-iteration joint step clamp
};

struct TcpIkResult {
  bool converged = false;
  std::array<double, 7> q_rad{};
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  int iterations = 0;
};

// Solve for arm joints that put the TCP at (p_WT, R_WT), starting from q_seed; joints stay
// within their limits. scratch is any mjData of m (its arm qpos is overwritten).
TcpIkResult SolveTcpIk(const mjModel& m, mjData& scratch, const twin::CellIndex& idx,
                       const Eigen::Vector3d& p_WT_m, const Eigen::Matrix3d& R_WT,
                       const std::array<double, 7>& q_seed_rad, const TcpIkOptions& options = {});

// TCP pose at the arm configuration q (forward kinematics through MuJoCo).
Eigen::Isometry3d TcpPose(const mjModel& m, mjData& scratch, const twin::CellIndex& idx,
                          const std::array<double, 7>& q_rad);

}  // namespace twinpick::planner
