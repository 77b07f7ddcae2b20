#include "planner/validation/gripper_events.h"

#include <algorithm>
#include <limits>
#include <string>

namespace twinpick::planner::validation {
namespace {

kinematics::Vector7d Q(const twinpick::TrajectoryPoint& p) { return Eigen::Map<const kinematics::Vector7d>(p.q_rad.data()); }

// Largest TCP distance from the knot's TCP over the knots within window_s after it.
double TravelAfter(const twinpick::JointTrajectory& plan, const kinematics::ArmKinematics& kin, size_t knot,
                   double window_s, double* t_worst) {
  const Eigen::Vector3d p0 = kin.TcpPose(Q(plan[knot])).translation();
  double worst = 0.0;
  *t_worst = plan[knot].t_s;
  for (size_t i = knot + 1; i < plan.size() && plan[i].t_s <= plan[knot].t_s + window_s; ++i) {
    const double d = (kin.TcpPose(Q(plan[i])).translation() - p0).norm();
    if (d > worst) {
      worst = d;
      *t_worst = plan[i].t_s;
    }
  }
  return worst;
}

Violation Make(double t, const std::string& where, double value, double limit, const std::string& unit,
               const std::string& message) {
  Violation v;
  v.where = where;
  v.t_start_s = v.t_end_s = v.t_peak_s = t;
  v.value = value;
  v.limit = limit;
  v.excess = std::max(0.0, value - limit);
  v.unit = unit;
  v.message = message;
  return v;
}

}  // namespace

std::vector<GripperEvent> FindGripperEvents(const twinpick::JointTrajectory& plan, const kinematics::ArmKinematics& kin) {
  std::vector<GripperEvent> events;
  for (size_t i = 1; i < plan.size(); ++i) {
    const bool was = plan[i - 1].gripper >= kGripperClosedThreshold, is = plan[i].gripper >= kGripperClosedThreshold;
    if (was == is) continue;
    GripperEvent e;
    e.close = is;
    e.t_s = plan[i].t_s;
    e.knot = i;
    e.X_WT = kin.TcpPose(Q(plan[i]));
    events.push_back(e);
  }
  return events;
}

CheckResult CheckGripperEvents(const twinpick::JointTrajectory& plan, const std::vector<GripperEvent>& events,
                               const SceneGeometry& geometry, int target, const Eigen::Vector3d& p_place_W,
                               const GripperCheckOptions& options) {
  CheckResult r;
  r.id = "gripper";
  r.title = "Gripper events consistent with the motion";
  r.limit_source = "closes once at the grasp, opens once at the place (docs/validation.md)";
  std::vector<Violation>& out = r.violations;
  const auto& kin = geometry.kinematics();
  const auto& objects = geometry.objects();
  const ObjectGeometry& obj = objects.at(static_cast<size_t>(target));
  // The plan starts open.
  if (plan.front().gripper >= kGripperClosedThreshold)
    out.push_back(Make(plan.front().t_s, "gripper", plan.front().gripper, kGripperClosedThreshold, "1",
                       "gripper closed at the start (command " + Num(plan.front().gripper) + "); a plan starts open"));
  const int closes = static_cast<int>(std::count_if(events.begin(), events.end(), [](const GripperEvent& e) { return e.close; }));
  const int opens = static_cast<int>(events.size()) - closes;
  const GripperEvent* close = nullptr;
  const GripperEvent* open = nullptr;
  for (const auto& e : events) {
    if (e.close && !close) close = &e;
    if (!e.close && close && !open) open = &e;
  }
  if (!close) {
    out.push_back(Make(plan.back().t_s, "gripper", 0, 1, "closes", "gripper never closes: no grasp in the plan"));
  } else {
    // Closes once, with the target between the pads.
    if (closes > 1)
      out.push_back(Make(events.back().t_s, "gripper", closes, 1, "closes",
                         "gripper closes " + std::to_string(closes) + " times; a pick-and-place closes once"));
    const Eigen::Vector3d p = close->X_WT.translation();
    const double d_target = DistanceToObjectBox(obj, p);
    if (d_target > options.grasp_tolerance_m) {
      // Which object, if any, is at the pads instead?
      std::string at = "no object";
      double best = std::numeric_limits<double>::infinity();
      for (const auto& o : objects) {
        const double d = DistanceToObjectBox(o, p);
        if (d <= options.grasp_tolerance_m && d < best) {
          best = d;
          at = o.name;
        }
      }
      out.push_back(Make(close->t_s, "gripper close", d_target, options.grasp_tolerance_m, "m",
                         "gripper closes at t = " + Num(close->t_s) + " s with the TCP " + Num(d_target) +
                             " m from the target " + obj.name + " (allowed " + Num(options.grasp_tolerance_m) +
                             " m): " + (at == "no object" ? "closing in mid-air" : "closing on " + at + " instead")));
    }
    double t_worst = 0.0;
    const double travel = TravelAfter(plan, kin, close->knot, options.settle_window_s, &t_worst);
    if (travel > options.settle_travel_m)
      out.push_back(Make(t_worst, "gripper close", travel, options.settle_travel_m, "m",
                         "arm moves while the gripper closes: TCP travels " + Num(travel) + " m within " +
                             Num(options.settle_window_s) + " s of the close at t = " + Num(close->t_s) +
                             " s (allowed " + Num(options.settle_travel_m) + " m)"));
    if (!open) {
      out.push_back(Make(plan.back().t_s, "gripper", 0, 1, "opens",
                         "gripper never opens after the close at t = " + Num(close->t_s) + " s: the object is never released"));
    } else {
      if (opens > 1)
        out.push_back(Make(open->t_s, "gripper", opens, 1, "opens",
                           "gripper opens " + std::to_string(opens) + " times; a pick-and-place opens once"));
      // The object's centre of mass, carried rigidly from the grasp, is over the place target at the open.
      const Eigen::Isometry3d X_WT_release = open->X_WT;
      const Eigen::Isometry3d carry = X_WT_release * close->X_WT.inverse();
      const Eigen::Vector3d p_obj = carry * obj.p_W_com;
      const double horizontal = (p_obj - p_place_W).head<2>().norm();
      if (horizontal > options.max_place_error_m)
        out.push_back(Make(open->t_s, "gripper open", horizontal, options.max_place_error_m, "m",
                           "gripper opens at t = " + Num(open->t_s) + " s with the carried object " + Num(horizontal) +
                               " m (horizontally) from the place target (allowed " + Num(options.max_place_error_m) + " m)"));
      double z_low = std::numeric_limits<double>::infinity();
      for (const auto& v : obj.vertices_W) z_low = std::min(z_low, (carry * v).z());
      const double height = z_low - p_place_W.z();
      if (horizontal <= options.max_place_error_m && height > options.max_release_height_m)
        out.push_back(Make(open->t_s, "gripper open", height, options.max_release_height_m, "m",
                           "gripper opens at t = " + Num(open->t_s) + " s with the object's base " + Num(height) +
                               " m above the place target (allowed " + Num(options.max_release_height_m) + " m): a drop"));
      if (horizontal <= options.max_place_error_m && height < -options.max_release_depth_m)
        out.push_back(Make(open->t_s, "gripper open", -height, options.max_release_depth_m, "m",
                           "gripper opens at t = " + Num(open->t_s) + " s with the object's base " + Num(-height) +
                               " m below the place target surface (allowed " + Num(options.max_release_depth_m) + " m)"));
      const double travel_open = TravelAfter(plan, kin, open->knot, options.settle_window_s, &t_worst);
      if (travel_open > options.settle_travel_m)
        out.push_back(Make(t_worst, "gripper open", travel_open, options.settle_travel_m, "m",
                           "arm moves while the gripper opens: TCP travels " + Num(travel_open) + " m within " +
                               Num(options.settle_window_s) + " s of the open at t = " + Num(open->t_s) + " s"));
    }
  }
  r.violation_count = static_cast<int>(out.size());
  r.passed = out.empty();
  if (r.passed)
    r.summary = "ok, closes at t = " + Num(close->t_s) + " s on " + obj.name + ", opens at t = " + Num(open->t_s) +
                " s over the place target";
  else
    r.summary = std::to_string(out.size()) + " problem(s); first: " + out.front().message;
  return r;
}

}  // namespace twinpick::planner::validation
