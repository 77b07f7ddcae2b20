#pragma once
// The paper's constrained denoising step (FACTS §1) for one candidate: the six configurations of
// diffik's pick-and-place problem (pick, pick approach, pick entry, place, place approach, place
// entry) plus the place twist variable xi_beta, where the pick is driven not toward a fixed grasp
// pose but by a desired TCP twist (the network's denoising twist):
//   min ||S (J_W,0 dq_0 - V dt)||^2 + posture/damping + (xi_o - xi_beta)^T Q (xi_o - xi_beta)
//   s.t. the approach/entry and hand-object coupling rows of diffik/pick_place.h, joint and step
//   bounds, collision rows of every configuration.
// J_W,0 is the TCP's world Jacobian ([w; v], world axes, TCP point), so the twist has the
// networks' convention (learning::ApplyTwist). diffik::PickPlaceProblem cannot take a twist (its
// pick target is fixed at construction), so this is its sibling built on diffik's public task,
// limit and SE(3) helpers; the row equations are the same.
#include <array>

#include <Eigen/Geometry>

#include "planner/diffik/diffik.h"
#include "planner/diffik/pick_place.h"
#include "planner/diffik/pick_place_terms.h"
#include "planner/diffik/se3.h"
#include "planner/qp/dense_qp.h"

namespace twinpick::planner::pickplace {

using diffik::Vector6d;
using kinematics::Vector7d;

class DenoisingProblem {
 public:
  // The pick group (0, 1, 2) starts at q_pick_rad, the place group (3, 4, 5) at q_place_rad; the
  // object's place pose starts where the place hand would carry it with the current grasp:
  // X_WO_beta = X_WH(q_place) X_OH_pick^-1, X_OH_pick = X_WO_pick^-1 X_WH(q_pick) (so the
  // hand-object coupling holds at the start). spec.X_WH_pick is not used. Posture targets: the
  // start configurations. Throws twinpick::InputError on invalid options or spec.
  DenoisingProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                   const diffik::PickPlaceSpec& spec, const Vector7d& q_pick_rad, const Vector7d& q_place_rad,
                   const diffik::DiffIkOptions& options);

  // One coupled QP with the pick TCP following V_W (world [w; v]) for options.dt_s; the joint step
  // bound is options.max_joint_step_rad x joint_step_scale (a step of a shorter reverse schedule
  // stands for several of the K-step one: the same joint speed per step of the schedule).
  qp::QpStatus StepTwist(const Vector6d& V_W, double joint_step_scale = 1.0);
  // One coupled QP holding the pick TCP at X_hold (frame task), followed by a projection QP onto
  // the couplings (damping only, full correction).
  qp::QpStatus StepHold(const Eigen::Isometry3d& X_hold);
  // StepHold at the current pick TCP pose until the couplings and the place converge
  // (1e-4 m, 1e-3 rad), max_iterations, or no 1 % progress in kPolishStallWindow iterations;
  // returns the errors.
  diffik::PickPlaceErrors Polish(int max_iterations);

  // Errors: 0 zero (no pick target); 1, 2, 4, 5 vs the offsets; 3 the hand-object residual and
  // the place error in the directions the mode fixes (as diffik::PickPlaceProblem::Errors).
  diffik::PickPlaceErrors Errors() const;
  // The state as diffik's solved-set type (ok when within the tolerances) for the motion stage.
  diffik::PickPlaceConfigurations Configurations() const;

  const std::array<Vector7d, 6>& q_rad() const { return q_rad_; }
  Eigen::Isometry3d HandPose(int k) const { return kin_.TcpPose(q_rad_[k]); }
  const Eigen::Isometry3d& X_WO_beta() const { return X_WO_beta_; }
  int steps() const { return steps_; }
  int failed_steps() const { return failed_steps_; }
  int qp_solves() const { return solves_; }  // QPs solved (widenings and retries included)

  static constexpr int kNumVariables = 6 * 7 + 6;
  static constexpr double kPositionTolM = 1e-4;
  static constexpr double kRotationTolRad = 1e-3;
  static constexpr int kPolishStallWindow = 10;

 private:
  enum class Mode { kTwist, kHold, kProjection };
  qp::QpStatus Solve(Mode mode, const Vector6d& V_W, const Eigen::Isometry3d& X_hold, double joint_step_scale = 1.0);

  const kinematics::ArmKinematics& kin_;
  const kinematics::CollisionModel* collision_;
  diffik::PickPlaceSpec spec_;
  diffik::DiffIkOptions options_;
  std::array<Vector7d, 6> q_posture_rad_;
  std::array<Vector7d, 6> q_rad_;
  Eigen::Isometry3d X_WO_beta_;
  diffik::PickPlaceOffsets offsets_;  // R_k (approach) and L_k (entry) of the spec
  qp::DenseQpSolver solver_;
  qp::QpProblem qp_;  // the step's problem, rebuilt in place every solve (keeps its storage)
  int steps_ = 0;
  int failed_steps_ = 0;
  int solves_ = 0;
  // Per configuration: the collision query distance the previous step needed (steps are smooth,
  // so starting there saves most re-solves after a widening).
  std::array<double, 6> last_threshold_m_{};
  // Per configuration: how far every pair is at least (skips queries that would find nothing).
  diffik::CollisionClearance clearance_;
  // This step's collision rows per configuration (a widening rebuilds only the widened ones).
  diffik::StepCollisionRows step_rows_;
};

}  // namespace twinpick::planner::pickplace
