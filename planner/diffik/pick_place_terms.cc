// Shared terms of the six-configuration pick-and-place QP (see pick_place_terms.h).
#include "planner/diffik/pick_place_terms.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "planner/diffik/tasks.h"
#include "common/input_error.h"

namespace twinpick::planner::diffik {
namespace {

constexpr double kMaxCorrectionM = 0.05;    // coupling correction per step, translation
constexpr double kMaxCorrectionRad = 0.25;  // and rotation

// Scale that limits a correction -alpha c to the per-step maxima, times `scale`.
double CorrectionAlpha(const Vector6d& c, double scale) {
  double a = 1.0;
  const double cw = c.head<3>().norm(), cv = c.tail<3>().norm();
  if (cw > kMaxCorrectionRad) a = std::min(a, kMaxCorrectionRad / cw);
  if (cv > kMaxCorrectionM) a = std::min(a, kMaxCorrectionM / cv);
  return a * scale;
}

bool FinitePose(const Eigen::Isometry3d& X) {
  const Eigen::Matrix3d R = X.linear();
  return X.matrix().allFinite() && (R.transpose() * R - Eigen::Matrix3d::Identity()).norm() < 1e-6 &&
         R.determinant() > 0.0;
}

}  // namespace

void ValidatePickPlaceInputs(const DiffIkOptions& options, const PickPlaceSpec& spec, bool check_pick_pose) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError("DiffIkOptions", "", why);
  if ((check_pick_pose && !FinitePose(spec.X_WH_pick)) || !FinitePose(spec.X_WO_pick) || !FinitePose(spec.X_WO_place))
    throw twinpick::InputError("PickPlaceSpec", check_pick_pose ? "X_WH_pick/X_WO_pick/X_WO_place" : "X_WO_pick/X_WO_place",
                           "poses must be finite rigid transforms");
  if (!(std::isfinite(spec.approach_back_m) && spec.approach_back_m >= 0.0 && std::isfinite(spec.entry_up_m) &&
        spec.entry_up_m >= 0.0))
    throw twinpick::InputError("PickPlaceSpec", "approach_back_m/entry_up_m", "offsets must be finite and >= 0");
  if (!(spec.region_half_extent_m.allFinite() && spec.region_half_extent_m.minCoeff() >= 0.0))
    throw twinpick::InputError("PickPlaceSpec", "region_half_extent_m", "half extents must be finite and >= 0");
}

PickPlaceOffsets::PickPlaceOffsets(const PickPlaceSpec& spec) {
  X_approach.translation() = Eigen::Vector3d(0.0, 0.0, -spec.approach_back_m);
  X_entry_up.translation() = Eigen::Vector3d(0.0, 0.0, spec.entry_up_m);
}

Eigen::Isometry3d PickPlaceOffsets::OffsetPose(int k, const Eigen::Isometry3d& X_W_anchor) const {
  const Eigen::Isometry3d L = IsEntry(k) ? X_entry_up : Eigen::Isometry3d::Identity();
  return L * X_W_anchor * X_approach;
}

PickPlaceLinearisation Linearise(const kinematics::ArmKinematics& kin, const std::array<Vector7d, 6>& q_rad) {
  PickPlaceLinearisation lin;
  for (int k = 0; k < 6; ++k) {
    kin.ComputeFrames(q_rad[k], &lin.frames[k]);
    kin.TcpPoseAndJacobian(q_rad[k], &lin.X_WH[k], &lin.J_W[k]);
    lin.Jb[k] = BodyJacobian(lin.X_WH[k].linear(), lin.J_W[k]);
  }
  return lin;
}

qp::QpProblem EmptyPickPlaceQp() {
  qp::QpProblem p;
  ResetPickPlaceQp(&p);
  return p;
}

void ResetPickPlaceQp(qp::QpProblem* p) {
  constexpr int n = 6 * 7 + 6;
  p->H.setZero(n, n);
  p->g.setZero(n);
  p->hessian_blocks = {7, 7, 7, 7, 7, 7, 6};
  p->lb.setConstant(n, -qp::kInf);
  p->ub.setConstant(n, qp::kInf);
  p->A_eq.resize(0, n);
  p->b_eq.resize(0);
  p->C.resize(0, n);
  p->d.resize(0);
}

void AddPlaceCost(const PickPlaceSpec& spec, const Eigen::Isometry3d& X_WO_beta, const DiffIkOptions& options,
                  bool projection, qp::QpProblem* p) {
  const int b = kPickPlaceBeta;
  const Eigen::Matrix3d R_b = X_WO_beta.linear();
  Vector6d xi_o;
  xi_o.head<3>() = LogSO3(spec.X_WO_place.linear() * R_b.transpose());
  xi_o.tail<3>() = spec.X_WO_place.translation() - X_WO_beta.translation();
  Vector6d q_scale;
  q_scale << Eigen::Vector3d::Constant(options.orientation_weight), Eigen::Vector3d::Constant(options.position_weight);
  if (spec.place_mode == PlaceMode::kUprightAnyYaw) q_scale[2] = 0.0;
  if (spec.place_mode == PlaceMode::kRegion) {
    // Inside the region x, y are free within bounds; outside (only from the start) pull in.
    for (int i = 0; i < 2; ++i) {
      const double o = -xi_o[3 + i], h = spec.region_half_extent_m[i];
      if (std::abs(o) <= h) {
        q_scale[3 + i] = 0.0;
        p->lb[b + 3 + i] = -h - o;
        p->ub[b + 3 + i] = h - o;
      } else {
        xi_o[3 + i] = std::clamp(o, -h, h) - o;
      }
    }
  }
  if (projection) q_scale.setZero();
  AddLeastSquares(Eigen::MatrixXd::Identity(6, 6), options.task_gain * xi_o, q_scale, b, &p->H, &p->g);
  p->H.block<6, 6>(b, b).diagonal().array() += 2.0 * options.damping;
}

void SetCouplingRows(const PickPlaceSpec& spec, const PickPlaceOffsets& offsets, const PickPlaceLinearisation& lin,
                     const Eigen::Isometry3d& X_WO_beta, double scale, qp::QpProblem* p) {
  const int n = static_cast<int>(p->H.rows());
  p->A_eq.setZero(30, n);
  p->b_eq.setZero(30);
  // Approach/entry k of anchor a: X_k = L_k X_a R_k.
  const Matrix6d Ad_R_inv = Adjoint(offsets.X_approach.inverse());
  for (int i = 0; i < 4; ++i) {
    const int k = kOffsetConfigs[i], a = Anchor(k);
    const Vector6d c = LogSE3(offsets.OffsetPose(k, lin.X_WH[a]).inverse() * lin.X_WH[k]);
    p->A_eq.block<6, 7>(6 * i, 7 * k) = LeftJacobianInverseSE3(-c) * lin.Jb[k];
    p->A_eq.block<6, 7>(6 * i, 7 * a) = -LeftJacobianInverseSE3(c) * Ad_R_inv * lin.Jb[a];
    p->b_eq.segment<6>(6 * i) = -CorrectionAlpha(c, scale) * c;
  }
  // Hand-object: X_OH(pick) = X_OH(place), the place object pose moved by xi_beta.
  const Eigen::Matrix3d R_b = X_WO_beta.linear();
  const Eigen::Isometry3d X_OH_pick_now = spec.X_WO_pick.inverse() * lin.X_WH[0];
  const Eigen::Isometry3d X_OH_place_now = X_WO_beta.inverse() * lin.X_WH[3];
  Matrix6d M = Matrix6d::Zero();
  M.topLeftCorner<3, 3>() = R_b.transpose();
  M.bottomRightCorner<3, 3>() = R_b.transpose();
  const Vector6d c = LogSE3(X_OH_pick_now.inverse() * X_OH_place_now);
  const Matrix6d JlInv = LeftJacobianInverseSE3(c);
  p->A_eq.block<6, 7>(24, 21) = LeftJacobianInverseSE3(-c) * lin.Jb[3];
  p->A_eq.block<6, 7>(24, 0) = -JlInv * lin.Jb[0];
  p->A_eq.block<6, 6>(24, kPickPlaceBeta) = -JlInv * Adjoint(X_OH_pick_now.inverse()) * M;
  p->b_eq.segment<6>(24) = -CorrectionAlpha(c, scale) * c;
}

int SetCollisionRows(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                     const PickPlaceLinearisation& lin, const DiffIkOptions& options,
                     const std::array<double, 6>& threshold_m, qp::QpProblem* p, CollisionClearance* clearance,
                     StepCollisionRows* step_rows) {
  const int n = static_cast<int>(p->H.rows());
  StepCollisionRows local;
  StepCollisionRows& built = step_rows ? *step_rows : local;
  std::array<CollisionRows, 6>& rows = built.rows;
  int m = 0;
  for (int k = 0; k < 6; ++k) {
    if (!collision) continue;
    if (built.threshold_m[k] == threshold_m[k]) {
      // Built this step at this threshold: the same query would give the same rows.
    } else if (clearance == nullptr) {
      rows[k] = BuildCollisionRows(kin, *collision, lin.frames[k], options, threshold_m[k]);
    } else if (clearance->lower_bound_m[k] < threshold_m[k]) {
      // Look a little further, so that the next steps can skip while nothing is near.
      const double query_m = threshold_m[k] + CollisionClearance::kClearanceLookahead_m;
      rows[k] = BuildCollisionRows(kin, *collision, lin.frames[k], options, threshold_m[k], query_m);
      clearance->lower_bound_m[k] = std::min(rows[k].min_distance_m, query_m);
    } else {
      rows[k] = CollisionRows{};  // nothing within the threshold
    }
    built.threshold_m[k] = threshold_m[k];
    m += rows[k].rows();
  }
  p->C.setZero(m, n);
  p->d.setZero(m);
  int r = 0;
  for (int k = 0; k < 6; ++k) {
    p->C.block(r, 7 * k, rows[k].rows(), 7) = rows[k].G;
    p->d.segment(r, rows[k].rows()) = rows[k].h;
    r += rows[k].rows();
  }
  return m;
}

bool WidenCollisionThresholds(const kinematics::ArmKinematics& kin, const PickPlaceLinearisation& lin,
                              const DiffIkOptions& options, const Eigen::VectorXd& x, std::array<double, 6>* threshold_m,
                              std::array<double, 6>* moved_m) {
  bool widened = false;
  for (int k = 0; k < 6; ++k) {
    const double moved = MaxProxyDisplacementM(kin, lin.frames[k], x.segment<7>(7 * k));
    if (moved_m) (*moved_m)[k] = moved;
    const double needed = CoveringThresholdM(options, moved);
    if (needed > (*threshold_m)[k]) {
      (*threshold_m)[k] = needed;
      widened = true;
    }
  }
  return widened;
}

PickPlaceErrors CouplingAndPlaceErrors(const PickPlaceSpec& spec, const PickPlaceOffsets& offsets,
                                       const std::array<Eigen::Isometry3d, 6>& X_WH, const Eigen::Isometry3d& X_WO_beta) {
  PickPlaceErrors e;
  // Approach/entry against their offsets.
  for (int k : kOffsetConfigs) {
    const Eigen::Isometry3d X_ref = offsets.OffsetPose(k, X_WH[Anchor(k)]);
    e.position_m[k] = PositionErrorM(X_WH[k], X_ref);
    e.rotation_rad[k] = RotationErrorRad(X_WH[k], X_ref);
  }
  // Place: hand-object residual, and the object's error in the directions the mode fixes.
  const Eigen::Isometry3d A = spec.X_WO_pick.inverse() * X_WH[0];
  const Eigen::Isometry3d B = X_WO_beta.inverse() * X_WH[3];
  e.hand_object_mismatch = (A.matrix() - B.matrix()).norm();
  const Eigen::Isometry3d& Xb = X_WO_beta;
  const Eigen::Isometry3d& Xd = spec.X_WO_place;
  double obj_pos = PositionErrorM(Xb, Xd), obj_rot = RotationErrorRad(Xb, Xd);
  if (spec.place_mode == PlaceMode::kUprightAnyYaw) {
    const Eigen::Vector3d z = Xb.linear() * Xd.linear().transpose() * Eigen::Vector3d::UnitZ();
    obj_rot = std::acos(std::clamp(z.z(), -1.0, 1.0));
  } else if (spec.place_mode == PlaceMode::kRegion) {
    const Eigen::Vector3d o = Xb.translation() - Xd.translation();
    const double ex = std::max(0.0, std::abs(o.x()) - spec.region_half_extent_m.x());
    const double ey = std::max(0.0, std::abs(o.y()) - spec.region_half_extent_m.y());
    obj_pos = std::sqrt(ex * ex + ey * ey + o.z() * o.z());
  }
  e.position_m[3] = std::max(PositionErrorM(A, B), obj_pos);
  e.rotation_rad[3] = std::max(RotationErrorRad(A, B), obj_rot);
  for (int k = 0; k < 6; ++k) {
    e.max_position_m = std::max(e.max_position_m, e.position_m[k]);
    e.max_rotation_rad = std::max(e.max_rotation_rad, e.rotation_rad[k]);
  }
  return e;
}

void ApplyPlaceTwist(const Vector6d& xi_beta, Eigen::Isometry3d* X_WO_beta) {
  const Eigen::Matrix3d R_b = X_WO_beta->linear();
  X_WO_beta->linear() = ExpSO3(xi_beta.head<3>()) * R_b;
  X_WO_beta->translation() += xi_beta.tail<3>();
}

}  // namespace twinpick::planner::diffik
