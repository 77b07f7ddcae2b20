// The coupled six-configuration pick-and-place QP (see pick_place.h for the row equations).
#include "planner/diffik/pick_place.h"

#include <algorithm>
#include <cmath>

#include "planner/diffik/limits.h"
#include "planner/diffik/pick_place_terms.h"
#include "planner/diffik/tasks.h"
#include "common/input_error.h"

namespace twinpick::planner::diffik {

namespace {
std::array<Vector7d, 6> SameSeed(const Vector7d& q_seed_rad) {
  std::array<Vector7d, 6> seeds;
  seeds.fill(q_seed_rad);
  return seeds;
}
}  // namespace

PickPlaceProblem::PickPlaceProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                   const PickPlaceSpec& spec, const Vector7d& q_seed_rad, const DiffIkOptions& options)
    : PickPlaceProblem(kin, collision, spec, SameSeed(q_seed_rad), options) {}

PickPlaceProblem::PickPlaceProblem(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                   const PickPlaceSpec& spec, const std::array<Vector7d, 6>& q_seed_rad,
                                   const DiffIkOptions& options)
    : kin_(kin), collision_(collision), spec_(spec), options_(options), q_posture_rad_(q_seed_rad), offsets_(spec) {
  ValidatePickPlaceInputs(options, spec, true);
  for (const auto& q : q_seed_rad)
    if (!q.allFinite()) throw twinpick::InputError("SolvePickPlace", "q_seed_rad", "must be finite");
  q_rad_ = q_seed_rad;
  X_WO_beta_ = kin.TcpPose(q_seed_rad[3]) * spec.X_WH_pick.inverse() * spec.X_WO_pick;
}

Eigen::Isometry3d PickPlaceProblem::X_OH_pick() const { return spec_.X_WO_pick.inverse() * HandPose(0); }
Eigen::Isometry3d PickPlaceProblem::X_OH_place() const { return X_WO_beta_.inverse() * HandPose(3); }

Eigen::Isometry3d PickPlaceProblem::OffsetPose(int k) const { return offsets_.OffsetPose(k, HandPose(Anchor(k))); }

PickPlaceErrors PickPlaceProblem::Errors() const {
  std::array<Eigen::Isometry3d, 6> X_WH;
  for (int k = 0; k < 6; ++k) X_WH[k] = HandPose(k);
  PickPlaceErrors e = CouplingAndPlaceErrors(spec_, offsets_, X_WH, X_WO_beta_);
  // Pick TCP against the grasp pose.
  e.position_m[0] = PositionErrorM(X_WH[0], spec_.X_WH_pick);
  e.rotation_rad[0] = RotationErrorRad(X_WH[0], spec_.X_WH_pick);
  e.max_position_m = std::max(e.max_position_m, e.position_m[0]);
  e.max_rotation_rad = std::max(e.max_rotation_rad, e.rotation_rad[0]);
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
  const PickPlaceLinearisation lin = Linearise(kin_, q_rad_);
  qp::QpProblem p = EmptyPickPlaceQp();

  // Pick frame task; posture and damping on every configuration; joint and step bounds.
  FrameTask pick_task;
  pick_task.X_W_target = spec_.X_WH_pick;
  const FrameTaskTerms t = FrameTaskErrorAndJacobian(lin.X_WH[0], lin.J_W[0], spec_.X_WH_pick);
  if (!projection)
    AddLeastSquares(t.jacobian, options_.task_gain * t.error, FrameTaskScales(pick_task, options_), 0, &p.H, &p.g);
  for (int k = 0; k < 6; ++k) {
    AddPostureAndDamping(q_rad_[k], projection ? q_rad_[k] : q_posture_rad_[k], options_, 7 * k, &p.H, &p.g);
    Vector7d lb, ub;
    JointStepBounds(kin_, q_rad_[k], options_.max_joint_step_rad, &lb, &ub);
    p.lb.segment<7>(7 * k) = lb;
    p.ub.segment<7>(7 * k) = ub;
  }
  AddPlaceCost(spec_, X_WO_beta_, options_, projection, &p);

  // Collision rows of every configuration, each query wide enough for that configuration's step.
  std::array<double, 6> threshold_m;
  threshold_m.fill(options_.collision_activation_m);
  collision_rows_ = SetCollisionRows(kin_, collision_, lin, options_, threshold_m, &p);

  // Solve; if the corrections cannot be met this step, retry with smaller ones.
  qp::QpResult s;
  for (int pass = 0; pass < 4; ++pass) {
    const std::array<double, 3> scales = {1.0, 0.25, 0.0};
    for (int i = 0; i < (projection ? 1 : 3); ++i) {
      SetCouplingRows(spec_, offsets_, lin, X_WO_beta_, scales[i], &p);
      s = solver_.Solve(p);
      if (s.status == qp::QpStatus::kOptimal) break;
      if (i == 0 && !projection) ++coupling_retries_;
    }
    if (s.status != qp::QpStatus::kOptimal) return s.status;
    if (!collision_ || !WidenCollisionThresholds(kin_, lin, options_, s.x, &threshold_m)) break;
    collision_rows_ = SetCollisionRows(kin_, collision_, lin, options_, threshold_m, &p);
  }

  // Apply: joint steps, and the object's place pose moved by xi_beta (mixed frame).
  for (int k = 0; k < 6; ++k) q_rad_[k] += s.x.segment<7>(7 * k);
  ApplyPlaceTwist(s.x.segment<6>(kPickPlaceBeta), &X_WO_beta_);
  return s.status;
}

namespace {

// Why a stalled solve is held, for its message: the configuration furthest off, the joints at a
// limit (within 0.02 rad) and each configuration's nearest obstacle within the collision
// activation distance. With the six configurations tied by equalities, an unreachable approach or
// entry shows up as the pick's residual.
std::string DescribeStall(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                          const std::array<Vector7d, 6>& q_rad, const PickPlaceErrors& e,
                          const DiffIkOptions& options) {
  static const char* kNames[6] = {"pick", "pick approach", "pick entry", "place", "place approach", "place entry"};
  int worst = 0;
  for (int k = 1; k < 6; ++k)
    if (e.position_m[k] > e.position_m[worst]) worst = k;
  std::string at_limit;
  for (int k = 0; k < 6; ++k) {
    std::string joints;
    for (int j = 0; j < 7; ++j)
      if (q_rad[k][j] - kin.q_min_rad()[j] < 0.02 || kin.q_max_rad()[j] - q_rad[k][j] < 0.02)
        joints += (joints.empty() ? "" : ",") + std::to_string(j + 1);
    if (!joints.empty()) at_limit += std::string(at_limit.empty() ? "" : ", ") + kNames[k] + " joint " + joints;
  }
  std::string nearest;
  for (int k = 0; k < 6 && collision != nullptr; ++k) {
    kinematics::ArmKinematics::Frames frames;
    kin.ComputeFrames(q_rad[k], &frames);
    const auto pairs = collision->ClosePairs(frames, options.collision_activation_m);
    const auto closest = std::min_element(pairs.begin(), pairs.end(),
                                          [](const auto& a, const auto& b) { return a.distance_m < b.distance_m; });
    if (closest == pairs.end()) continue;
    nearest += std::string(nearest.empty() ? "; nearest: " : ", ") + kNames[k] + " link " +
               std::to_string(kin.proxies()[closest->proxy].link) + " - " + collision->shape_name(closest->shape) + " " +
               std::to_string(closest->distance_m * 1000.0).substr(0, 5) + " mm";
  }
  return std::string(kNames[worst]) + " configuration " + std::to_string(e.position_m[worst] * 1000.0) + " mm off; " +
         (at_limit.empty() ? std::string("no joint at its limit") : "at a joint limit: " + at_limit) + nearest;
}

}  // namespace

PickPlaceConfigurations SolvePickPlace(const kinematics::ArmKinematics& kin,
                                       const kinematics::CollisionModel* collision,
                                       const PickPlaceSpec& spec, const Vector7d& q_seed_rad,
                                       const DiffIkOptions& options, int max_iterations) {
  return SolvePickPlace(kin, collision, spec, SameSeed(q_seed_rad), options, max_iterations);
}

PickPlaceConfigurations SolvePickPlace(const kinematics::ArmKinematics& kin,
                                       const kinematics::CollisionModel* collision,
                                       const PickPlaceSpec& spec, const std::array<Vector7d, 6>& q_seed_rad,
                                       const DiffIkOptions& options, int max_iterations) {
  constexpr double kPositionTolM = 1e-4, kRotationTolRad = 1e-3;
  if (max_iterations < 1) throw twinpick::InputError("SolvePickPlace", "max_iterations", "must be >= 1");
  PickPlaceProblem problem(kin, collision, spec, q_seed_rad, options);
  PickPlaceConfigurations out;
  // Step until all six configurations are within tolerance.
  // A blocked run (StallMonitor, 30 iterations) stops early instead of spending max_iterations.
  constexpr int kStallWindow = 30;
  PickPlaceErrors e = problem.Errors();
  StallMonitor progress(kStallWindow, e.max_position_m, e.max_rotation_rad);
  for (out.iterations = 0; out.iterations < max_iterations; ++out.iterations) {
    if (e.max_position_m <= kPositionTolM && e.max_rotation_rad <= kRotationTolRad) break;
    const qp::QpStatus status = problem.Step();
    if (status != qp::QpStatus::kOptimal) {
      out.message = std::string("QP ") + qp::ToString(status) + " at iteration " + std::to_string(out.iterations);
      break;
    }
    e = problem.Errors();
    if (progress.Stalled(out.iterations, e.max_position_m, e.max_rotation_rad)) {
      out.message = "stalled at iteration " + std::to_string(out.iterations + 1) + " (" +
                    DescribeStall(kin, collision, problem.q_rad(), e, options) + ")";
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
