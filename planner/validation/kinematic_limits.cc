#include "planner/validation/kinematic_limits.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace twinpick::planner::validation {
namespace {

std::string JointName(int j) { return "panda_joint" + std::to_string(j + 1); }

std::string DescribeLimit(const Violation& v) {
  return v.where + " at t = " + Num(v.t_peak_s) + " s: " + Num(v.value) + " " + v.unit + ", limit " + Num(v.limit) +
         " " + v.unit + ", over by " + Num(v.excess) + " " + v.unit + " (" + Num(100.0 * v.excess / v.limit) +
         " %), t = " + Num(v.t_start_s) + ".." + Num(v.t_end_s) + " s";
}

std::string DescribePosition(const Violation& v) {
  return v.where + " at t = " + Num(v.t_peak_s) + " s: " + Num(v.value) + " rad, outside its range by " +
         Num(v.excess) + " rad (nearest bound " + Num(v.limit) + " rad), t = " + Num(v.t_start_s) + ".." +
         Num(v.t_end_s) + " s";
}

// A symmetric |x| <= limit check over one derivative series.
CheckResult SymmetricCheck(const std::string& id, const std::string& title, const std::string& unit,
                           const std::vector<double>& t_s, const std::vector<std::array<double, 7>>& x,
                           const std::array<double, 7>& limit) {
  CheckResult r;
  r.id = id;
  r.title = title;
  r.limit_source = "Franka Panda datasheet (FACTS §4)";
  EpisodeCollector episodes(unit);
  double peak_ratio = 0.0, peak_value = 0.0, peak_t = 0.0;
  int peak_joint = 0;
  for (size_t k = 0; k < x.size(); ++k)
    for (int j = 0; j < 7; ++j) {
      const double a = std::abs(x[k][j]);
      if (a / limit[j] > peak_ratio) {
        peak_ratio = a / limit[j];
        peak_value = a;
        peak_t = t_s[k];
        peak_joint = j;
      }
      if (a > limit[j]) episodes.Add(JointName(j), t_s[k], a, limit[j], a - limit[j]);
      else episodes.Gap(JointName(j));
    }
  r.violations = episodes.Finish(&r.violation_count, DescribeLimit);
  r.passed = r.violations.empty();
  const std::string peak = "peak |" + id + "| " + Num(peak_value) + " " + unit + " = " + Num(100.0 * peak_ratio) +
                           " % of the limit (" + JointName(peak_joint) + ", t = " + Num(peak_t) + " s)";
  r.summary = r.passed ? "ok, " + peak
                       : std::to_string(r.violation_count) + " violation(s); worst: " + r.violations.front().message;
  return r;
}

}  // namespace

KinematicLimits KinematicLimits::Panda(const std::array<double, 7>& q_min_rad, const std::array<double, 7>& q_max_rad) {
  KinematicLimits l;
  l.q_min_rad = q_min_rad;
  l.q_max_rad = q_max_rad;
  l.v_max_rad_s = {2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61};
  l.a_max_rad_s2 = {15.0, 7.5, 10.0, 12.5, 15.0, 20.0, 20.0};
  l.j_max_rad_s3 = {7500.0, 3750.0, 5000.0, 6250.0, 7500.0, 10000.0, 10000.0};
  return l;
}

JointDerivatives ComputeDerivatives(const twinpick::JointTrajectory& plan) {
  JointDerivatives d;
  const size_t n = plan.size();
  if (n < 2) return d;
  // Velocity per segment.
  for (size_t k = 0; k + 1 < n; ++k) {
    const double dt = plan[k + 1].t_s - plan[k].t_s;
    std::array<double, 7> v{};
    for (int j = 0; j < 7; ++j) v[j] = (plan[k + 1].q_rad[j] - plan[k].q_rad[j]) / dt;
    d.t_v_s.push_back(0.5 * (plan[k].t_s + plan[k + 1].t_s));
    d.v_rad_s.push_back(v);
  }
  // Acceleration per knot, at rest outside the plan.
  const std::array<double, 7> zero{};
  for (size_t i = 0; i < n; ++i) {
    const auto& v_before = i == 0 ? zero : d.v_rad_s[i - 1];
    const auto& v_after = i + 1 == n ? zero : d.v_rad_s[i];
    const double dt_before = i == 0 ? plan[1].t_s - plan[0].t_s : plan[i].t_s - plan[i - 1].t_s;
    const double dt_after = i + 1 == n ? plan[n - 1].t_s - plan[n - 2].t_s : plan[i + 1].t_s - plan[i].t_s;
    const double h = (i == 0 || i + 1 == n) ? (i == 0 ? dt_after : dt_before) : 0.5 * (dt_before + dt_after);
    std::array<double, 7> a{};
    for (int j = 0; j < 7; ++j) a[j] = (v_after[j] - v_before[j]) / h;
    d.t_a_s.push_back(plan[i].t_s);
    d.a_rad_s2.push_back(a);
  }
  // Jerk between knots.
  for (size_t i = 0; i + 1 < n; ++i) {
    const double dt = plan[i + 1].t_s - plan[i].t_s;
    std::array<double, 7> jk{};
    for (int j = 0; j < 7; ++j) jk[j] = (d.a_rad_s2[i + 1][j] - d.a_rad_s2[i][j]) / dt;
    d.t_j_s.push_back(0.5 * (plan[i].t_s + plan[i + 1].t_s));
    d.j_rad_s3.push_back(jk);
  }
  return d;
}

std::vector<CheckResult> CheckKinematicLimits(const twinpick::JointTrajectory& plan, const KinematicLimits& limits,
                                              const JointDerivatives& derivatives) {
  std::vector<CheckResult> out;
  // Position: every knot inside [q_min, q_max] (linear interpolation cannot leave the hull of two knots).
  CheckResult pos;
  pos.id = "position";
  pos.title = "Joint position limits";
  pos.limit_source = "the model's jnt_range (mjcf/panda.xml; FACTS §4)";
  EpisodeCollector episodes("rad");
  double min_margin = 1e300, min_t = 0.0;
  int min_joint = 0;
  for (const auto& p : plan)
    for (int j = 0; j < 7; ++j) {
      const double below = limits.q_min_rad[j] - p.q_rad[j], above = p.q_rad[j] - limits.q_max_rad[j];
      const double margin = -std::max(below, above);
      if (margin < min_margin) {
        min_margin = margin;
        min_t = p.t_s;
        min_joint = j;
      }
      if (below > 0) episodes.Add(JointName(j), p.t_s, p.q_rad[j], limits.q_min_rad[j], below);
      else if (above > 0) episodes.Add(JointName(j), p.t_s, p.q_rad[j], limits.q_max_rad[j], above);
      else episodes.Gap(JointName(j));
    }
  pos.violations = episodes.Finish(&pos.violation_count, DescribePosition);
  pos.passed = pos.violations.empty();
  pos.summary = pos.passed ? "ok, closest approach to a bound " + Num(min_margin) + " rad (" + JointName(min_joint) +
                                 ", t = " + Num(min_t) + " s)"
                           : std::to_string(pos.violation_count) + " violation(s); worst: " + pos.violations.front().message;
  out.push_back(pos);
  out.push_back(SymmetricCheck("velocity", "Joint velocity limits", "rad/s", derivatives.t_v_s, derivatives.v_rad_s,
                               limits.v_max_rad_s));
  out.push_back(SymmetricCheck("acceleration", "Joint acceleration limits", "rad/s^2", derivatives.t_a_s,
                               derivatives.a_rad_s2, limits.a_max_rad_s2));
  out.push_back(SymmetricCheck("jerk", "Joint jerk limits", "rad/s^3", derivatives.t_j_s, derivatives.j_rad_s3,
                               limits.j_max_rad_s3));
  return out;
}

}  // namespace twinpick::planner::validation
