// The coupled six-configuration pick-and-place QP (see pick_place.h for the row equations).
#include "planner/diffik/pick_place.h"

#include <algorithm>
#include <cmath>

#include "planner/diffik/limits.h"
#include "planner/diffik/tasks.h"
#include "twin/input_error.h"

namespace twinpick::planner::diffik {
namespace {

constexpr int kBeta = 42;                       // first column of xi_beta
constexpr std::array<int, 4> kOffsetConfigs = {1, 2, 4, 5};
constexpr double kMaxCorrectionM = 0.05;        // coupling correction per step, translation
constexpr double kMaxCorrectionRad = 0.25;      // and rotation

int Anchor(int k) { return k < 3 ? 0 : 3; }
bool IsEntry(int k) { return k == 2 || k == 5; }

// TCP pose and body Jacobian of every configuration at the current state.
struct Linearisation {
  std::array<Eigen::Isometry3d, 6> X_WH;
  std::array<Eigen::Matrix<double, 6, 7>, 6> Jb;
  std::array<kinematics::Jacobian6x7, 6> J_W;
  std::array<kinematics::ArmKinematics::Frames, 6> frames;
};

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

PickPlaceProblem::PickPlaceProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                   const PickPlaceSpec& spec, const Vector7d& q_seed_rad, const DiffIkOptions& options)
    : kin_(kin), collision_(collision), spec_(spec), options_(options), q_posture_rad_(q_seed_rad) {
  std::string why;
  if (!options.IsValid(&why)) throw twin::InputError("DiffIkOptions", "", why);
  if (!FinitePose(spec.X_WH_pick) || !FinitePose(spec.X_WO_pick) || !FinitePose(spec.X_WO_place))
    throw twin::InputError("PickPlaceSpec", "X_WH_pick/X_WO_pick/X_WO_place", "poses must be finite rigid transforms");
  if (!(std::isfinite(spec.approach_back_m) && spec.approach_back_m >= 0.0 && std::isfinite(spec.entry_up_m) &&
        spec.entry_up_m >= 0.0))
    throw twin::InputError("PickPlaceSpec", "approach_back_m/entry_up_m", "offsets must be finite and >= 0");
  if (!(spec.region_half_extent_m.allFinite() && spec.region_half_extent_m.minCoeff() >= 0.0))
    throw twin::InputError("PickPlaceSpec", "region_half_extent_m", "half extents must be finite and >= 0");
  if (!q_seed_rad.allFinite()) throw twin::InputError("SolvePickPlace", "q_seed_rad", "must be finite");
  q_rad_.fill(q_seed_rad);
  X_WO_beta_ = kin.TcpPose(q_seed_rad) * spec.X_WH_pick.inverse() * spec.X_WO_pick;
  X_approach_ = Eigen::Isometry3d::Identity();
  X_approach_.translation() = Eigen::Vector3d(0.0, 0.0, -spec.approach_back_m);
  X_entry_up_ = Eigen::Isometry3d::Identity();
  X_entry_up_.translation() = Eigen::Vector3d(0.0, 0.0, spec.entry_up_m);
}

Eigen::Isometry3d PickPlaceProblem::X_OH_pick() const { return spec_.X_WO_pick.inverse() * HandPose(0); }
Eigen::Isometry3d PickPlaceProblem::X_OH_place() const { return X_WO_beta_.inverse() * HandPose(3); }

Eigen::Isometry3d PickPlaceProblem::OffsetPose(int k) const {
  const Eigen::Isometry3d L = IsEntry(k) ? X_entry_up_ : Eigen::Isometry3d::Identity();
  return L * HandPose(Anchor(k)) * X_approach_;
}

PickPlaceErrors PickPlaceProblem::Errors() const {
  PickPlaceErrors e;
  // Pick TCP against the grasp pose; approach/entry against their offsets.
  const Eigen::Isometry3d X_pick = HandPose(0);
  e.position_m[0] = PositionErrorM(X_pick, spec_.X_WH_pick);
  e.rotation_rad[0] = RotationErrorRad(X_pick, spec_.X_WH_pick);
  for (int k : kOffsetConfigs) {
    const Eigen::Isometry3d X_k = HandPose(k), X_ref = OffsetPose(k);
    e.position_m[k] = PositionErrorM(X_k, X_ref);
    e.rotation_rad[k] = RotationErrorRad(X_k, X_ref);
  }
  // Place: hand-object residual, and the object's error in the directions the mode fixes.
  const Eigen::Isometry3d A = X_OH_pick(), B = X_OH_place();
  e.hand_object_mismatch = (A.matrix() - B.matrix()).norm();
  const Eigen::Isometry3d& Xb = X_WO_beta_;
  const Eigen::Isometry3d& Xd = spec_.X_WO_place;
  double obj_pos = PositionErrorM(Xb, Xd), obj_rot = RotationErrorRad(Xb, Xd);
  if (spec_.place_mode == PlaceMode::kUprightAnyYaw) {
    const Eigen::Vector3d z = Xb.linear() * Xd.linear().transpose() * Eigen::Vector3d::UnitZ();
    obj_rot = std::acos(std::clamp(z.z(), -1.0, 1.0));
  } else if (spec_.place_mode == PlaceMode::kRegion) {
    const Eigen::Vector3d o = Xb.translation() - Xd.translation();
    const double ex = std::max(0.0, std::abs(o.x()) - spec_.region_half_extent_m.x());
    const double ey = std::max(0.0, std::abs(o.y()) - spec_.region_half_extent_m.y());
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

qp::QpStatus PickPlaceProblem::Step() {
  // The main step, then a projection that removes the couplings' second-order residual (the
  // configurations' curvature over the step) so they hold to ~1e-10 at every iteration.
  const qp::QpStatus status = Solve(false);
  if (status != qp::QpStatus::kOptimal) return status;
  Solve(true);  // a failed projection leaves the state as the main step put it
  return status;
}

qp::QpStatus PickPlaceProblem::Solve(bool projection) {
  constexpr int n = kNumVariables;
  Linearisation lin;
  for (int k = 0; k < 6; ++k) {
    kin_.ComputeFrames(q_rad_[k], &lin.frames[k]);
    kin_.TcpPoseAndJacobian(q_rad_[k], &lin.X_WH[k], &lin.J_W[k]);
    lin.Jb[k] = BodyJacobian(lin.X_WH[k].linear(), lin.J_W[k]);
  }
  qp::QpProblem p;
  p.H = Eigen::MatrixXd::Zero(n, n);
  p.g = Eigen::VectorXd::Zero(n);
  p.hessian_blocks = {7, 7, 7, 7, 7, 7, 6};
  p.lb = Eigen::VectorXd::Constant(n, -qp::kInf);
  p.ub = Eigen::VectorXd::Constant(n, qp::kInf);

  // Pick frame task; posture and damping on every configuration; joint and step bounds.
  FrameTask pick_task;
  pick_task.X_W_target = spec_.X_WH_pick;
  const FrameTaskTerms t = FrameTaskErrorAndJacobian(lin.X_WH[0], lin.J_W[0], spec_.X_WH_pick);
  if (!projection)
    AddLeastSquares(t.jacobian, options_.task_gain * t.error, FrameTaskScales(pick_task, options_), 0, &p.H, &p.g);
  for (int k = 0; k < 6; ++k) {
    AddPostureAndDamping(q_rad_[k], projection ? q_rad_[k] : q_posture_rad_, options_, 7 * k, &p.H, &p.g);
    Vector7d lb, ub;
    JointStepBounds(kin_, q_rad_[k], options_.max_joint_step_rad, &lb, &ub);
    p.lb.segment<7>(7 * k) = lb;
    p.ub.segment<7>(7 * k) = ub;
  }

  // Place cost (xi_o - xi_beta)^T Q (xi_o - xi_beta), mixed frame (world axes at the object).
  const Eigen::Matrix3d R_b = X_WO_beta_.linear();
  Vector6d xi_o;
  xi_o.head<3>() = LogSO3(spec_.X_WO_place.linear() * R_b.transpose());
  xi_o.tail<3>() = spec_.X_WO_place.translation() - X_WO_beta_.translation();
  Vector6d q_scale;
  q_scale << Eigen::Vector3d::Constant(options_.orientation_weight), Eigen::Vector3d::Constant(options_.position_weight);
  if (spec_.place_mode == PlaceMode::kUprightAnyYaw) q_scale[2] = 0.0;
  if (spec_.place_mode == PlaceMode::kRegion) {
    // Inside the region x, y are free within bounds; outside (only from the start) pull in.
    for (int i = 0; i < 2; ++i) {
      const double o = -xi_o[3 + i], h = spec_.region_half_extent_m[i];
      if (std::abs(o) <= h) {
        q_scale[3 + i] = 0.0;
        p.lb[kBeta + 3 + i] = -h - o;
        p.ub[kBeta + 3 + i] = h - o;
      } else {
        xi_o[3 + i] = std::clamp(o, -h, h) - o;
      }
    }
  }
  if (projection) q_scale.setZero();
  AddLeastSquares(Eigen::MatrixXd::Identity(6, 6), options_.task_gain * xi_o, q_scale, kBeta, &p.H, &p.g);
  p.H.block<6, 6>(kBeta, kBeta).diagonal().array() += 2.0 * options_.damping;

  // Coupling rows at a correction scale: approach/entry offsets (24) and hand-object (6).
  const Eigen::Isometry3d X_OH_pick_now = spec_.X_WO_pick.inverse() * lin.X_WH[0];
  const Eigen::Isometry3d X_OH_place_now = X_WO_beta_.inverse() * lin.X_WH[3];
  Eigen::Matrix<double, 6, 6> M = Eigen::Matrix<double, 6, 6>::Zero();
  M.topLeftCorner<3, 3>() = R_b.transpose();
  M.bottomRightCorner<3, 3>() = R_b.transpose();
  const Matrix6d Ad_R_inv = Adjoint(X_approach_.inverse());
  auto build_equalities = [&](double scale) {
    p.A_eq = Eigen::MatrixXd::Zero(30, n);
    p.b_eq = Eigen::VectorXd::Zero(30);
    for (int i = 0; i < 4; ++i) {
      const int k = kOffsetConfigs[i], a = Anchor(k);
      const Eigen::Isometry3d L = IsEntry(k) ? X_entry_up_ : Eigen::Isometry3d::Identity();
      const Vector6d c = LogSE3((L * lin.X_WH[a] * X_approach_).inverse() * lin.X_WH[k]);
      p.A_eq.block<6, 7>(6 * i, 7 * k) = LeftJacobianInverseSE3(-c) * lin.Jb[k];
      p.A_eq.block<6, 7>(6 * i, 7 * a) = -LeftJacobianInverseSE3(c) * Ad_R_inv * lin.Jb[a];
      p.b_eq.segment<6>(6 * i) = -CorrectionAlpha(c, scale) * c;
    }
    const Vector6d c = LogSE3(X_OH_pick_now.inverse() * X_OH_place_now);
    const Matrix6d JlInv = LeftJacobianInverseSE3(c);
    p.A_eq.block<6, 7>(24, 21) = LeftJacobianInverseSE3(-c) * lin.Jb[3];
    p.A_eq.block<6, 7>(24, 0) = -JlInv * lin.Jb[0];
    p.A_eq.block<6, 6>(24, kBeta) = -JlInv * Adjoint(X_OH_pick_now.inverse()) * M;
    p.b_eq.segment<6>(24) = -CorrectionAlpha(c, scale) * c;
  };

  // Collision rows of every configuration, each query wide enough for that configuration's step.
  std::array<double, 6> threshold_m;
  threshold_m.fill(options_.collision_activation_m);
  std::array<CollisionRows, 6> rows;
  auto build_collision = [&]() {
    int m = 0;
    for (int k = 0; k < 6; ++k) {
      if (collision_) rows[k] = BuildCollisionRows(kin_, *collision_, lin.frames[k], options_, threshold_m[k]);
      m += rows[k].rows();
    }
    p.C = Eigen::MatrixXd::Zero(m, n);
    p.d = Eigen::VectorXd::Zero(m);
    int r = 0;
    for (int k = 0; k < 6; ++k) {
      p.C.block(r, 7 * k, rows[k].rows(), 7) = rows[k].G;
      p.d.segment(r, rows[k].rows()) = rows[k].h;
      r += rows[k].rows();
    }
    collision_rows_ = m;
  };
  build_collision();

  // Solve; if the corrections cannot be met this step, retry with smaller ones.
  qp::QpResult s;
  for (int pass = 0; pass < 4; ++pass) {
    const std::array<double, 3> scales = {1.0, 0.25, 0.0};
    for (int i = 0; i < (projection ? 1 : 3); ++i) {
      build_equalities(scales[i]);
      s = solver_.Solve(p);
      if (s.status == qp::QpStatus::kOptimal) break;
      if (i == 0 && !projection) ++coupling_retries_;
    }
    if (s.status != qp::QpStatus::kOptimal) return s.status;
    if (!collision_) break;
    bool widened = false;
    for (int k = 0; k < 6; ++k) {
      const double needed =
          CoveringThresholdM(options_, MaxProxyDisplacementM(kin_, lin.frames[k], s.x.segment<7>(7 * k)));
      if (needed > threshold_m[k]) {
        threshold_m[k] = needed;
        widened = true;
      }
    }
    if (!widened) break;
    build_collision();
  }

  // Apply: joint steps, and the object's place pose moved by xi_beta (mixed frame).
  for (int k = 0; k < 6; ++k) q_rad_[k] += s.x.segment<7>(7 * k);
  const Vector6d xi = s.x.segment<6>(kBeta);
  X_WO_beta_.linear() = ExpSO3(xi.head<3>()) * R_b;
  X_WO_beta_.translation() += xi.tail<3>();
  return s.status;
}

PickPlaceConfigurations SolvePickPlace(const kinematics::ArmKinematics& kin,
                                       const kinematics::CollisionModel* collision,
                                       const PickPlaceSpec& spec, const Vector7d& q_seed_rad,
                                       const DiffIkOptions& options, int max_iterations) {
  constexpr double kPositionTolM = 1e-4, kRotationTolRad = 1e-3;
  if (max_iterations < 1) throw twin::InputError("SolvePickPlace", "max_iterations", "must be >= 1");
  PickPlaceProblem problem(kin, collision, spec, q_seed_rad, options);
  PickPlaceConfigurations out;
  // Step until all six configurations are within tolerance.
  // A run whose worst error has not dropped by 1 % within kStallWindow iterations is blocked
  // (a joint or collision limit holds it): stop early instead of spending max_iterations.
  constexpr int kStallWindow = 30;
  PickPlaceErrors e = problem.Errors();
  const auto merit = [](const PickPlaceErrors& x) { return x.max_position_m + 0.1 * x.max_rotation_rad; };
  double best = merit(e);
  int best_iteration = 0;
  for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
    if (e.max_position_m <= kPositionTolM && e.max_rotation_rad <= kRotationTolRad) break;
    const qp::QpStatus status = problem.Step();
    if (status != qp::QpStatus::kOptimal) {
      out.message = std::string("QP ") + qp::ToString(status) + " at iteration " + std::to_string(out.iterations);
      break;
    }
    e = problem.Errors();
    if (merit(e) < 0.99 * best) {
      best = merit(e);
      best_iteration = out.iterations;
    } else if (out.iterations - best_iteration >= kStallWindow) {
      out.message = "stalled at iteration " + std::to_string(out.iterations + 1) + " (position error " +
                    std::to_string(e.max_position_m * 1000.0) + " mm): a joint or collision limit blocks it";
      ++out.iterations;
      break;
    }
  }
  out.ok = e.max_position_m <= kPositionTolM && e.max_rotation_rad <= kRotationTolRad;
  if (out.ok) out.message = "converged";
  else if (out.message.empty()) out.message = "not converged after " + std::to_string(max_iterations) + " iterations";
  out.q_rad = problem.q_rad();
  out.X_WH_place = problem.HandPose(3);
  out.X_WO_place = problem.X_WO_beta();
  out.max_position_error_m = e.max_position_m;
  out.max_rotation_error_rad = e.max_rotation_rad;
  out.hand_object_mismatch = e.hand_object_mismatch;
  return out;
}

}  // namespace twinpick::planner::diffik
