// Single-configuration differential IK: options check, one QP step, the iterated pose IK.
#include "planner/diffik/diffik.h"

#include <cmath>

#include "planner/diffik/limits.h"
#include "planner/diffik/stall_monitor.h"
#include "planner/diffik/tasks.h"
#include "common/input_error.h"

namespace twinpick::planner::diffik {
namespace {

bool Fail(std::string* why, const std::string& text) {
  if (why) *why = text;
  return false;
}

bool Positive(double v) { return std::isfinite(v) && v > 0.0; }
bool NonNegative(double v) { return std::isfinite(v) && v >= 0.0; }

// The QP of one step before the collision rows: objective, joint/velocity bounds.
void BuildStepObjective(const Eigen::Isometry3d& X_WT, const kinematics::Jacobian6x7& J_W, const Vector7d& q_rad,
                        const FrameTask& task, const Vector7d& q_posture_rad, const DiffIkOptions& options,
                        qp::QpProblem* p) {
  p->H = Eigen::MatrixXd::Zero(7, 7);
  p->g = Eigen::VectorXd::Zero(7);
  const FrameTaskTerms t = FrameTaskErrorAndJacobian(X_WT, J_W, task.X_W_target);
  AddLeastSquares(t.jacobian, options.task_gain * t.error, FrameTaskScales(task, options), 0, &p->H, &p->g);
  AddPostureAndDamping(q_rad, q_posture_rad, options, 0, &p->H, &p->g);
  p->A_eq.resize(0, 7);
  p->b_eq.resize(0);
  p->C.resize(0, 7);
  p->d.resize(0);
}

}  // namespace

bool DiffIkOptions::IsValid(std::string* why) const {
  if (!Positive(dt_s)) return Fail(why, "dt_s must be > 0");
  if (!(std::isfinite(task_gain) && task_gain > 0.0 && task_gain <= 1.0)) return Fail(why, "task_gain must be in (0, 1]");
  if (!NonNegative(position_weight) || !NonNegative(orientation_weight)) return Fail(why, "task weights must be >= 0");
  if (!NonNegative(posture_weight)) return Fail(why, "posture_weight must be >= 0");
  if (!Positive(damping)) return Fail(why, "damping must be > 0 (it keeps the QP strictly convex)");
  if (!Positive(max_joint_step_rad)) return Fail(why, "max_joint_step_rad must be > 0");
  if (!NonNegative(collision_margin_m)) return Fail(why, "collision_margin_m must be >= 0");
  if (!(std::isfinite(collision_activation_m) && collision_activation_m > collision_margin_m))
    return Fail(why, "collision_activation_m must be > collision_margin_m");
  if (!(std::isfinite(collision_gain) && collision_gain > 0.0 && collision_gain <= 1.0))
    return Fail(why, "collision_gain must be in (0, 1]");
  return true;
}

StepResult SolveStep(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                     const Vector7d& q_rad, const FrameTask& task, const Vector7d& q_posture_rad,
                     const DiffIkOptions& options, qp::DenseQpSolver& solver) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError("DiffIkOptions", "", why);
  StepResult r;
  // Current TCP pose, its Jacobian, the errors before the step.
  kinematics::ArmKinematics::Frames frames;
  kin.ComputeFrames(q_rad, &frames);
  Eigen::Isometry3d X_WT;
  kinematics::Jacobian6x7 J_W;
  kin.TcpPoseAndJacobian(q_rad, &X_WT, &J_W);
  r.position_error_m = PositionErrorM(X_WT, task.X_W_target);
  r.rotation_error_rad = RotationErrorRad(X_WT, task.X_W_target);
  // Objective and bounds.
  qp::QpProblem p;
  BuildStepObjective(X_WT, J_W, q_rad, task, q_posture_rad, options, &p);
  Vector7d lb, ub;
  JointStepBounds(kin, q_rad, options.max_joint_step_rad, &lb, &ub);
  p.lb = lb;
  p.ub = ub;
  // Collision rows; widen the query until it covers the step that comes out.
  double threshold_m = options.collision_activation_m;
  for (int pass = 0; pass < 4; ++pass) {
    if (collision) {
      const CollisionRows rows = BuildCollisionRows(kin, *collision, frames, options, threshold_m);
      p.C = rows.G;
      p.d = rows.h;
      r.collision_rows = rows.rows();
    }
    const qp::QpResult s = solver.Solve(p);
    r.status = s.status;
    if (s.status != qp::QpStatus::kOptimal) {
      r.dq_rad.setZero();
      return r;
    }
    r.dq_rad = s.x;
    if (!collision) break;
    const double needed_m = CoveringThresholdM(options, MaxProxyDisplacementM(kin, frames, r.dq_rad));
    if (needed_m <= threshold_m) break;
    threshold_m = needed_m;
  }
  return r;
}

IkResult SolvePoseIk(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                     const Vector7d& q_seed_rad, const Eigen::Isometry3d& X_W_target,
                     const DiffIkOptions& options, double position_tol_m, double rotation_tol_rad,
                     int max_iterations, int stall_window) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError("DiffIkOptions", "", why);
  if (!(position_tol_m > 0.0) || !(rotation_tol_rad > 0.0) || max_iterations < 1)
    throw twinpick::InputError("SolvePoseIk", "tolerances", "tolerances must be > 0 and max_iterations >= 1");
  if (stall_window < 0) throw twinpick::InputError("SolvePoseIk", "stall_window", "must be >= 0 (0: no stall exit)");
  IkResult r;
  r.q_rad = q_seed_rad;
  FrameTask task;
  task.X_W_target = X_W_target;
  qp::DenseQpSolver solver;
  StallMonitor progress(stall_window);  // from the seed's errors (iteration 0)
  // Step until the pose is within tolerance; the posture pulls toward the seed.
  for (r.iterations = 0;; ++r.iterations) {
    const Eigen::Isometry3d X_WT = kin.TcpPose(r.q_rad);
    r.position_error_m = PositionErrorM(X_WT, X_W_target);
    r.rotation_error_rad = RotationErrorRad(X_WT, X_W_target);
    if (r.position_error_m <= position_tol_m && r.rotation_error_rad <= rotation_tol_rad) {
      r.converged = true;
      r.message = "converged";
      return r;
    }
    if (r.iterations >= max_iterations) break;
    // A TCP held by a limit or a collision row stops here instead of spending max_iterations.
    if (stall_window > 0 && progress.Stalled(r.iterations, r.position_error_m, r.rotation_error_rad)) {
      r.message = "stalled after " + std::to_string(r.iterations) + " iterations (no 1 % progress in " +
                  std::to_string(stall_window) + ")";
      return r;
    }
    const StepResult s = SolveStep(kin, collision, r.q_rad, task, q_seed_rad, options, solver);
    if (s.status != qp::QpStatus::kOptimal) {
      r.message = std::string("QP ") + qp::ToString(s.status) + " at iteration " + std::to_string(r.iterations);
      return r;
    }
    r.q_rad += s.dq_rad;
  }
  r.message = "not converged after " + std::to_string(max_iterations) + " iterations";
  return r;
}

}  // namespace twinpick::planner::diffik
