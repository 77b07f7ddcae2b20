#include "planner/validation/collision_sweep.h"

#include <algorithm>
#include <cmath>
#include <set>
#include <string>

namespace twinpick::planner::validation {
namespace {

using kinematics::ArmKinematics;
using kinematics::Vector7d;

Vector7d Q(const twinpick::TrajectoryPoint& p) { return Eigen::Map<const Vector7d>(p.q_rad.data()); }

// The TCP and every proxy endpoint in world at one configuration.
void TrackedPoints(const ArmKinematics& kin, const ArmKinematics::Frames& f, std::vector<Eigen::Vector3d>* pts) {
  pts->clear();
  pts->push_back(f.X_WT.translation());
  for (const auto& p : kin.proxies()) {
    pts->push_back(f.X_WL[p.link] * p.a_L);
    pts->push_back(f.X_WL[p.link] * p.b_L);
  }
}

double MaxTravel(const std::vector<Eigen::Vector3d>& a, const std::vector<Eigen::Vector3d>& b) {
  double m = 0.0;
  for (size_t i = 0; i < a.size(); ++i) m = std::max(m, (a[i] - b[i]).norm());
  return m;
}

std::string ProxyName(const ArmKinematics& kin, int proxy) {
  const auto& p = kin.proxies()[proxy];
  const std::string link = p.link == 7 ? "gripper" : "panda_link" + std::to_string(p.link);
  return p.geom_name.empty() ? link : link + ":" + p.geom_name;
}

std::string DescribePenetration(const Violation& v) {
  const std::string what = v.value < 0 ? "penetrates by " + Num(-v.value) + " m" : "clearance " + Num(v.value) + " m";
  return v.where + " at t = " + Num(v.t_peak_s) + " s: " + what + ", margin " + Num(v.limit) + " m, short by " +
         Num(v.excess) + " m, t = " + Num(v.t_start_s) + ".." + Num(v.t_end_s) + " s";
}

void CloseGaps(EpisodeCollector& c, std::set<std::string>& prev, const std::set<std::string>& now) {
  for (const auto& k : prev)
    if (!now.count(k)) c.Gap(k);
  prev = now;
}

CheckResult Finish(EpisodeCollector& c, const std::string& id, const std::string& title, double min_m, double t_min,
                   const std::string& min_where, double margin) {
  CheckResult r;
  r.id = id;
  r.title = title;
  r.limit_source = "clearance margin " + Num(margin) + " m (docs/validation.md)";
  r.violations = c.Finish(&r.violation_count, DescribePenetration);
  r.passed = r.violations.empty();
  const std::string smallest = min_m > 1e299 ? "no pair closer than the sweep's 0.1 m horizon"
                                               : "smallest clearance " + Num(min_m) + " m (" + min_where +
                                                     ", t = " + Num(t_min) + " s)";
  r.summary = r.passed ? "ok, " + smallest
                       : std::to_string(r.violation_count) + " violation(s); worst: " + r.violations.front().message;
  return r;
}

}  // namespace

SweepResult SweepCollisions(const twinpick::JointTrajectory& plan, SceneGeometry& geometry, int target,
                            const GripperEvent* close, const SweepOptions& options) {
  SweepResult out;
  const ArmKinematics& kin = geometry.kinematics();
  kinematics::CollisionModel& collision = geometry.collision();
  const auto& target_shapes = geometry.objects().at(static_cast<size_t>(target)).shapes;
  // The grasp zone: backwards from the close knot while the TCP stays near the grasp position.
  double t_zone = 1e300, t_close = 1e300;
  if (close) {
    t_close = close->t_s;
    t_zone = close->t_s;
    for (size_t i = close->knot + 1; i-- > 0;) {
      if ((kin.TcpPose(Q(plan[i])).translation() - close->X_WT.translation()).norm() > options.grasp_zone_m) break;
      t_zone = plan[i].t_s;
    }
    out.t_grasp_zone_s = t_zone;
  }
  int exemption = 0;  // 0 none, 1 links 6-7, 2 all links
  const auto set_exemption = [&](int level) {
    if (level == exemption) return;
    for (int s : target_shapes) {
      collision.SetIgnored(s, {1, 2, 3, 4, 5, 6, 7}, false);
      if (level == 1) collision.SetIgnored(s, {6, 7}, true);
      if (level == 2) collision.SetIgnored(s, {1, 2, 3, 4, 5, 6, 7}, true);
    }
    exemption = level;
  };

  EpisodeCollector env("m"), self("m");
  std::set<std::string> env_prev, self_prev;
  double env_min = 1e300, self_min = 1e300, t_env_min = 0, t_self_min = 0;
  std::string env_min_where = "-", self_min_where = "-";
  const double threshold = std::max({options.plot_clip_m, options.clearance_margin_m, options.self_margin_m});
  ArmKinematics::Frames fa, fb, fs;
  std::vector<Eigen::Vector3d> pa, pb, ps;

  // Check one sample: every close pair, episodes, minima.
  const auto check = [&](double t, const ArmKinematics::Frames& f, double* seg_env, double* seg_self) {
    set_exemption(t < t_zone ? 0 : (t <= t_close ? 1 : 2));
    ++out.samples;
    std::set<std::string> env_now, self_now;
    for (const auto& p : collision.ClosePairs(f, threshold)) {
      const std::string where = ProxyName(kin, p.proxy) + " vs " + collision.shape_name(p.shape);
      if (p.distance_m < env_min) {
        env_min = p.distance_m;
        t_env_min = t;
        env_min_where = where;
        out.closest_environment = {t, p.distance_m, where, kin.proxies()[p.proxy].geom_name, collision.shape_name(p.shape)};
      }
      *seg_env = std::min(*seg_env, p.distance_m);
      if (p.distance_m < options.clearance_margin_m) {
        env.Add(where, t, p.distance_m, options.clearance_margin_m, options.clearance_margin_m - p.distance_m);
        env_now.insert(where);
      }
    }
    for (const auto& p : collision.CloseSelfPairs(f, threshold)) {
      const std::string where = ProxyName(kin, p.proxy_a) + " vs " + ProxyName(kin, p.proxy_b);
      if (p.distance_m < self_min) {
        self_min = p.distance_m;
        t_self_min = t;
        self_min_where = where;
        out.closest_self = {t, p.distance_m, where, kin.proxies()[p.proxy_a].geom_name, kin.proxies()[p.proxy_b].geom_name};
      }
      *seg_self = std::min(*seg_self, p.distance_m);
      if (p.distance_m < options.self_margin_m) {
        self.Add(where, t, p.distance_m, options.self_margin_m, options.self_margin_m - p.distance_m);
        self_now.insert(where);
      }
    }
    CloseGaps(env, env_prev, env_now);
    CloseGaps(self, self_prev, self_now);
  };

  // Sample each segment densely enough; the first knot once.
  kin.ComputeFrames(Q(plan[0]), &fa);
  TrackedPoints(kin, fa, &pa);
  double e0 = options.plot_clip_m, s0 = options.plot_clip_m;
  check(plan[0].t_s, fa, &e0, &s0);
  out.clearance.push_back({plan[0].t_s, std::min(e0, options.plot_clip_m), std::min(s0, options.plot_clip_m)});
  for (size_t k = 0; k + 1 < plan.size() && out.samples < options.max_samples; ++k) {
    const Vector7d qa = Q(plan[k]), qb = Q(plan[k + 1]);
    kin.ComputeFrames(qb, &fb);
    TrackedPoints(kin, fb, &pb);
    int n = std::max(1, static_cast<int>(std::ceil(MaxTravel(pa, pb) / options.max_step_m)));
    // Refine until every sub-step moves every tracked point by at most max_step_m.
    for (int attempt = 0; attempt < 6; ++attempt) {
      double worst = 0.0;
      std::vector<Eigen::Vector3d> prev = pa;
      for (int s = 1; s <= n; ++s) {
        kin.ComputeFrames(qa + (qb - qa) * (static_cast<double>(s) / n), &fs);
        TrackedPoints(kin, fs, &ps);
        worst = std::max(worst, MaxTravel(prev, ps));
        prev.swap(ps);
      }
      if (worst <= options.max_step_m || attempt == 5) {
        out.max_sample_step_m = std::max(out.max_sample_step_m, worst);
        break;
      }
      n = static_cast<int>(std::ceil(n * worst / options.max_step_m)) + 1;
    }
    double seg_env = options.plot_clip_m, seg_self = options.plot_clip_m;
    const double ta = plan[k].t_s, tb = plan[k + 1].t_s;
    for (int s = 1; s <= n; ++s) {
      const double u = static_cast<double>(s) / n;
      if (s == n) fs = fb;
      else kin.ComputeFrames(qa + (qb - qa) * u, &fs);
      check(ta + (tb - ta) * u, fs, &seg_env, &seg_self);
    }
    out.clearance.push_back({tb, std::min(seg_env, options.plot_clip_m), std::min(seg_self, options.plot_clip_m)});
    fa = fb;
    pa = pb;
  }
  set_exemption(0);
  out.environment = Finish(env, "environment", "Collisions with table, rack, obstacles and objects", env_min, t_env_min,
                           env_min_where, options.clearance_margin_m);
  out.self = Finish(self, "self", "Self-collision", self_min, t_self_min, self_min_where, options.self_margin_m);
  const std::string sampling = " [" + std::to_string(out.samples) + " samples, largest point step " +
                               Num(out.max_sample_step_m * 1000.0) + " mm]";
  out.environment.summary += sampling;
  out.self.summary += sampling;
  return out;
}

}  // namespace twinpick::planner::validation
