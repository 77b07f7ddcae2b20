#pragma once
// Differential IK as one QP per step (the mink design): tasks (frame pose, posture, damping)
// become the objective, limits (joint position, velocity, collision avoidance) become
// inequalities, over one or several stacked configurations with coupling equality rows.
// Units: a step is a joint displacement dq [rad] applied over dt_s; the collision limit bounds
// the per-step approach of each close proxy pair: -n^T J_p dq <= gain * (d - d_min).
#include <array>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "planner/qp/dense_qp.h"

namespace twinpick::planner::diffik {

using kinematics::Vector7d;

struct DiffIkOptions {
  double dt_s = 1.0;                  // a twist V is applied for dt_s: target displacement = V dt
  double task_gain = 1.0;             // fraction of the pose error corrected per step, (0, 1]
  double position_weight = 1.0;       // per metre
  double orientation_weight = 0.3;    // per radian
  double posture_weight = 1e-3;       // pull toward q_posture
  double damping = 1e-4;              // Levenberg-Marquardt style regularisation on dq
  double max_joint_step_rad = 0.10;   // velocity limit expressed per step
  double collision_margin_m = 0.01;   // d_min
  double collision_activation_m = 0.05;  // pairs closer than this get a row
  double collision_gain = 0.5;        // fraction of (d - d_min) that may be closed per step
  bool self_collision = true;         // also rows for close non-adjacent link pairs
  bool IsValid(std::string* why) const;
};

// Frame task: drive the TCP to X_W_target; per-axis weights of [w; v] in the target frame.
struct FrameTask {
  Eigen::Isometry3d X_W_target = Eigen::Isometry3d::Identity();
  Eigen::Matrix<double, 6, 1> weights = Eigen::Matrix<double, 6, 1>::Ones();
};

struct StepResult {
  qp::QpStatus status = qp::QpStatus::kInvalidProblem;
  Vector7d dq_rad = Vector7d::Zero();
  double position_error_m = 0.0;     // before the step
  double rotation_error_rad = 0.0;   // before the step
  int collision_rows = 0;
};

// One differential-IK step at q (collision may be null: no collision limit).
StepResult SolveStep(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                     const Vector7d& q_rad, const FrameTask& task, const Vector7d& q_posture_rad,
                     const DiffIkOptions& options, qp::DenseQpSolver& solver);

struct IkResult {
  bool converged = false;
  Vector7d q_rad = Vector7d::Zero();
  double position_error_m = 0.0;
  double rotation_error_rad = 0.0;
  int iterations = 0;
  std::string message;
};

// Iterate SolveStep until the pose is reached within the tolerances, max_iterations, or no 1 %
// progress of the TCP error in stall_window iterations (a limit or a collision row holds the TCP;
// 0: no stall exit). The result holds the last configuration either way.
inline constexpr int kPoseIkStallWindow = 20;
IkResult SolvePoseIk(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                     const Vector7d& q_seed_rad, const Eigen::Isometry3d& X_W_target,
                     const DiffIkOptions& options, double position_tol_m = 1e-4,
                     double rotation_tol_rad = 1e-3, int max_iterations = 200,
                     int stall_window = kPoseIkStallWindow);

// ---- The paper's multi-configuration pick-and-place problem (FACTS §1) ----
// Six configurations stacked: pick, pick approach (10 cm back along the approach axis, same
// rotation), pick entry (approach raised 20 cm), place, place approach, place entry. The hand-
// object transform is shared: the place hand pose is X_WO_place * X_OH, with the object's place
// pose moved by a twist variable xi_beta whose cost (xi_o - xi_beta)^T Q (xi_o - xi_beta) leaves
// free the directions with Q = 0 ("upright, any yaw": Q[yaw] = 0; "anywhere in a region":
// Q[x] = Q[y] = 0 plus bounds).
enum class PlaceMode { kSinglePose, kUprightAnyYaw, kRegion };

struct PickPlaceSpec {
  Eigen::Isometry3d X_WH_pick = Eigen::Isometry3d::Identity();   // hand (TCP) pose at the grasp
  Eigen::Isometry3d X_WO_pick = Eigen::Isometry3d::Identity();   // object pose at the pick
  Eigen::Isometry3d X_WO_place = Eigen::Isometry3d::Identity();  // desired object pose at the place
  PlaceMode place_mode = PlaceMode::kUprightAnyYaw;
  Eigen::Vector2d region_half_extent_m = Eigen::Vector2d::Zero(); // kRegion: allowed |dx|, |dy|
  double approach_back_m = 0.10;
  double entry_up_m = 0.20;
};

struct PickPlaceConfigurations {
  bool ok = false;
  std::string message;
  // pick, pick approach, pick entry, place, place approach, place entry
  std::array<Vector7d, 6> q_rad{};
  Eigen::Isometry3d X_WH_place = Eigen::Isometry3d::Identity();  // solved hand pose at the place
  Eigen::Isometry3d X_WO_place = Eigen::Isometry3d::Identity();  // solved object pose (yaw chosen)
  int iterations = 0;
  double max_position_error_m = 0.0;
  double max_rotation_error_rad = 0.0;
  double hand_object_mismatch = 0.0;  // || X_OH(pick) - X_OH(place) ||, should be ~0
};

// Solve the six configurations jointly by iterating the coupled QP from q_seed (all six start
// there); collision limits on every configuration (the target object's shape may be ignored
// for the gripper at pick/place via CollisionModel::SetIgnored by the caller).
PickPlaceConfigurations SolvePickPlace(const kinematics::ArmKinematics& kin,
                                       const kinematics::CollisionModel* collision,
                                       const PickPlaceSpec& spec, const Vector7d& q_seed_rad,
                                       const DiffIkOptions& options, int max_iterations = 300);
// The same with a seed per configuration (pick, pick approach, pick entry, place, place approach,
// place entry), e.g. the pick group at the grasp's own IK solution and the place group at an IK
// of the hand at the place: the escape when the ready-seeded solve is trapped by a joint limit.
PickPlaceConfigurations SolvePickPlace(const kinematics::ArmKinematics& kin,
                                       const kinematics::CollisionModel* collision,
                                       const PickPlaceSpec& spec, const std::array<Vector7d, 6>& q_seed_rad,
                                       const DiffIkOptions& options, int max_iterations = 300);

}  // namespace twinpick::planner::diffik
