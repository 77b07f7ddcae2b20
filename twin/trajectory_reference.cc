#include "twin/trajectory_reference.h"

#include <algorithm>

#include "twin/input_error.h"

namespace twinpick::twin {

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
  ReferenceState out;
  // Before the start / after the end: hold the end knot at rest.
  if (t_s <= plan_.front().t_s || t_s >= plan_.back().t_s) {
    const TrajectoryPoint& p = t_s <= plan_.front().t_s ? plan_.front() : plan_.back();
    out.q_rad = p.q_rad;
    out.gripper = p.gripper;
    return out;
  }
  // The knot interval [i-1, i] holding t.
  const auto it = std::upper_bound(plan_.begin(), plan_.end(), t_s,
                                   [](double t, const TrajectoryPoint& p) { return t < p.t_s; });
  const size_t i = static_cast<size_t>(it - plan_.begin());
  const TrajectoryPoint& a = plan_[i - 1];
  const TrajectoryPoint& b = plan_[i];
  const double h = b.t_s - a.t_s;
  const double s = (t_s - a.t_s) / h;
  for (int j = 0; j < 7; ++j) {
    const double va = knot_velocity_rad_s_[i - 1][j], vb = knot_velocity_rad_s_[i][j];
    out.q_rad[j] = a.q_rad[j] + s * (b.q_rad[j] - a.q_rad[j]);
    out.qd_rad_s[j] = va + s * (vb - va);
    out.qdd_rad_s2[j] = (vb - va) / h;
  }
  out.gripper = a.gripper;
  return out;
}

}  // namespace twinpick::twin
