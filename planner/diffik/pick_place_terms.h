#pragma once
// The pieces of the six-configuration pick-and-place QP (pick_place.h) that every driver of it
// shares: input checks, the linearisation, the place cost, the coupling rows, the stacked
// collision rows and their widening, and the coupling/place errors. diffik::PickPlaceProblem
// drives the pick toward a fixed grasp pose; pickplace::DenoisingProblem drives it by a twist.
// Variables x = [dq_0 .. dq_5 (7 each), xi_beta (6)], kPickPlaceBeta = first column of xi_beta.
#include <array>

#include <Eigen/Geometry>

#include "planner/diffik/diffik.h"
#include "planner/diffik/limits.h"
#include "planner/diffik/se3.h"
#include "planner/diffik/stall_monitor.h"
#include "planner/qp/dense_qp.h"

namespace twinpick::planner::diffik {

inline constexpr int kPickPlaceBeta = 42;
inline constexpr std::array<int, 4> kOffsetConfigs = {1, 2, 4, 5};  // approach / entry configurations

// Anchor of configuration k (0 pick, 3 place) and whether k is an entry (raised) configuration.
inline int Anchor(int k) { return k < 3 ? 0 : 3; }
inline bool IsEntry(int k) { return k == 2 || k == 5; }

// Errors of the six configurations: position [m] and rotation [rad] per configuration, maxima.
struct PickPlaceErrors {
  std::array<double, 6> position_m{};    // per configuration (see PickPlaceProblem::Errors)
  std::array<double, 6> rotation_rad{};
  double max_position_m = 0.0;
  double max_rotation_rad = 0.0;
  double hand_object_mismatch = 0.0;     // Frobenius norm of X_OH(pick) - X_OH(place) (4x4)
};

// Throws twinpick::InputError for invalid options, non-rigid poses (X_WH_pick only when
// check_pick_pose), negative or non-finite offsets, or a bad region.
void ValidatePickPlaceInputs(const DiffIkOptions& options, const PickPlaceSpec& spec, bool check_pick_pose);

// R_k (approach: back along the TCP z axis) and L_k (entry: up in world z) of the spec.
struct PickPlaceOffsets {
  Eigen::Isometry3d X_approach = Eigen::Isometry3d::Identity();
  Eigen::Isometry3d X_entry_up = Eigen::Isometry3d::Identity();
  explicit PickPlaceOffsets(const PickPlaceSpec& spec);
  // Desired TCP pose of configuration k (1, 2, 4, 5) from its anchor's TCP pose.
  Eigen::Isometry3d OffsetPose(int k, const Eigen::Isometry3d& X_W_anchor) const;
};

// TCP pose, world and body Jacobians, and link frames of every configuration.
struct PickPlaceLinearisation {
  std::array<Eigen::Isometry3d, 6> X_WH;
  std::array<kinematics::Jacobian6x7, 6> J_W;
  std::array<Eigen::Matrix<double, 6, 7>, 6> Jb;
  std::array<kinematics::ArmKinematics::Frames, 6> frames;
};
PickPlaceLinearisation Linearise(const kinematics::ArmKinematics& kin, const std::array<Vector7d, 6>& q_rad);

// An empty problem of the right size: zero H and g, Hessian blocks, unbounded variables.
qp::QpProblem EmptyPickPlaceQp();
// The same in place, keeping p's storage (no allocation when the sizes repeat).
void ResetPickPlaceQp(qp::QpProblem* p);

// Place cost (xi_o - xi_beta)^T Q (xi_o - xi_beta) with Q per place mode (and the region's bounds
// on xi_beta), plus damping on xi_beta; Q = 0 in the projection QP.
void AddPlaceCost(const PickPlaceSpec& spec, const Eigen::Isometry3d& X_WO_beta, const DiffIkOptions& options,
                  bool projection, qp::QpProblem* p);

// The 30 coupling equality rows (approach/entry offsets, hand-object) at correction scale `scale`.
void SetCouplingRows(const PickPlaceSpec& spec, const PickPlaceOffsets& offsets, const PickPlaceLinearisation& lin,
                     const Eigen::Isometry3d& X_WO_beta, double scale, qp::QpProblem* p);

// Per configuration: a lower bound on the distance of every robot pair (environment and self),
// carried over steps so that a configuration no pair can reach skips its collision query (its
// rows would be empty). A query looks kClearanceLookahead_m beyond its threshold to set the
// bound; each step lowers it by twice (self pairs: both ends move) the step's proxy displacement.
struct CollisionClearance {
  static constexpr double kClearanceLookahead_m = 0.015;
  std::array<double, 6> lower_bound_m;
  CollisionClearance() { lower_bound_m.fill(-1.0); }  // unknown: query
  void Moved(int k, double displacement_m) { lower_bound_m[k] -= 2.0 * displacement_m; }
};

// The collision rows of the step being solved, per configuration, with the threshold each was
// built at: a widening re-queries only the configurations whose threshold rose (the others' rows
// would come out the same). Reset() at the start of every step (the frames change).
struct StepCollisionRows {
  std::array<CollisionRows, 6> rows;
  std::array<double, 6> threshold_m;
  StepCollisionRows() { Reset(); }
  void Reset() { threshold_m.fill(-1.0); }  // none built this step
};

// Collision rows of every configuration at its query threshold, stacked into p->C, p->d; returns
// the row count (0 without a collision model). With a clearance, configurations whose bound is
// at least their threshold are not queried (the same rows), and the others update their bound.
// With step_rows, a configuration whose rows were built this step at the same threshold keeps them.
int SetCollisionRows(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                     const PickPlaceLinearisation& lin, const DiffIkOptions& options,
                     const std::array<double, 6>& threshold_m, qp::QpProblem* p,
                     CollisionClearance* clearance = nullptr, StepCollisionRows* step_rows = nullptr);

// Raise each configuration's threshold to what the step x needs; true when one was raised.
// moved_m (optional): each configuration's MaxProxyDisplacementM for x, as computed on the way.
bool WidenCollisionThresholds(const kinematics::ArmKinematics& kin, const PickPlaceLinearisation& lin,
                              const DiffIkOptions& options, const Eigen::VectorXd& x, std::array<double, 6>* threshold_m,
                              std::array<double, 6>* moved_m = nullptr);

// Errors of configurations 1..5 (0 left at zero): offsets, and at 3 the larger of the hand-object
// residual and the object's place error in the directions the mode fixes; maxima over all six.
PickPlaceErrors CouplingAndPlaceErrors(const PickPlaceSpec& spec, const PickPlaceOffsets& offsets,
                                       const std::array<Eigen::Isometry3d, 6>& X_WH, const Eigen::Isometry3d& X_WO_beta);

// The object's place pose moved by xi_beta (mixed frame: world axes at the object).
void ApplyPlaceTwist(const Vector6d& xi_beta, Eigen::Isometry3d* X_WO_beta);

}  // namespace twinpick::planner::diffik
