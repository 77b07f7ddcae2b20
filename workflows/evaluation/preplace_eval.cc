#include "workflows/evaluation/preplace_eval.h"

#include <algorithm>
#include <chrono>
#include <limits>

#include "workflows/validation/perception_frame.h"
#include "workflows/validation/sensor_capture.h"
#include "workflows/validation/replay_pipeline.h"
#include "planner/kinematics/arm_kinematics.h"
#include "planner/pickplace/planning_world.h"
#include "planner/pickplace/preplace_refinement.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/depth_noise.h"
#include "twin/render/sensor_frame.h"

namespace twinpick::workflows {
namespace {

using Clock = std::chrono::steady_clock;
namespace pp = planner::pickplace;

constexpr double kApproachBack_m = 0.10;   // diffik::PickPlaceSpec defaults
constexpr double kEntryUp_m = 0.20;
constexpr double kEntryMatchTol_m = 0.01;  // a knot this close to the expected entry is the entry

double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

planner::kinematics::Vector7d Q(const twinpick::TrajectoryPoint& p) {
  planner::kinematics::Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = p.q_rad[j];
  return q;
}

Eigen::Isometry3d SitePoseOf(const mjData& d, int site) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d.site_xmat[9 * site + 3 * r + c];
  X.translation() = Eigen::Vector3d(d.site_xpos[3 * site], d.site_xpos[3 * site + 1], d.site_xpos[3 * site + 2]);
  return X;
}

// The plan from knot `from` on, its times shifted to start at 0.
twinpick::JointTrajectory Tail(const twinpick::JointTrajectory& plan, int from) {
  twinpick::JointTrajectory out(plan.begin() + from, plan.end());
  const double t0 = out.front().t_s;
  for (auto& p : out) p.t_s -= t0;
  return out;
}

// Samples and events of a later execution part appended to the first, times continued.
void Append(const twin::ExecutionResult& part, double t_offset_s, twin::ExecutionResult* all) {
  for (auto s : part.samples) {
    s.t_s += t_offset_s;
    all->samples.push_back(s);
  }
  for (auto c : part.contacts) {
    c.t_s += t_offset_s;
    all->contacts.push_back(c);
  }
  all->joint_limit_violations += part.joint_limit_violations;
  // Tracking: both parts' steps; the peak where the larger one was.
  const auto peak = [](const std::vector<double>& e) { return e.empty() ? -1.0 : *std::max_element(e.begin(), e.end()); };
  if (peak(part.tracking_error_rad) > peak(all->tracking_error_rad)) {
    all->tracking_worst_joint = part.tracking_worst_joint;
    all->tracking_t_at_max_s = part.tracking_t_at_max_s + t_offset_s;
    all->tracking_ref_speed_at_max_rad_s = part.tracking_ref_speed_at_max_rad_s;
  }
  all->tracking_error_rad.insert(all->tracking_error_rad.end(), part.tracking_error_rad.begin(), part.tracking_error_rad.end());
  all->contact_buffer_overflows += part.contact_buffer_overflows;
  all->constraint_buffer_overflows += part.constraint_buffer_overflows;
  all->diverged = all->diverged || part.diverged;
  all->sim_time_s += part.sim_time_s;
  all->physics_wall_s += part.physics_wall_s;
  all->steps += part.steps;
}

}  // namespace

bool FindPlanStructure(const mjModel& m, const twin::CellIndex& idx, const twinpick::JointTrajectory& plan,
                       PlanStructure* out) {
  *out = PlanStructure{};
  for (size_t i = 1; i < plan.size(); ++i) {
    if (out->close_knot < 0 && plan[i].gripper > 0.5 && plan[i - 1].gripper <= 0.5) out->close_knot = static_cast<int>(i);
    if (out->close_knot >= 0 && plan[i].gripper <= 0.5 && plan[i - 1].gripper > 0.5) {
      out->open_knot = static_cast<int>(i);
      break;
    }
  }
  if (out->close_knot <= 0 || out->open_knot <= out->close_knot) return false;
  // The place entry: the knot between grasp and release nearest the entry above the place pose.
  const planner::kinematics::ArmKinematics kin(m, idx);
  const Eigen::Isometry3d X_WH_place = kin.TcpPose(Q(plan[static_cast<size_t>(out->open_knot)]));
  const Eigen::Vector3d p_entry = X_WH_place * Eigen::Vector3d(0, 0, -kApproachBack_m) + Eigen::Vector3d(0, 0, kEntryUp_m);
  double best = std::numeric_limits<double>::infinity();
  for (int i = out->close_knot; i < out->open_knot; ++i) {
    const double e = (kin.TcpPose(Q(plan[static_cast<size_t>(i)])).translation() - p_entry).norm();
    if (e < best) best = e, out->place_entry_knot = i;
  }
  if (best > kEntryMatchTol_m) out->place_entry_knot = -1;
  return out->place_entry_knot > 0;
}

PreplaceExecution ExecuteWithPreplaceRefinement(const twin::Scene& scene, const ScenePlan& planned,
                                                const planner::pickplace::PlannerOptions& options,
                                                const SensorSettings& sensors) {
  const twinpick::JointTrajectory& plan = planned.plan.planned;
  PreplaceExecution out;
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const mjModel& m = *model;
  const twin::CellIndex idx = twin::CellIndex::Resolve(m);
  twin::DataPtr data = twin::MakeData(m);
  mjData& d = *data;
  mj_forward(&m, &d);
  const int target = scene.target_object;
  const twin::JudgeTask task = JudgeTaskFor(scene, target);
  if (planned.frames.empty()) {
    // A ground-truth plan (oracle, scripted) has no sensor inputs to register against.
    const twin::ExecutionResult exec = twin::ExecuteTrajectory(m, d, idx, plan, twin::ExecutorOptions{});
    out.verdict = twin::JudgeOutcome(m, d, idx, task, exec);
    out.final_X_WO = exec.samples.back().X_WO;
    out.note = "the plan carries no sensor inputs (a ground-truth planner); executed without refinement";
    return out;
  }
  // The planner's world from its own inputs: the perceived target frame and shape.
  const planner::pickplace::PickPlaceRequest request =
      MakeSensorRequest(planned.frames, planned.target, CachedStaticCell(scene), nullptr, options);
  pp::PlanningWorld world = pp::BuildPlanningWorld(request);
  const Eigen::Isometry3d& X_WO_pick = world.X_WO_pick;

  // The plan's grasp, place and place-entry knots.
  const planner::kinematics::ArmKinematics kin(m, idx);
  PlanStructure ps;
  const int split = FindPlanStructure(m, idx, plan, &ps) ? ps.place_entry_knot : -1;
  if (split <= 0) {
    // No recognisable place part: the plan is executed as it is.
    const twin::ExecutionResult exec = twin::ExecuteTrajectory(m, d, idx, plan, twin::ExecutorOptions{});
    out.verdict = twin::JudgeOutcome(m, d, idx, task, exec);
    out.final_X_WO = exec.samples.back().X_WO;
    out.note = "no place entry found in the plan; executed without refinement";
    return out;
  }

  // Part 1: up to the place entry above the rack (no hold).
  twin::ExecutorOptions first_options;
  first_options.hold_after_s = 0.0;
  const twinpick::JointTrajectory head(plan.begin(), plan.begin() + split + 1);
  twin::ExecutionResult all = twin::ExecuteTrajectory(m, d, idx, head, first_options);
  const double t_split = plan[static_cast<size_t>(split)].t_s;

  // The rack camera sees the object in the hand; its pose in the hand from depth + mask.
  auto t0 = Clock::now();
  mj_forward(&m, &d);
  render::OffscreenRenderer renderer(m, 640, 480);
  render::SensorFrame frame = render::CaptureSensorFrame(renderer, d, "cam_rack");
  render::ApplyDepthNoise(render::DepthNoiseByName(sensors.depth_noise), sensors.seed + 7919 * scene.seed,
                          frame.intrinsics.fx_px, &frame.depth_m, &frame.mask);
  const planner::perception::DepthImage image = TargetOnlyImage(frame, target + 1);
  out.timings_s["preplace_render"] = Since(t0);
  t0 = Clock::now();
  planner::kinematics::Vector7d q_now;
  for (int j = 0; j < 7; ++j) q_now[j] = d.qpos[idx.arm_qpos[j]];
  const Eigen::Isometry3d X_WH_now = SitePoseOf(d, idx.tcp_site);
  const Eigen::Isometry3d X_HO_nominal = kin.TcpPose(Q(plan[static_cast<size_t>(ps.close_knot)])).inverse() * X_WO_pick;
  const pp::InHandEstimate estimate =
      pp::EstimateObjectInHand(image, 1, world.object_points_O, X_WH_now, X_HO_nominal);
  out.timings_s["preplace_estimate"] = Since(t0);
  out.in_hand_rms_m = estimate.rms_m;

  // Re-solve the place part for the estimate, from the arm's configuration now.
  twinpick::JointTrajectory rest;
  if (!estimate.ok) {
    out.note = "in-hand estimate failed (" + estimate.message + "); original place executed";
  } else {
    out.in_hand_correction_m = (estimate.X_HO.translation() - X_HO_nominal.translation()).norm();
    t0 = Clock::now();
    planner::diffik::PickPlaceConfigurations configs;
    configs.q_rad[0] = Q(plan[static_cast<size_t>(ps.close_knot)]);
    configs.q_rad[3] = Q(plan[static_cast<size_t>(ps.open_knot)]);
    const pp::PreplaceResult refined = pp::RefinePlace(world, options, configs, q_now, estimate.X_HO);
    out.timings_s["preplace_resolve"] = Since(t0);
    if (refined.ok && refined.place_trajectory.size() >= 2) {
      rest = refined.place_trajectory;
      out.refined = true;
      out.note = "place re-solved (in-hand correction " + std::to_string(out.in_hand_correction_m * 1000.0).substr(0, 5) +
                 " mm)";
    } else {
      out.note = std::string("place re-solve failed (") + pp::ToString(refined.failure) + ": " + refined.message +
                 "); original place executed";
    }
  }
  if (rest.empty()) rest = Tail(plan, split);

  // Part 2: the (re-solved) place, then the judge over both parts.
  const twin::ExecutionResult second = twin::ExecuteTrajectory(m, d, idx, rest, twin::ExecutorOptions{});
  Append(second, t_split, &all);
  out.verdict = twin::JudgeOutcome(m, d, idx, task, all);
  out.final_X_WO = all.samples.back().X_WO;
  return out;
}

}  // namespace twinpick::workflows
