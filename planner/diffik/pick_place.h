#pragma once
// The paper's coupled pick-and-place IK (FACTS §1) as an iterable problem: six configurations
// (pick, pick approach, pick entry, place, place approach, place entry) plus the place twist
// variable xi_beta, one QP per step. SolvePickPlace (diffik.h) iterates it to convergence; the
// class exposes every step for tests and for callers that drive the pick with their own twists.
//
// QP variables x = [dq_0 .. dq_5 (7 each, rad), xi_beta (6: w [rad], v [m], world axes at the
// object origin)], Hessian blocks {7,7,7,7,7,7,6}. Equality rows (30):
//   approach/entry k of anchor a (k = 1, 2 of a = 0; k = 4, 5 of a = 3), X_k = L_k X_a R_k:
//     JrInv(c_k) Jb_k dq_k - JlInv(c_k) Ad(R_k^-1) Jb_a dq_a = -alpha c_k,  c_k = log((L_k X_a R_k)^-1 X_k)
//   hand-object, X_OH_pick = X_WO_pick^-1 X_WH(q_0), X_OH_place = X_WO_beta^-1 X_WH(q_3):
//     JrInv(c) Jb_3 dq_3 - JlInv(c) (Jb_0 dq_0 + Ad(X_HO_pick) M xi_beta) = -alpha c,
//     c = log(X_OH_pick^-1 X_OH_place), M = diag(R_WO_beta^T, R_WO_beta^T)
// (Jb = TCP body Jacobian; alpha <= 1 limits the correction per step).
#include <array>

#include "planner/diffik/diffik.h"
#include "planner/diffik/pick_place_terms.h"
#include "planner/diffik/se3.h"

namespace twinpick::planner::diffik {

class PickPlaceProblem {
 public:
  // All six configurations start at q_seed; the object's place pose starts where the hand at
  // q_seed would carry it with the spec's grasp: X_WO_beta = X_WH(q_seed) X_WH_pick^-1 X_WO_pick.
  // Throws twinpick::InputError on invalid options or spec.
  PickPlaceProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                   const PickPlaceSpec& spec, const Vector7d& q_seed_rad, const DiffIkOptions& options);
  // Each configuration starts at (and its posture term pulls toward) its own seed; the object's
  // place pose starts where the hand at q_seed_rad[3] would carry it.
  PickPlaceProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                   const PickPlaceSpec& spec, const std::array<Vector7d, 6>& q_seed_rad, const DiffIkOptions& options);

  // One coupled QP step plus a projection QP onto the couplings (damping only, equalities at
  // full correction); the state advances only when the status is kOptimal.
  qp::QpStatus Step();

  // Errors of the current state: 0 TCP vs X_WH_pick; 1, 2, 4, 5 TCP vs its offset from the
  // anchor's current TCP; 3 the larger of the hand-object residual and the object's place error
  // in the directions the mode fixes.
  PickPlaceErrors Errors() const;

  const std::array<Vector7d, 6>& q_rad() const { return q_rad_; }
  const Eigen::Isometry3d& X_WO_beta() const { return X_WO_beta_; }  // the object's place pose
  Eigen::Isometry3d HandPose(int k) const { return kin_.TcpPose(q_rad_[k]); }
  Eigen::Isometry3d X_OH_pick() const;
  Eigen::Isometry3d X_OH_place() const;
  // Desired TCP pose of approach/entry configuration k (1, 2, 4, 5) from its anchor's TCP.
  Eigen::Isometry3d OffsetPose(int k) const;
  int collision_rows() const { return collision_rows_; }
  int coupling_retries() const { return coupling_retries_; }  // steps that needed a smaller correction

  static constexpr int kNumVariables = 6 * 7 + 6;

 private:
  // One QP: the full step, or (projection) only damping + the coupling rows at full correction.
  qp::QpStatus Solve(bool projection);

  const kinematics::ArmKinematics& kin_;
  const kinematics::CollisionModel* collision_;
  PickPlaceSpec spec_;
  DiffIkOptions options_;
  std::array<Vector7d, 6> q_posture_rad_;  // per configuration: its seed
  std::array<Vector7d, 6> q_rad_;
  Eigen::Isometry3d X_WO_beta_;
  PickPlaceOffsets offsets_;      // R_k (approach) and L_k (entry) of the spec
  qp::DenseQpSolver solver_;
  int collision_rows_ = 0;
  int coupling_retries_ = 0;
};

}  // namespace twinpick::planner::diffik
