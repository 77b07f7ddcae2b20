// The twist-driven coupled pick-and-place QP (row equations: planner/diffik/pick_place.h).
#include "planner/pickplace/denoising_step.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "planner/diffik/limits.h"
#include "planner/diffik/pick_place_terms.h"
#include "planner/diffik/tasks.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

constexpr int kMaxWidenPasses = 3;              // collision query widenings per step

}  // namespace

DenoisingProblem::DenoisingProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                   const diffik::PickPlaceSpec& spec, const Vector7d& q_pick_rad,
                                   const Vector7d& q_place_rad, const diffik::DiffIkOptions& options)
    : kin_(kin), collision_(collision), spec_(spec), options_(options), offsets_(spec) {
  diffik::ValidatePickPlaceInputs(options, spec, false);
  if (!q_pick_rad.allFinite() || !q_place_rad.allFinite())
    throw twinpick::InputError("DenoisingProblem", "q_pick_rad/q_place_rad", "must be finite");
  for (int k = 0; k < 6; ++k) q_rad_[k] = k < 3 ? q_pick_rad : q_place_rad;
  q_posture_rad_ = q_rad_;
  const Eigen::Isometry3d X_OH = spec.X_WO_pick.inverse() * kin.TcpPose(q_pick_rad);
  X_WO_beta_ = kin.TcpPose(q_place_rad) * X_OH.inverse();
}

diffik::PickPlaceErrors DenoisingProblem::Errors() const {
  std::array<Eigen::Isometry3d, 6> X_WH;
  for (int k = 0; k < 6; ++k) X_WH[k] = HandPose(k);
  return diffik::CouplingAndPlaceErrors(spec_, offsets_, X_WH, X_WO_beta_);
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

qp::QpStatus DenoisingProblem::StepTwist(const Vector6d& V_W, double joint_step_scale) {
  if (!(joint_step_scale > 0.0) || !std::isfinite(joint_step_scale))
    throw twinpick::InputError("DenoisingProblem::StepTwist", "joint_step_scale", "must be finite and > 0");
  ++steps_;
  const qp::QpStatus s = Solve(Mode::kTwist, V_W, Eigen::Isometry3d::Identity(), joint_step_scale);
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
  // A candidate held by a limit or an obstacle stops instead of spending max_iterations (the tail).
  diffik::StallMonitor progress(kPolishStallWindow, e.max_position_m, e.max_rotation_rad);
  for (int i = 0; i < max_iterations; ++i) {
    if (e.max_position_m <= kPositionTolM && e.max_rotation_rad <= kRotationTolRad) break;
    if (StepHold(X_hold) != qp::QpStatus::kOptimal) break;
    e = Errors();
    if (progress.Stalled(i, e.max_position_m, e.max_rotation_rad)) break;
  }
  return e;
}

qp::QpStatus DenoisingProblem::Solve(Mode mode, const Vector6d& V_W, const Eigen::Isometry3d& X_hold,
                                     double joint_step_scale) {
  const bool projection = mode == Mode::kProjection;
  const diffik::PickPlaceLinearisation lin = diffik::Linearise(kin_, q_rad_);
  qp::QpProblem& p = qp_;
  diffik::ResetPickPlaceQp(&p);

  // Pick: follow the twist (world Jacobian, [w; v]) or hold a pose (frame task).
  const Vector6d scales = diffik::FrameTaskScales(diffik::FrameTask{}, options_);
  if (mode == Mode::kTwist) {
    diffik::AddLeastSquares(lin.J_W[0], V_W * options_.dt_s, scales, 0, &p.H, &p.g);
  } else if (mode == Mode::kHold) {
    const diffik::FrameTaskTerms t = diffik::FrameTaskErrorAndJacobian(lin.X_WH[0], lin.J_W[0], X_hold);
    diffik::AddLeastSquares(t.jacobian, options_.task_gain * t.error, scales, 0, &p.H, &p.g);
  }
  // Posture and damping on every configuration; joint and step bounds; the place cost.
  for (int k = 0; k < 6; ++k) {
    diffik::AddPostureAndDamping(q_rad_[k], projection ? q_rad_[k] : q_posture_rad_[k], options_, 7 * k, &p.H, &p.g);
    Vector7d lb, ub;
    diffik::JointStepBounds(kin_, q_rad_[k], joint_step_scale * options_.max_joint_step_rad, &lb, &ub);
    p.lb.segment<7>(7 * k) = lb;
    p.ub.segment<7>(7 * k) = ub;
  }
  diffik::AddPlaceCost(spec_, X_WO_beta_, options_, projection, &p);

  // Collision rows of every configuration, each query wide enough for its step.
  std::array<double, 6> threshold_m;
  for (int k = 0; k < 6; ++k) threshold_m[k] = std::max(options_.collision_activation_m, last_threshold_m_[k]);
  step_rows_.Reset();
  diffik::SetCollisionRows(kin_, collision_, lin, options_, threshold_m, &p, &clearance_, &step_rows_);

  // Solve; when the corrections cannot be met this step, retry with smaller ones. H and A_eq stay
  // the same within the step (only b_eq and the collision rows change), so every solve after the
  // first starts from the equalities' factorisation.
  qp::QpResult s;
  bool factorised = false;
  std::array<double, 6> moved_m{};  // the last solve's proxy displacements (measured when widening)
  for (int pass = 0; pass < kMaxWidenPasses; ++pass) {
    const std::array<double, 3> correction = {1.0, 0.25, 0.0};
    for (int i = 0; i < (projection ? 1 : 3); ++i) {
      diffik::SetCouplingRows(spec_, offsets_, lin, X_WO_beta_, correction[i], &p);
      s = factorised ? solver_.Resolve(p) : solver_.Solve(p);
      factorised = true;
      ++solves_;
      if (s.status == qp::QpStatus::kOptimal) break;
    }
    if (s.status != qp::QpStatus::kOptimal) return s.status;
    if (!collision_ || !diffik::WidenCollisionThresholds(kin_, lin, options_, s.x, &threshold_m, &moved_m)) break;
    diffik::SetCollisionRows(kin_, collision_, lin, options_, threshold_m, &p, &clearance_, &step_rows_);
  }

  // Apply: joint steps, and the object's place pose moved by xi_beta (mixed frame); remember the
  // query distance this step's motion would have needed, with 20 % headroom, and lower the
  // clearance bound by the motion (25 % headroom over the first-order displacement).
  for (int k = 0; k < 6; ++k) {
    if (collision_) {
      if (!projection) last_threshold_m_[k] = diffik::CoveringThresholdM(options_, 1.2 * moved_m[k]);
      clearance_.Moved(k, 1.25 * moved_m[k]);
    }
    q_rad_[k] += s.x.segment<7>(7 * k);
  }
  diffik::ApplyPlaceTwist(s.x.segment<6>(diffik::kPickPlaceBeta), &X_WO_beta_);
  return s.status;
}

}  // namespace twinpick::planner::pickplace
