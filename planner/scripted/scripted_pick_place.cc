#include "planner/scripted/scripted_pick_place.h"

#include <chrono>
#include <cmath>
#include <vector>

#include <Eigen/Geometry>

#include "planner/scripted/tcp_ik.h"
#include "twin/cell_names.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"

namespace twinpick::planner {
namespace {

using Clock = std::chrono::steady_clock;
using Q = std::array<double, 7>;

// One motion segment: dense joint waypoints traversed with a quintic time scaling.
struct Segment {
  std::vector<Q> waypoints;  // >= 1; a single waypoint is a dwell
  double gripper = 0.0;      // command held during the segment
  double duration_s = 0.0;
};

double Quintic(double s) { return s * s * s * (10.0 - 15.0 * s + 6.0 * s * s); }

// World-frame vertices of every drawn mesh/primitive geom of a body (meshes: all vertices; other
// geoms: their bounding-box corners).
std::vector<Eigen::Vector3d> BodyVerticesW(const mjModel& m, const mjData& d, int body) {
  std::vector<Eigen::Vector3d> out;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] != body || m.geom_group[g] == twin::names::kCollisionOnlyGroup) continue;
    const Eigen::Vector3d p(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
    const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.geom_xmat + 9 * g);
    if (m.geom_type[g] == mjGEOM_MESH) {
      const int mesh = m.geom_dataid[g];
      for (int v = 0; v < m.mesh_vertnum[mesh]; ++v) {
        const float* x = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + v);
        out.push_back(p + R * Eigen::Vector3d(x[0], x[1], x[2]));
      }
    } else {
      const Eigen::Vector3d h(m.geom_rbound[g], m.geom_rbound[g], m.geom_rbound[g]);
      for (int c = 0; c < 8; ++c)
        out.push_back(p + R * Eigen::Vector3d((c & 1 ? 1 : -1) * h.x(), (c & 2 ? 1 : -1) * h.y(), (c & 4 ? 1 : -1) * h.z()));
    }
  }
  return out;
}

// Top-down hand orientation: TCP z down, closing axis y at yaw psi.
Eigen::Matrix3d TopDownRotation(double psi) {
  const Eigen::Vector3d z(0, 0, -1), y(std::cos(psi), std::sin(psi), 0);
  Eigen::Matrix3d R;
  R.col(0) = y.cross(z);
  R.col(1) = y;
  R.col(2) = z;
  return R;
}

// Yaw of the hand's closing axis at configuration q.
double HandYaw(const mjModel& m, mjData& scratch, const twin::CellIndex& idx, const Q& q) {
  const Eigen::Vector3d y = TcpPose(m, scratch, idx, q).linear().col(1);
  return std::atan2(y.y(), y.x());
}

double WrapPi(double a) { return std::atan2(std::sin(a), std::cos(a)); }

}  // namespace

void ScriptedPlanOptions::Validate() const {
  const auto positive = [](double v, const char* field) {
    if (!(v > 0.0 && v < 100.0)) throw twinpick::InputError("scripted planner options", field, "must be in (0, 100)");
  };
  positive(joint_speed_rad_s, "joint_speed_rad_s");
  positive(tcp_speed_m_s, "tcp_speed_m_s");
  positive(cartesian_step_m, "cartesian_step_m");
  positive(knot_period_s, "knot_period_s");
  positive(pregrasp_height_m, "pregrasp_height_m");
  positive(lift_height_m, "lift_height_m");
  positive(close_dwell_s, "close_dwell_s");
  positive(open_dwell_s, "open_dwell_s");
  positive(max_object_width_m, "max_object_width_m");
}

std::array<double, 7> ReadyConfiguration() { return twin::kReadyPoseRad; }

ScriptedPlanResult PlanScriptedPickPlace(const mjModel& m, const mjData& d, const twin::CellIndex& idx,
                                         int target_object, const Eigen::Vector3d& place_target_W_m,
                                         const ScriptedPlanOptions& options) {
  options.Validate();
  const auto t_start = Clock::now();
  ScriptedPlanResult result;
  if (target_object < 0 || target_object >= static_cast<int>(idx.object_bodies.size()))
    throw twinpick::InputError("plan", "target_object", "must index one of the scene's objects");
  twin::DataPtr scratch(mj_copyData(nullptr, &m, &d));

  // Target shape in the world: base, top, and the narrowest horizontal direction near the top.
  const auto verts = BodyVerticesW(m, d, idx.object_bodies[target_object]);
  double z_base = 1e9, z_top = -1e9;
  for (const auto& v : verts) { z_base = std::min(z_base, v.z()); z_top = std::max(z_top, v.z()); }
  const double tcp_above_base = std::max(options.min_tcp_above_base_m, z_top - z_base - options.grasp_below_top_m);
  const double z_grasp = z_base + tcp_above_base;
  double best_width = 1e9, best_psi = 0.0;
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (int k = 0; k < 90; ++k) {
    const double psi = M_PI * k / 90.0;
    const Eigen::Vector2d u(std::cos(psi), std::sin(psi)), w(-u.y(), u.x());
    double umin = 1e9, umax = -1e9, wmin = 1e9, wmax = -1e9;
    for (const auto& v : verts) {
      if (v.z() < z_grasp - 0.02) continue;
      umin = std::min(umin, u.dot(v.head<2>())); umax = std::max(umax, u.dot(v.head<2>()));
      wmin = std::min(wmin, w.dot(v.head<2>())); wmax = std::max(wmax, w.dot(v.head<2>()));
    }
    if (umax - umin < best_width) {
      best_width = umax - umin;
      best_psi = psi;
      centre = 0.5 * (umin + umax) * u + 0.5 * (wmin + wmax) * w;
    }
  }
  result.grasp_width_m = best_width;
  if (best_width > options.max_object_width_m) {
    result.message = "target is " + std::to_string(best_width * 1000) + " mm wide at the grasp, more than the gripper's " +
                     std::to_string(options.max_object_width_m * 1000) + " mm";
    return result;
  }

  // Hand yaw: of the two equivalent yaws, the one closest to the ready pose's (less wrist travel).
  const Q q_ready = ReadyConfiguration();
  const double yaw_ready = HandYaw(m, *scratch, idx, q_ready);
  const auto closest_yaw = [&](double psi) {
    return std::abs(WrapPi(psi - yaw_ready)) <= M_PI / 2 ? psi : WrapPi(psi + M_PI);
  };
  const double psi_pick = closest_yaw(best_psi);
  const double psi_place = closest_yaw(yaw_ready);  // any yaw is allowed on the rack
  const Eigen::Vector3d p_grasp(centre.x(), centre.y(), z_grasp);
  const Eigen::Vector3d p_place = place_target_W_m + Eigen::Vector3d(0, 0, tcp_above_base + options.place_clearance_m);

  // IK along a vertical line from p_from to p_to at the given yaw, seeded from q_seed.
  std::string failure;
  const auto vertical = [&](const Eigen::Vector3d& p_from, const Eigen::Vector3d& p_to, double psi, const Q& q_seed) {
    std::vector<Q> qs;
    const int n = std::max(1, static_cast<int>(std::ceil((p_to - p_from).norm() / options.cartesian_step_m)));
    Q q = q_seed;
    for (int i = 0; i <= n; ++i) {
      const Eigen::Vector3d p = p_from + (p_to - p_from) * (static_cast<double>(i) / n);
      const TcpIkResult ik = SolveTcpIk(m, *scratch, idx, p, TopDownRotation(psi), q);
      if (!ik.converged && failure.empty()) {
        failure = "IK failed at TCP (" + std::to_string(p.x()) + ", " + std::to_string(p.y()) + ", " +
                  std::to_string(p.z()) + ") m: residual " + std::to_string(ik.position_error_m * 1000) + " mm";
      }
      q = ik.q_rad;
      qs.push_back(q);
    }
    return qs;
  };
  const auto t_ik0 = Clock::now();
  const Eigen::Vector3d up_pick(0, 0, options.pregrasp_height_m), lift(0, 0, options.lift_height_m);
  const auto descend_pick = vertical(p_grasp + up_pick, p_grasp, psi_pick, q_ready);
  const auto lift_pick = vertical(p_grasp, p_grasp + lift, psi_pick, descend_pick.back());
  const auto descend_place = vertical(p_place + up_pick, p_place, psi_place, lift_pick.back());
  const auto retreat = vertical(p_place, p_place + up_pick, psi_place, descend_place.back());
  result.timings_s["ik"] = std::chrono::duration<double>(Clock::now() - t_ik0).count();
  if (!failure.empty()) {
    result.message = failure;
    return result;
  }

  // Segments: ready -> pregrasp -> grasp, close, lift, transfer, place, open, retreat, ready.
  std::vector<Segment> segs;
  segs.push_back({{q_ready, descend_pick.front()}, 0.0, 0.0});
  segs.push_back({descend_pick, 0.0, 0.0});
  segs.push_back({{descend_pick.back()}, 1.0, options.close_dwell_s});
  segs.push_back({lift_pick, 1.0, 0.0});
  segs.push_back({{lift_pick.back(), descend_place.front()}, 1.0, 0.0});
  segs.push_back({descend_place, 1.0, 0.0});
  segs.push_back({{descend_place.back()}, 0.0, options.open_dwell_s});
  segs.push_back({retreat, 0.0, 0.0});
  segs.push_back({{retreat.back(), q_ready}, 0.0, 0.0});

  // Durations: the joint-speed bound, and on straight segments the TCP-speed bound too
  // (a quintic's peak speed is 1.875 x its mean).
  for (auto& s : segs) {
    if (s.waypoints.size() < 2) continue;
    double joint_path = 0.0;
    for (int j = 0; j < 7; ++j) {
      double pj = 0.0;
      for (size_t i = 1; i < s.waypoints.size(); ++i) pj += std::abs(s.waypoints[i][j] - s.waypoints[i - 1][j]);
      joint_path = std::max(joint_path, pj);
    }
    const double tcp_path = (TcpPose(m, *scratch, idx, s.waypoints.back()).translation() -
                             TcpPose(m, *scratch, idx, s.waypoints.front()).translation()).norm();
    const bool straight = s.waypoints.size() > 2;  // Cartesian segment (transfers have 2 waypoints)
    s.duration_s = std::max({0.5, 1.875 * joint_path / options.joint_speed_rad_s,
                             straight ? 1.875 * tcp_path / options.tcp_speed_m_s : 0.0});
  }

  // Knots: each segment sampled at the knot period along its waypoints with quintic timing.
  double t0 = 0.0;
  for (const auto& s : segs) {
    const int n = std::max(1, static_cast<int>(std::ceil(s.duration_s / options.knot_period_s)));
    for (int i = (result.plan.empty() ? 0 : 1); i <= n; ++i) {
      const double tau = static_cast<double>(i) / n;
      const double u = Quintic(tau) * static_cast<double>(s.waypoints.size() - 1);
      const size_t a = std::min(static_cast<size_t>(u), s.waypoints.size() - 1);
      const size_t b = std::min(a + 1, s.waypoints.size() - 1);
      const double f = u - static_cast<double>(a);
      twinpick::TrajectoryPoint p;
      p.t_s = t0 + tau * s.duration_s;
      for (int j = 0; j < 7; ++j) p.q_rad[j] = s.waypoints[a][j] + f * (s.waypoints[b][j] - s.waypoints[a][j]);
      p.gripper = s.gripper;
      result.plan.push_back(p);
    }
    t0 += s.duration_s;
  }
  result.ok = true;
  result.message = "scripted top-down pick at yaw " + std::to_string(psi_pick * 180 / M_PI) + " deg, width " +
                   std::to_string(best_width * 1000) + " mm";
  result.timings_s["total"] = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}

}  // namespace twinpick::planner
