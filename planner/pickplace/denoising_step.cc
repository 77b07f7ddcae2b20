// The twist-driven coupled pick-and-place QP (row equations: planner/diffik/pick_place.h).
#include "planner/pickplace/denoising_step.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "planner/diffik/limits.h"
#include "planner/diffik/tasks.h"
#include "twin/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

using diffik::Matrix6d;

constexpr int kBeta = 42;                       // first column of xi_beta
constexpr std::array<int, 4> kOffsetConfigs = {1, 2, 4, 5};
constexpr double kMaxCorrectionM = 0.05;        // coupling correction per step (as diffik)
constexpr double kMaxCorrectionRad = 0.25;
constexpr int kMaxWidenPasses = 3;              // collision query widenings per step

int Anchor(int k) { return k < 3 ? 0 : 3; }
bool IsEntry(int k) { return k == 2 || k == 5; }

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

DenoisingProblem::DenoisingProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                   const diffik::PickPlaceSpec& spec, const Vector7d& q_pick_rad,
                                   const Vector7d& q_place_rad, const diffik::DiffIkOptions& options)
    : kin_(kin), collision_(collision), spec_(spec), options_(options) {
  std::string why;
  if (!options.IsValid(&why)) throw twin::InputError("DiffIkOptions", "", why);
  if (!FinitePose(spec.X_WO_pick) || !FinitePose(spec.X_WO_place))
    throw twin::InputError("PickPlaceSpec", "X_WO_pick/X_WO_place", "poses must be finite rigid transforms");
  if (!(std::isfinite(spec.approach_back_m) && spec.approach_back_m >= 0.0 && std::isfinite(spec.entry_up_m) &&
        spec.entry_up_m >= 0.0))
    throw twin::InputError("PickPlaceSpec", "approach_back_m/entry_up_m", "offsets must be finite and >= 0");
  if (!(spec.region_half_extent_m.allFinite() && spec.region_half_extent_m.minCoeff() >= 0.0))
    throw twin::InputError("PickPlaceSpec", "region_half_extent_m", "half extents must be finite and >= 0");
  if (!q_pick_rad.allFinite() || !q_place_rad.allFinite())
    throw twin::InputError("DenoisingProblem", "q_pick_rad/q_place_rad", "must be finite");
  for (int k = 0; k < 6; ++k) q_rad_[k] = k < 3 ? q_pick_rad : q_place_rad;
  q_posture_rad_ = q_rad_;
  const Eigen::Isometry3d X_OH = spec.X_WO_pick.inverse() * kin.TcpPose(q_pick_rad);
  X_WO_beta_ = kin.TcpPose(q_place_rad) * X_OH.inverse();
  X_approach_ = Eigen::Isometry3d::Identity();
  X_approach_.translation() = Eigen::Vector3d(0.0, 0.0, -spec.approach_back_m);
  X_entry_up_ = Eigen::Isometry3d::Identity();
  X_entry_up_.translation() = Eigen::Vector3d(0.0, 0.0, spec.entry_up_m);
}

diffik::PickPlaceErrors DenoisingProblem::Errors() const {
  diffik::PickPlaceErrors e;
  const auto offset_pose = [&](int k) {
    const Eigen::Isometry3d L = IsEntry(k) ? X_entry_up_ : Eigen::Isometry3d::Identity();
    return Eigen::Isometry3d(L * HandPose(Anchor(k)) * X_approach_);
  };
  for (int k : kOffsetConfigs) {
    const Eigen::Isometry3d X_k = HandPose(k), X_ref = offset_pose(k);
    e.position_m[k] = diffik::PositionErrorM(X_k, X_ref);
    e.rotation_rad[k] = diffik::RotationErrorRad(X_k, X_ref);
  }
  // Place: hand-object residual and the object's error in the directions the mode fixes.
  const Eigen::Isometry3d A = spec_.X_WO_pick.inverse() * HandPose(0);
  const Eigen::Isometry3d B = X_WO_beta_.inverse() * HandPose(3);
  e.hand_object_mismatch = (A.matrix() - B.matrix()).norm();
  const Eigen::Isometry3d& Xb = X_WO_beta_;
  const Eigen::Isometry3d& Xd = spec_.X_WO_place;
  double obj_pos = diffik::PositionErrorM(Xb, Xd), obj_rot = diffik::RotationErrorRad(Xb, Xd);
  if (spec_.place_mode == diffik::PlaceMode::kUprightAnyYaw) {
    const Eigen::Vector3d z = Xb.linear() * Xd.linear().transpose() * Eigen::Vector3d::UnitZ();
    obj_rot = std::acos(std::clamp(z.z(), -1.0, 1.0));
  } else if (spec_.place_mode == diffik::PlaceMode::kRegion) {
    const Eigen::Vector3d o = Xb.translation() - Xd.translation();
    const double ex = std::max(0.0, std::abs(o.x()) - spec_.region_half_extent_m.x());
    const double ey = std::max(0.0, std::abs(o.y()) - spec_.region_half_extent_m.y());
    obj_pos = std::sqrt(ex * ex + ey * ey + o.z() * o.z());
  }
  e.position_m[3] = std::max(diffik::PositionErrorM(A, B), obj_pos);
  e.rotation_rad[3] = std::max(diffik::RotationErrorRad(A, B), obj_rot);
  for (int k = 0; k < 6; ++k) {
    e.max_position_m = std::max(e.max_position_m, e.position_m[k]);
    e.max_rotation_rad = std::max(e.max_rotation_rad, e.rotation_rad[k]);
  }
  return e;
}

diffik::PickPlaceConfigurations DenoisingProblem::Configurations() const {
  diffik::PickPlaceConfigurations out;
  const diffik::PickPlaceErrors e = Errors();
  out.ok = e.max_position_m <= kPositionTolM && e.max_rotation_rad <= kRotationTolRad;
  out.message = out.ok ? "converged" : "couplings not converged (" + std::to_string(e.max_position_m * 1000.0) +
                                           " mm, " + std::to_string(e.max_rotation_rad) + " rad)";
  out.q_rad = q_rad_;
  out.X_WH_place = HandPose(3);
  out.X_WO_place = X_WO_beta_;
  out.iterations = steps_;
  out.max_position_error_m = e.max_position_m;
  out.max_rotation_error_rad = e.max_rotation_rad;
  out.hand_object_mismatch = e.hand_object_mismatch;
  return out;
}

qp::QpStatus DenoisingProblem::StepTwist(const Vector6d& V_W) {
  ++steps_;
  const qp::QpStatus s = Solve(Mode::kTwist, V_W, Eigen::Isometry3d::Identity());
  if (s != qp::QpStatus::kOptimal) ++failed_steps_;
  return s;
}

qp::QpStatus DenoisingProblem::StepHold(const Eigen::Isometry3d& X_hold) {
  ++steps_;
  const qp::QpStatus s = Solve(Mode::kHold, Vector6d::Zero(), X_hold);
  if (s != qp::QpStatus::kOptimal) {
    ++failed_steps_;
    return s;
  }
  Solve(Mode::kProjection, Vector6d::Zero(), X_hold);  // a failed projection keeps the step's state
  return s;
}

diffik::PickPlaceErrors DenoisingProblem::Polish(int max_iterations) {
  const Eigen::Isometry3d X_hold = HandPose(0);
  diffik::PickPlaceErrors e = Errors();
  for (int i = 0; i < max_iterations; ++i) {
    if (e.max_position_m <= kPositionTolM && e.max_rotation_rad <= kRotationTolRad) break;
    if (StepHold(X_hold) != qp::QpStatus::kOptimal) break;
    e = Errors();
  }
  return e;
}

qp::QpStatus DenoisingProblem::Solve(Mode mode, const Vector6d& V_W, const Eigen::Isometry3d& X_hold) {
  constexpr int n = kNumVariables;
  const bool projection = mode == Mode::kProjection;
  std::array<Eigen::Isometry3d, 6> X_WH;
  std::array<Eigen::Matrix<double, 6, 7>, 6> Jb;
  std::array<kinematics::Jacobian6x7, 6> J_W;
  std::array<kinematics::ArmKinematics::Frames, 6> frames;
  for (int k = 0; k < 6; ++k) {
    kin_.ComputeFrames(q_rad_[k], &frames[k]);
    kin_.TcpPoseAndJacobian(q_rad_[k], &X_WH[k], &J_W[k]);
    Jb[k] = diffik::BodyJacobian(X_WH[k].linear(), J_W[k]);
  }
  qp::QpProblem p;
  p.H = Eigen::MatrixXd::Zero(n, n);
  p.g = Eigen::VectorXd::Zero(n);
  p.hessian_blocks = {7, 7, 7, 7, 7, 7, 6};
  p.lb = Eigen::VectorXd::Constant(n, -qp::kInf);
  p.ub = Eigen::VectorXd::Constant(n, qp::kInf);

  // Pick: follow the twist (world Jacobian, [w; v]) or hold a pose (frame task).
  const Vector6d scales = diffik::FrameTaskScales(diffik::FrameTask{}, options_);
  if (mode == Mode::kTwist) {
    diffik::AddLeastSquares(J_W[0], V_W * options_.dt_s, scales, 0, &p.H, &p.g);
  } else if (mode == Mode::kHold) {
    const diffik::FrameTaskTerms t = diffik::FrameTaskErrorAndJacobian(X_WH[0], J_W[0], X_hold);
    diffik::AddLeastSquares(t.jacobian, options_.task_gain * t.error, scales, 0, &p.H, &p.g);
  }
  // Posture and damping on every configuration; joint and step bounds.
  for (int k = 0; k < 6; ++k) {
    diffik::AddPostureAndDamping(q_rad_[k], projection ? q_rad_[k] : q_posture_rad_[k], options_, 7 * k, &p.H, &p.g);
    Vector7d lb, ub;
    diffik::JointStepBounds(kin_, q_rad_[k], options_.max_joint_step_rad, &lb, &ub);
    p.lb.segment<7>(7 * k) = lb;
    p.ub.segment<7>(7 * k) = ub;
  }

  // Place cost (xi_o - xi_beta)^T Q (xi_o - xi_beta), mixed frame (world axes at the object).
  const Eigen::Matrix3d R_b = X_WO_beta_.linear();
  Vector6d xi_o;
  xi_o.head<3>() = diffik::LogSO3(spec_.X_WO_place.linear() * R_b.transpose());
  xi_o.tail<3>() = spec_.X_WO_place.translation() - X_WO_beta_.translation();
  Vector6d q_scale;
  q_scale << Eigen::Vector3d::Constant(options_.orientation_weight), Eigen::Vector3d::Constant(options_.position_weight);
  if (spec_.place_mode == diffik::PlaceMode::kUprightAnyYaw) q_scale[2] = 0.0;
  if (spec_.place_mode == diffik::PlaceMode::kRegion) {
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
  diffik::AddLeastSquares(Eigen::MatrixXd::Identity(6, 6), options_.task_gain * xi_o, q_scale, kBeta, &p.H, &p.g);
  p.H.block<6, 6>(kBeta, kBeta).diagonal().array() += 2.0 * options_.damping;

  // Coupling rows: approach/entry offsets (24) and hand-object (6).
  const Eigen::Isometry3d X_OH_pick_now = spec_.X_WO_pick.inverse() * X_WH[0];
  const Eigen::Isometry3d X_OH_place_now = X_WO_beta_.inverse() * X_WH[3];
  Matrix6d M = Matrix6d::Zero();
  M.topLeftCorner<3, 3>() = R_b.transpose();
  M.bottomRightCorner<3, 3>() = R_b.transpose();
  const Matrix6d Ad_R_inv = diffik::Adjoint(X_approach_.inverse());
  auto build_equalities = [&](double scale) {
    p.A_eq = Eigen::MatrixXd::Zero(30, n);
    p.b_eq = Eigen::VectorXd::Zero(30);
    for (int i = 0; i < 4; ++i) {
      const int k = kOffsetConfigs[i], a = Anchor(k);
      const Eigen::Isometry3d L = IsEntry(k) ? X_entry_up_ : Eigen::Isometry3d::Identity();
      const Vector6d c = diffik::LogSE3((L * X_WH[a] * X_approach_).inverse() * X_WH[k]);
      p.A_eq.block<6, 7>(6 * i, 7 * k) = diffik::LeftJacobianInverseSE3(-c) * Jb[k];
      p.A_eq.block<6, 7>(6 * i, 7 * a) = -diffik::LeftJacobianInverseSE3(c) * Ad_R_inv * Jb[a];
      p.b_eq.segment<6>(6 * i) = -CorrectionAlpha(c, scale) * c;
    }
    const Vector6d c = diffik::LogSE3(X_OH_pick_now.inverse() * X_OH_place_now);
    const Matrix6d JlInv = diffik::LeftJacobianInverseSE3(c);
    p.A_eq.block<6, 7>(24, 21) = diffik::LeftJacobianInverseSE3(-c) * Jb[3];
    p.A_eq.block<6, 7>(24, 0) = -JlInv * Jb[0];
    p.A_eq.block<6, 6>(24, kBeta) = -JlInv * diffik::Adjoint(X_OH_pick_now.inverse()) * M;
    p.b_eq.segment<6>(24) = -CorrectionAlpha(c, scale) * c;
  };

  // Collision rows of every configuration, each query wide enough for its step.
  std::array<double, 6> threshold_m;
  for (int k = 0; k < 6; ++k) threshold_m[k] = std::max(options_.collision_activation_m, last_threshold_m_[k]);
  std::array<diffik::CollisionRows, 6> rows;
  auto build_collision = [&]() {
    int m = 0;
    for (int k = 0; k < 6; ++k) {
      if (collision_) rows[k] = diffik::BuildCollisionRows(kin_, *collision_, frames[k], options_, threshold_m[k]);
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
  };
  build_collision();

  // Solve; when the corrections cannot be met this step, retry with smaller ones.
  qp::QpResult s;
  for (int pass = 0; pass < kMaxWidenPasses; ++pass) {
    const std::array<double, 3> correction = {1.0, 0.25, 0.0};
    for (int i = 0; i < (projection ? 1 : 3); ++i) {
      build_equalities(correction[i]);
      s = solver_.Solve(p);
      ++solves_;
      if (s.status == qp::QpStatus::kOptimal) break;
    }
    if (s.status != qp::QpStatus::kOptimal) return s.status;
    if (!collision_) break;
    bool widened = false;
    for (int k = 0; k < 6; ++k) {
      const double needed = diffik::CoveringThresholdM(
          options_, diffik::MaxProxyDisplacementM(kin_, frames[k], s.x.segment<7>(7 * k)));
      if (needed > threshold_m[k]) {
        threshold_m[k] = needed;
        widened = true;
      }
    }
    if (!widened) break;
    build_collision();
  }

  // Apply: joint steps, and the object's place pose moved by xi_beta (mixed frame); remember the
  // query distance this step's motion would have needed, with 20 % headroom.
  for (int k = 0; k < 6; ++k) {
    if (collision_ && !projection)
      last_threshold_m_[k] = diffik::CoveringThresholdM(
          options_, 1.2 * diffik::MaxProxyDisplacementM(kin_, frames[k], s.x.segment<7>(7 * k)));
    q_rad_[k] += s.x.segment<7>(7 * k);
  }
  const Vector6d xi = s.x.segment<6>(kBeta);
  X_WO_beta_.linear() = diffik::ExpSO3(xi.head<3>()) * R_b;
  X_WO_beta_.translation() += xi.tail<3>();
  return s.status;
}

}  // namespace twinpick::planner::pickplace
