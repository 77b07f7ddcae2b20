#include "planner/diffik/limits.h"

#include <algorithm>
#include <array>

namespace twinpick::planner::diffik {
namespace {

// gain (d - d_min); a pair already inside the margin may not get closer (0): dq = 0 then
// satisfies every row, so the step QP stays feasible (pairs whose distance does not depend on
// q to first order, e.g. the elbow capsules, would otherwise make it infeasible).
constexpr double kMinRowNorm = 1e-9;  // [m/rad]

double RowBound(const DiffIkOptions& options, double distance_m) {
  return options.collision_gain * std::max(0.0, distance_m - options.collision_margin_m);
}

}  // namespace

void JointStepBounds(const kinematics::ArmKinematics& kin, const Vector7d& q_rad, double max_joint_step_rad,
                     Vector7d* lb_rad, Vector7d* ub_rad) {
  for (int j = 0; j < 7; ++j) {
    double lo = std::max(kin.q_min_rad()[j] - q_rad[j], -max_joint_step_rad);
    double hi = std::min(kin.q_max_rad()[j] - q_rad[j], max_joint_step_rad);
    // Outside the range: the velocity limit decides how fast it comes back.
    if (lo > hi) {
      if (q_rad[j] > kin.q_max_rad()[j]) hi = lo;
      else lo = hi;
    }
    (*lb_rad)[j] = lo;
    (*ub_rad)[j] = hi;
  }
}

CollisionRows BuildCollisionRows(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                                 const kinematics::ArmKinematics::Frames& frames, const DiffIkOptions& options,
                                 double threshold_m, double query_threshold_m) {
  const double query_m = std::max(threshold_m, query_threshold_m);
  std::vector<kinematics::ProximityPair> env;
  std::vector<kinematics::SelfPair> self;
  collision.CloseEnvAndSelfPairs(frames, query_m, &env, options.self_collision ? &self : nullptr);
  CollisionRows r;
  r.G.resize(static_cast<int>(env.size() + self.size()), 7);
  r.h.resize(r.G.rows());
  const auto& proxies = kin.proxies();
  int row = 0;
  // A row whose distance does not change with q (a proxy on the base, a link turning about
  // its own axis) is always met (its bound is >= 0): left out, it would only be degenerate.
  int source = 0;
  auto add = [&](const Eigen::Matrix<double, 1, 7>& G, double distance_m) {
    r.min_distance_m = std::min(r.min_distance_m, distance_m);
    ++source;
    if (G.norm() < kMinRowNorm) return;
    r.pair.push_back(source - 1);
    r.G.row(row) = G;
    r.h[row] = RowBound(options, distance_m);
    ++row;
  };
  // A pair between threshold_m and query_m only bounds the distance: no row.
  auto beyond = [&](double distance_m) {
    if (distance_m < threshold_m) return false;
    r.min_distance_m = std::min(r.min_distance_m, distance_m);
    ++source;
    return true;
  };
  // Robot-environment pairs: d_dot = n^T v_robot.
  for (const auto& p : env) {
    if (beyond(p.distance_m)) continue;
    const int link = proxies[p.proxy].link;
    add(-p.normal_W.transpose() * kin.PointJacobian(frames, link, p.p_robot_W), p.distance_m);
  }
  // Self pairs: d_dot = n^T (v_a - v_b), n from b to a.
  for (const auto& p : self) {
    if (beyond(p.distance_m)) continue;
    const int la = proxies[p.proxy_a].link, lb = proxies[p.proxy_b].link;
    add(-p.normal_W.transpose() * (kin.PointJacobian(frames, la, p.p_a_W) - kin.PointJacobian(frames, lb, p.p_b_W)),
        p.distance_m);
  }
  r.G.conservativeResize(row, 7);
  r.h.conservativeResize(row);
  return r;
}

double MaxProxyDisplacementM(const kinematics::ArmKinematics& kin, const kinematics::ArmKinematics::Frames& frames,
                             const Vector7d& dq_rad) {
  // The step's displacement field per link: joints 1..l move link l rigidly, so a point p on it
  // moves by w_l x p + c_l with w_l = sum_i dq_i axis_i, c_l = -sum_i dq_i axis_i x origin_i
  // (i < l); the same numbers as the point Jacobians times dq, without building them.
  std::array<Eigen::Vector3d, 8> w_rad, c_m;
  w_rad[0].setZero();
  c_m[0].setZero();
  for (int i = 0; i < 7; ++i) {
    w_rad[i + 1] = w_rad[i] + dq_rad[i] * frames.axis_W[i];
    c_m[i + 1] = c_m[i] - dq_rad[i] * frames.axis_W[i].cross(frames.origin_W[i]);
  }
  // Segment points move at most as fast as an end point, surface points add radius * |w|.
  double worst = 0.0;
  for (const auto& c : kin.proxies()) {
    const Eigen::Isometry3d& X = frames.X_WL[c.link];
    const Eigen::Vector3d a_W = X * c.a_L, b_W = X * c.b_L;
    const Eigen::Vector3d& w = w_rad[c.link];
    const double va = (w.cross(a_W) + c_m[c.link]).norm(), vb = (w.cross(b_W) + c_m[c.link]).norm();
    worst = std::max(worst, std::max(va, vb) + c.radius_m * w.norm());
  }
  return worst;
}

}  // namespace twinpick::planner::diffik
