// Time parametrisation of joint paths: one arc-length curve per call, trapezoidal speed along
// it within per-joint velocity and acceleration limits, sampled at a fixed knot period.
#include <algorithm>
#include <cmath>
#include <limits>
#include <string>
#include <vector>

#include "planner/motion/pick_place_motion.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

// Share of a joint's acceleration limit given to the tangential (speed-change) part; the rest
// (minus a safety slack) goes to the direction changes at waypoints.
constexpr double kTangentialShare = 0.70;
constexpr double kCornerShare = 0.25;
constexpr double kDwellKnotPeriodS = 0.02;
constexpr double kTiny = 1e-12;

// One straight piece of the path with its speed profile.
struct Piece {
  Vector7d q0, u;            // start [rad], unit direction (Euclidean in joint space)
  double length = 0.0;       // [rad]
  double v_cap = 0.0;        // path-speed limit on this piece [rad/s]
  double a_cap = 0.0;        // path-acceleration limit [rad/s^2]
  double v_in = 0.0, v_out = 0.0, v_peak = 0.0;
  double t_acc = 0.0, t_cruise = 0.0, t_dec = 0.0;
  double duration() const { return t_acc + t_cruise + t_dec; }
  // Arc length travelled after time t within the piece.
  double Distance(double t) const {
    if (t <= t_acc) return v_in * t + 0.5 * a_cap * t * t;
    const double s_acc = v_in * t_acc + 0.5 * a_cap * t_acc * t_acc;
    if (t <= t_acc + t_cruise) return s_acc + v_peak * (t - t_acc);
    const double td = std::min(t - t_acc - t_cruise, t_dec);
    return std::min(length, s_acc + v_peak * t_cruise + v_peak * td - 0.5 * a_cap * td * td);
  }
};

void CheckLimits(const TimingOptions& timing) {
  for (int j = 0; j < 7; ++j) {
    if (!(timing.v_max_rad_s[j] > 0.0) || !std::isfinite(timing.v_max_rad_s[j]))
      throw twinpick::InputError("timing options", "v_max_rad_s[" + std::to_string(j) + "]", "must be finite and > 0");
    if (!(timing.a_max_rad_s2[j] > 0.0) || !std::isfinite(timing.a_max_rad_s2[j]))
      throw twinpick::InputError("timing options", "a_max_rad_s2[" + std::to_string(j) + "]", "must be finite and > 0");
  }
  if (!(timing.knot_period_s > 1e-4 && timing.knot_period_s <= 1.0))
    throw twinpick::InputError("timing options", "knot_period_s", "must be in (0.0001, 1] s");
}

twinpick::TrajectoryPoint Knot(double t_s, const Vector7d& q, double gripper) {
  twinpick::TrajectoryPoint p;
  p.t_s = t_s;
  for (int j = 0; j < 7; ++j) p.q_rad[j] = q[j];
  p.gripper = gripper;
  return p;
}

}  // namespace

TimingOptions::TimingOptions() {
  v_max_rad_s << 2.175, 2.175, 2.175, 2.175, 2.61, 2.61, 2.61;
  v_max_rad_s *= 0.5;
  a_max_rad_s2.setConstant(2.0);
}

void AppendTimedPath(const std::vector<Vector7d>& q_path, double gripper, const TimingOptions& timing,
                     twinpick::JointTrajectory* out) {
  CheckLimits(timing);
  if (out == nullptr) throw twinpick::InputError("timed path", "out", "must not be null");
  if (q_path.empty()) throw twinpick::InputError("timed path", "q_path", "must hold at least one configuration");
  if (!(gripper >= 0.0 && gripper <= 1.0)) throw twinpick::InputError("timed path", "gripper", "must be in [0, 1]");
  for (const auto& q : q_path)
    if (!q.allFinite()) throw twinpick::InputError("timed path", "q_path", "holds a non-finite value");

  // Continuity with what is already in out; the first knot when out is empty.
  double t0 = 0.0;
  if (!out->empty()) {
    const auto& last = out->back();
    double gap = 0.0;
    for (int j = 0; j < 7; ++j) gap = std::max(gap, std::abs(last.q_rad[j] - q_path.front()[j]));
    if (gap > 1e-6)
      throw twinpick::InputError("timed path", "q_path[0]", "must equal the trajectory's last knot (off by " +
                                                            std::to_string(gap) + " rad)");
    t0 = last.t_s;
  } else {
    out->push_back(Knot(0.0, q_path.front(), gripper));
  }

  // Straight pieces between distinct waypoints, with their speed and acceleration caps.
  std::vector<Piece> pieces;
  Vector7d q_prev = q_path.front();
  for (size_t i = 1; i < q_path.size(); ++i) {
    const Vector7d dq = q_path[i] - q_prev;
    const double length = dq.norm();
    if (length < 1e-9) continue;
    Piece p;
    p.q0 = q_prev;
    q_prev = q_path[i];
    p.u = dq / length;
    p.length = length;
    p.v_cap = std::numeric_limits<double>::infinity();
    p.a_cap = std::numeric_limits<double>::infinity();
    for (int j = 0; j < 7; ++j) {
      const double uj = std::abs(p.u[j]);
      if (uj < kTiny) continue;
      p.v_cap = std::min(p.v_cap, timing.v_max_rad_s[j] / uj);
      p.a_cap = std::min(p.a_cap, kTangentialShare * timing.a_max_rad_s2[j] / uj);
    }
    pieces.push_back(p);
  }
  if (pieces.empty()) return;  // a single configuration: nothing to move

  // Speed limits at the waypoints: rest at both ends; at interior waypoints the direction change
  // du must keep sdot*|du_j|*max(1/T, sdot/L) within the corner share of a_max_j (a corner passed
  // between two knots, or a smooth curve with several waypoints per knot interval).
  const size_t n = pieces.size();
  const double T = timing.knot_period_s;
  std::vector<double> v_vertex(n + 1, 0.0);
  for (size_t i = 1; i < n; ++i) {
    const Vector7d du = pieces[i].u - pieces[i - 1].u;
    const double L = std::min(pieces[i - 1].length, pieces[i].length);
    double v = std::min(pieces[i - 1].v_cap, pieces[i].v_cap);
    for (int j = 0; j < 7; ++j) {
      const double duj = std::abs(du[j]);
      if (duj < kTiny) continue;
      const double budget = kCornerShare * timing.a_max_rad_s2[j];
      v = std::min({v, budget * T / duj, std::sqrt(budget * L / duj)});
    }
    v_vertex[i] = v;
  }
  // Forward and backward passes: reachable with the pieces' acceleration caps.
  for (size_t i = 0; i < n; ++i)
    v_vertex[i + 1] = std::min(v_vertex[i + 1], std::sqrt(v_vertex[i] * v_vertex[i] + 2.0 * pieces[i].a_cap * pieces[i].length));
  for (size_t i = n; i-- > 0;)
    v_vertex[i] = std::min(v_vertex[i], std::sqrt(v_vertex[i + 1] * v_vertex[i + 1] + 2.0 * pieces[i].a_cap * pieces[i].length));

  // Trapezoid (or triangle) per piece between its entry and exit speeds.
  double total_s = 0.0;
  for (size_t i = 0; i < n; ++i) {
    Piece& p = pieces[i];
    p.v_in = v_vertex[i];
    p.v_out = v_vertex[i + 1];
    const double a = p.a_cap;
    p.v_peak = std::min(p.v_cap, std::sqrt(std::max(0.0, (2.0 * a * p.length + p.v_in * p.v_in + p.v_out * p.v_out) / 2.0)));
    p.v_peak = std::max({p.v_peak, p.v_in, p.v_out});
    const double d_acc = (p.v_peak * p.v_peak - p.v_in * p.v_in) / (2.0 * a);
    const double d_dec = (p.v_peak * p.v_peak - p.v_out * p.v_out) / (2.0 * a);
    p.t_acc = (p.v_peak - p.v_in) / a;
    p.t_dec = (p.v_peak - p.v_out) / a;
    p.t_cruise = std::max(0.0, p.length - d_acc - d_dec) / p.v_peak;
    total_s += p.duration();
  }

  // Knots every period: stretch the profile to a whole number of periods (slower, never faster).
  const int num_knots = std::max(1, static_cast<int>(std::ceil(total_s / T - 1e-9)));
  const double stretch = num_knots * T / total_s;
  size_t piece = 0;
  double piece_start_s = 0.0;  // profile time at which `piece` starts
  for (int k = 1; k <= num_knots; ++k) {
    const double t_profile = (k == num_knots) ? total_s : k * T / stretch;
    while (piece + 1 < n && t_profile > piece_start_s + pieces[piece].duration()) {
      piece_start_s += pieces[piece].duration();
      ++piece;
    }
    const Piece& p = pieces[piece];
    const double s = (k == num_knots) ? p.length : std::clamp(p.Distance(t_profile - piece_start_s), 0.0, p.length);
    const Vector7d q = (k == num_knots) ? q_path.back() : Vector7d(p.q0 + p.u * s);
    out->push_back(Knot(t0 + k * T, q, gripper));
  }
}

void AppendDwell(double duration_s, double gripper, twinpick::JointTrajectory* out) {
  if (out == nullptr || out->empty()) throw twinpick::InputError("dwell", "out", "must hold at least one knot");
  if (!(duration_s > 0.0 && duration_s < 3600.0)) throw twinpick::InputError("dwell", "duration_s", "must be in (0, 3600) s");
  if (!(gripper >= 0.0 && gripper <= 1.0)) throw twinpick::InputError("dwell", "gripper", "must be in [0, 1]");
  // Knots every 20 ms holding the last configuration; the new command applies from the first.
  const twinpick::TrajectoryPoint last = out->back();
  const int n = std::max(1, static_cast<int>(std::ceil(duration_s / kDwellKnotPeriodS - 1e-9)));
  for (int k = 1; k <= n; ++k) {
    twinpick::TrajectoryPoint p = last;
    p.t_s = last.t_s + duration_s * k / n;
    p.gripper = gripper;
    out->push_back(p);
  }
}

}  // namespace twinpick::planner::motion
