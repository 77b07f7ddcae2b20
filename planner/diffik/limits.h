#pragma once
// The limits of the differential IK (mink's limits): joint position and per-step velocity limits
// as bounds on dq, and the collision limit as rows G dq <= h of one configuration.
#include <algorithm>
#include <vector>

#include <Eigen/Core>

#include "planner/diffik/diffik.h"

namespace twinpick::planner::diffik {

// lb = max(q_min - q, -max_step), ub = min(q_max - q, max_step); a q outside its range may move
// back by at most max_step per step (lb <= ub always holds).
void JointStepBounds(const kinematics::ArmKinematics& kin, const Vector7d& q_rad, double max_joint_step_rad,
                     Vector7d* lb_rad, Vector7d* ub_rad);

// Collision rows of one configuration, one per close pair (distance < threshold_m):
// environment pairs  -n^T J_p dq <= gain (d - d_min),  J_p = PointJacobian at the robot witness;
// self pairs         -n^T (J_a - J_b) dq <= gain (d - d_min);
// a pair already closer than d_min gets the bound 0 (it may not get closer; dq = 0 is feasible).
struct CollisionRows {
  Eigen::Matrix<double, Eigen::Dynamic, 7> G;  // rows x 7 [m/rad]
  Eigen::VectorXd h;                           // rows [m]
  std::vector<int> pair;                       // per row: ClosePairs index, or #env + CloseSelfPairs index
  double min_distance_m = 1e9;                 // closest pair seen (1e9 when none)
  int rows() const { return static_cast<int>(h.size()); }
};
// query_threshold_m > threshold_m looks further (min_distance_m then covers every pair closer
// than query_threshold_m) but still builds rows only for the pairs closer than threshold_m.
CollisionRows BuildCollisionRows(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                                 const kinematics::ArmKinematics::Frames& frames, const DiffIkOptions& options,
                                 double threshold_m, double query_threshold_m = 0.0);

// Upper bound (first order) on how far any point of any robot proxy moves under dq [m].
double MaxProxyDisplacementM(const kinematics::ArmKinematics& kin, const kinematics::ArmKinematics::Frames& frames,
                             const Vector7d& dq_rad);

// Query distance that covers a step: pairs farther than this cannot reach d_min with a step
// that moves proxy points by at most displacement_m.
inline double CoveringThresholdM(const DiffIkOptions& options, double displacement_m) {
  return std::max(options.collision_activation_m, options.collision_margin_m + 1.25 * displacement_m + 1e-3);
}

}  // namespace twinpick::planner::diffik
