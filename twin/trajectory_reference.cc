#include "twin/trajectory_reference.h"

#include <algorithm>

#include "common/input_error.h"

namespace twinpick::twin {
namespace {

// Index i of the knot interval [i-1, i] holding t (t strictly inside the plan's span).
size_t IntervalEnd(const JointTrajectory& plan, double t_s) {
  const auto it = std::upper_bound(plan.begin(), plan.end(), t_s,
                                   [](double t, const TrajectoryPoint& p) { return t < p.t_s; });
  return static_cast<size_t>(it - plan.begin());
}

}  // namespace

TrajectoryPoint SampleTrajectory(const JointTrajectory& plan, double t_s) {
  if (t_s <= plan.front().t_s) return plan.front();
  if (t_s >= plan.back().t_s) return plan.back();
  const size_t i = IntervalEnd(plan, t_s);
  const TrajectoryPoint& a = plan[i - 1];
  const TrajectoryPoint& b = plan[i];
  const double s = (t_s - a.t_s) / (b.t_s - a.t_s);
  TrajectoryPoint out;
  out.t_s = t_s;
  for (int j = 0; j < 7; ++j) out.q_rad[j] = a.q_rad[j] + s * (b.q_rad[j] - a.q_rad[j]);
  out.gripper = a.gripper;
  return out;
}

TrajectoryReference::TrajectoryReference(const JointTrajectory& plan) : plan_(plan) {
  if (plan.size() < 2) throw InputError("plan", "planned", "needs at least 2 points");
  for (size_t i = 1; i < plan.size(); ++i)
    if (!(plan[i].t_s > plan[i - 1].t_s))
      throw InputError("plan", "planned[" + std::to_string(i) + "].t_s", "must be later than the knot before it");
  // Knot velocities: the 3-point derivative on uneven spacing; at rest at both ends.
  knot_velocity_rad_s_.assign(plan.size(), {});
  for (size_t i = 1; i + 1 < plan.size(); ++i) {
    const double h0 = plan[i].t_s - plan[i - 1].t_s;
    const double h1 = plan[i + 1].t_s - plan[i].t_s;
    for (int j = 0; j < 7; ++j) {
      const double slope_in = (plan[i].q_rad[j] - plan[i - 1].q_rad[j]) / h0;
      const double slope_out = (plan[i + 1].q_rad[j] - plan[i].q_rad[j]) / h1;
      knot_velocity_rad_s_[i][j] = (slope_in * h1 + slope_out * h0) / (h0 + h1);
    }
  }
}

ReferenceState TrajectoryReference::At(double t_s) const {
  // Position and gripper: the plan itself; outside its span the end knot at rest.
  ReferenceState out;
  const TrajectoryPoint p = SampleTrajectory(plan_, t_s);
  out.q_rad = p.q_rad;
  out.gripper = p.gripper;
  if (t_s <= plan_.front().t_s || t_s >= plan_.back().t_s) return out;
  // Velocity linear between the knot velocities of the interval holding t; its slope.
  const size_t i = IntervalEnd(plan_, t_s);
  const double h = plan_[i].t_s - plan_[i - 1].t_s;
  const double s = (t_s - plan_[i - 1].t_s) / h;
  for (int j = 0; j < 7; ++j) {
    const double va = knot_velocity_rad_s_[i - 1][j], vb = knot_velocity_rad_s_[i][j];
    out.qd_rad_s[j] = va + s * (vb - va);
    out.qdd_rad_s2[j] = (vb - va) / h;
  }
  return out;
}

}  // namespace twinpick::twin
