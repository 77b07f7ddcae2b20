#include "twin/plan_phases.h"

#include <Eigen/Core>

#include "twin/mujoco_handles.h"

namespace twinpick::twin {
namespace {

constexpr double kGraspRiseM = 0.005;     // the hand has left the grasp pose
constexpr double kLiftTravelM = 0.03;     // horizontal travel that ends the lift
constexpr double kPlaceRadiusM = 0.03;    // horizontal distance to the release that starts the place

// First time >= t0 where the gripper command crosses 0.5 upwards (close) or downwards (open); -1 if none.
double CommandEdge(const twinpick::JointTrajectory& plan, double t0_s, bool closing) {
  for (size_t i = 1; i < plan.size(); ++i) {
    if (plan[i].t_s < t0_s) continue;
    const bool was = plan[i - 1].gripper >= 0.5, is = plan[i].gripper >= 0.5;
    if (closing ? (!was && is) : (was && !is)) return plan[i].t_s;
  }
  return -1.0;
}

}  // namespace

std::vector<PlanPhase> PlanPhases(const mjModel& m, const CellIndex& idx, const twinpick::JointTrajectory& plan) {
  std::vector<PlanPhase> out;
  if (plan.empty()) return out;
  const double t_begin = plan.front().t_s, t_end = plan.back().t_s;
  const double t_close = CommandEdge(plan, t_begin, true);
  if (t_close < 0) return {{"motion", t_begin, t_end}};
  const double t_open_found = CommandEdge(plan, t_close, false);
  const double t_open = t_open_found < 0 ? t_end : t_open_found;

  // The planned TCP position at every knot [m, world].
  DataPtr d = MakeData(m);
  std::vector<Eigen::Vector3d> p_WT(plan.size());
  for (size_t i = 0; i < plan.size(); ++i) {
    for (int j = 0; j < 7; ++j) d->qpos[idx.arm_qpos[j]] = plan[i].q_rad[j];
    mj_kinematics(&m, d.get());
    p_WT[i] = Eigen::Map<const Eigen::Vector3d>(d->site_xpos + 3 * idx.tcp_site);
  }
  const auto at = [&](double t) {  // the knot at or just after t
    size_t i = 0;
    while (i + 1 < plan.size() && plan[i].t_s < t) ++i;
    return i;
  };
  const Eigen::Vector3d p_close = p_WT[at(t_close)], p_open = p_WT[at(t_open)];
  const auto horizontal = [](const Eigen::Vector3d& a, const Eigen::Vector3d& b) { return (a - b).head<2>().norm(); };

  // Walk forward from the close: rise, travel away, arrive near the release.
  double t_rise = t_open, t_away = t_open, t_near = t_open;
  size_t i = at(t_close);
  for (; i < plan.size() && plan[i].t_s < t_open; ++i)
    if (p_WT[i].z() > p_close.z() + kGraspRiseM) { t_rise = plan[i].t_s; break; }
  for (; i < plan.size() && plan[i].t_s < t_open; ++i)
    if (horizontal(p_WT[i], p_close) > kLiftTravelM) { t_away = plan[i].t_s; break; }
  for (; i < plan.size() && plan[i].t_s < t_open; ++i)
    if (horizontal(p_WT[i], p_open) < kPlaceRadiusM) { t_near = plan[i].t_s; break; }
  if (t_away < t_rise) t_away = t_rise;
  if (t_near < t_away) t_near = t_away;

  const PlanPhase all[] = {{"approach", t_begin, t_close}, {"grasp", t_close, t_rise}, {"lift", t_rise, t_away},
                           {"transfer", t_away, t_near},   {"place", t_near, t_open},  {"retreat", t_open, t_end}};
  for (const auto& p : all)
    if (p.t1_s > p.t0_s) out.push_back(p);
  return out;
}

std::string PhaseAt(const std::vector<PlanPhase>& phases, double t_s) {
  for (const auto& p : phases)
    if (t_s >= p.t0_s && t_s < p.t1_s) return p.name;
  if (!phases.empty() && t_s >= phases.back().t1_s - 1e-9 && t_s <= phases.back().t1_s + 1e-9) return phases.back().name;
  if (!phases.empty() && t_s > phases.back().t1_s) return phases.back().name;  // the settling time after the plan
  return "";
}

}  // namespace twinpick::twin
