// Pre-place refinement: in-hand pose estimate by ICP and the re-solved place (preplace_refinement.h).
#include "planner/pickplace/preplace_refinement.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>

#include <Eigen/SVD>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/pickplace/denoising_step.h"
#include "planner/pickplace/place_targets.h"
#include "planner/pickplace/planning_world.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Rigid transform T minimising sum |T a_i - b_i|^2 (Kabsch).
Eigen::Isometry3d Kabsch(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  Eigen::Vector3d ca = Eigen::Vector3d::Zero(), cb = Eigen::Vector3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) {
    ca += a[i];
    cb += b[i];
  }
  ca /= static_cast<double>(a.size());
  cb /= static_cast<double>(b.size());
  Eigen::Matrix3d S = Eigen::Matrix3d::Zero();
  for (size_t i = 0; i < a.size(); ++i) S += (a[i] - ca) * (b[i] - cb).transpose();
  Eigen::JacobiSVD<Eigen::Matrix3d> svd(S, Eigen::ComputeFullU | Eigen::ComputeFullV);
  Eigen::Matrix3d D = Eigen::Matrix3d::Identity();
  if ((svd.matrixV() * svd.matrixU().transpose()).determinant() < 0.0) D(2, 2) = -1.0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = svd.matrixV() * D * svd.matrixU().transpose();
  T.translation() = cb - T.linear() * ca;
  return T;
}

}  // namespace

InHandEstimate EstimateObjectInHand(const perception::DepthImage& image, std::uint16_t label,
                                    const std::vector<Eigen::Vector3d>& model_points_O, const Eigen::Isometry3d& X_WH,
                                    const Eigen::Isometry3d& X_HO_nominal, const InHandEstimateOptions& options) {
  InHandEstimate est;
  est.X_HO = X_HO_nominal;
  std::string why;
  if (!image.IsValid(&why) || image.mask.empty() || model_points_O.empty()) {
    est.message = image.mask.empty() ? "no mask" : (model_points_O.empty() ? "no model points" : why);
    return est;
  }
  // Back-project the masked pixels (world frame), every stride-th pixel.
  std::vector<Eigen::Vector3d> observed_W;
  int masked = 0;
  for (size_t i = 0; i < image.depth_m.size(); ++i)
    if (image.mask[i] == label && image.depth_m[i] > 0.0f) ++masked;
  const int stride = std::max(1, masked / std::max(1, options.max_observed_points));
  int seen = 0;
  for (int v = 0; v < image.height_px; ++v)
    for (int u = 0; u < image.width_px; ++u) {
      const size_t i = static_cast<size_t>(v) * image.width_px + u;
      if (image.mask[i] != label || !(image.depth_m[i] > 0.0f)) continue;
      if (seen++ % stride != 0) continue;
      observed_W.push_back(perception::PointAtPixelW(image, u, v, image.depth_m[i]));
    }
  est.observed_points = static_cast<int>(observed_W.size());
  if (est.observed_points < 20) {
    est.message = "only " + std::to_string(est.observed_points) + " object points seen by the rack camera";
    return est;
  }
  // ICP: each observed point to its nearest model point; trimmed pairs; Kabsch on X_WO.
  Eigen::Isometry3d X_WO = X_WH * X_HO_nominal;
  std::vector<Eigen::Vector3d> a, b;
  for (est.iterations = 0; est.iterations < options.max_iterations; ++est.iterations) {
    a.clear();
    b.clear();
    const Eigen::Isometry3d X_OW = X_WO.inverse();
    std::vector<double> dist;
    for (const Eigen::Vector3d& p_W : observed_W) {
      const Eigen::Vector3d p_O = X_OW * p_W;
      double best = 1e18;
      const Eigen::Vector3d* nearest = nullptr;
      for (const Eigen::Vector3d& q : model_points_O) {
        const double d2 = (q - p_O).squaredNorm();
        if (d2 < best) {
          best = d2;
          nearest = &q;
        }
      }
      if (std::sqrt(best) > options.max_pair_distance_m) continue;
      a.push_back(*nearest);
      b.push_back(p_W);
      dist.push_back(std::sqrt(best));
    }
    if (a.size() < 10) {
      est.message = "ICP lost the object (" + std::to_string(a.size()) + " pairs)";
      return est;
    }
    double sq = 0.0;
    for (double x : dist) sq += x * x;
    est.rms_m = std::sqrt(sq / dist.size());
    const Eigen::Isometry3d X_new = Kabsch(a, b);
    const double step = (X_new.translation() - X_WO.translation()).norm() +
                        0.05 * Eigen::AngleAxisd(X_new.linear() * X_WO.linear().transpose()).angle();
    X_WO = X_new;
    if (step < options.converged_step_m) break;
  }
  est.X_HO = X_WH.inverse() * X_WO;
  est.ok = est.rms_m <= 0.005;
  est.message = "ICP " + std::to_string(est.iterations) + " iterations, rms " + std::to_string(est.rms_m * 1000.0) +
                " mm over " + std::to_string(est.observed_points) + " points";
  return est;
}

PreplaceResult RefinePlace(const PickPlaceRequest& request, const diffik::PickPlaceConfigurations& plan_configs,
                           const kinematics::Vector7d& q_now_rad, const Eigen::Isometry3d& X_HO) {
  if (!request.cell) throw twinpick::InputError("pick-place request", "cell", "must be set (the static cell)");
  request.options.Validate();
  PlanningWorld world = BuildPlanningWorld(request);
  return RefinePlace(world, request.options, plan_configs, q_now_rad, X_HO);
}

PreplaceResult RefinePlace(PlanningWorld& world, const PlannerOptions& options,
                           const diffik::PickPlaceConfigurations& plan_configs, const kinematics::Vector7d& q_now_rad,
                           const Eigen::Isometry3d& X_HO) {
  options.Validate();
  const auto t_start = Clock::now();
  PreplaceResult out;
  // The target is in the hand: no link collides with its (moving) hull.
  world.collision->SetIgnored(world.target_shape, {1, 2, 3, 4, 5, 6, 7}, true);
  const kinematics::ArmKinematics& kin = *world.kin;

  // The place spec from the object's current in-hand pose; the pick fixed at the plan's grasp.
  const Eigen::Isometry3d X_WH_pick = kin.TcpPose(plan_configs.q_rad[0]);
  const Eigen::Isometry3d X_WO_now = kin.TcpPose(q_now_rad) * X_HO;
  const std::vector<ResolvedPlace> places =
      ResolvePlaceTargets(options.place, X_WO_now, world.upright_axis_O, world.place_target_W_m);
  auto t0 = Clock::now();
  bool solved = false;
  for (const ResolvedPlace& place : places) {
    diffik::PickPlaceSpec spec;
    spec.X_WO_pick = X_WH_pick * X_HO;
    spec.X_WO_place = place.X_WO_place;
    spec.place_mode = place.mode;
    spec.region_half_extent_m = place.region_half_extent_m;
    DenoisingProblem problem(kin, world.collision.get(), spec, plan_configs.q_rad[0], plan_configs.q_rad[3],
                             options.diffik);
    problem.Polish(std::max(options.polish_iterations, 150));
    diffik::PickPlaceConfigurations c = problem.Configurations();
    if (!c.ok || !PlaceMeetsSpec(place, c.X_WO_place, world.upright_axis_O)) {
      out.message = "place re-solve: " + c.message;
      continue;
    }
    for (int k = 0; k < 3; ++k) c.q_rad[k] = plan_configs.q_rad[k];
    out.configs = c;
    solved = true;
    break;
  }
  out.timings_s["place_ik"] = Since(t0);
  if (!solved) {
    out.failure = FailureClass::kIk;
    out.timings_s["total"] = Since(t_start);
    return out;
  }

  // The place trajectory: PRM -> place entry, straight to approach and place, open, retreat, PRM -> ready.
  t0 = Clock::now();
  const auto& q = out.configs.q_rad;
  const motion::PickPlaceMotionOptions& mo = options.motion;
  const auto fail = [&](FailureClass f, const std::string& msg) {
    out.failure = f;
    out.message = msg;
    out.place_trajectory.clear();
    out.timings_s["place_trajectory"] = Since(t0);
    out.timings_s["total"] = Since(t_start);
    return out;
  };
  motion::PrmOptions transfer_options = mo.prm;
  transfer_options.tcp_floor_z_m =
      std::min(kin.TcpPose(q_now_rad).translation().z(), kin.TcpPose(q[5]).translation().z()) - mo.transfer_tcp_drop_m;
  const motion::PrmResult transfer = motion::PlanJointPath(kin, *world.collision, q_now_rad, q[5], transfer_options);
  if (!transfer.ok) return fail(FailureClass::kPrm, "transfer: " + transfer.message);
  motion::AppendTimedPath(transfer.q_path, 1.0, mo.timing, &out.place_trajectory);
  std::vector<kinematics::Vector7d> path = {q[5]};
  for (const Eigen::Isometry3d& X : {kin.TcpPose(q[4]), kin.TcpPose(q[3])}) {
    const motion::CartesianResult seg = motion::TrackStraightSegment(kin, world.collision.get(), path.back(), X, mo.cartesian);
    if (!seg.ok) return fail(FailureClass::kTrajectory, "place approach: " + seg.message);
    path.insert(path.end(), seg.q_path.begin() + 1, seg.q_path.end());
  }
  motion::AppendTimedPath(path, 1.0, mo.timing, &out.place_trajectory);
  motion::AppendDwell(mo.open_dwell_s, 0.0, &out.place_trajectory);
  path = {path.back()};
  for (const Eigen::Isometry3d& X : {kin.TcpPose(q[4]), kin.TcpPose(q[5])}) {
    const motion::CartesianResult seg = motion::TrackStraightSegment(kin, world.collision.get(), path.back(), X, mo.cartesian);
    if (!seg.ok) return fail(FailureClass::kTrajectory, "retreat: " + seg.message);
    path.insert(path.end(), seg.q_path.begin() + 1, seg.q_path.end());
  }
  motion::AppendTimedPath(path, 0.0, mo.timing, &out.place_trajectory);
  const motion::PrmResult home = motion::PlanJointPath(kin, *world.collision, path.back(), world.q_ready_rad, mo.prm);
  if (!home.ok) return fail(FailureClass::kPrm, "to_end: " + home.message);
  motion::AppendTimedPath(home.q_path, 0.0, mo.timing, &out.place_trajectory);
  out.timings_s["place_trajectory"] = Since(t0);
  out.ok = true;
  out.message = "place re-solved for the new in-hand pose";
  out.timings_s["total"] = Since(t_start);
  return out;
}

}  // namespace twinpick::planner::pickplace
