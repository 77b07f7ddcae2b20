#include "twin/in_hand_motion.h"

#include <algorithm>
#include <cmath>
#include <sstream>

namespace twinpick::twin {
namespace {

Eigen::Isometry3d ToIsometry(const PoseWxyz& p) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(p.p_m[0], p.p_m[1], p.p_m[2]);
  X.linear() = Eigen::Quaterniond(p.quat_wxyz[0], p.quat_wxyz[1], p.quat_wxyz[2], p.quat_wxyz[3]).normalized().toRotationMatrix();
  return X;
}

// Second difference of a position series around sample i (spacing h_s): d^2 p / dt^2, zero at the ends.
template <typename Position>
Eigen::Vector3d AccelAt(size_t i, size_t n, const Position& p, double h_s) {
  if (i == 0 || i + 1 >= n || !(h_s > 0.0)) return Eigen::Vector3d::Zero();
  return (p(i + 1) - 2.0 * p(i) + p(i - 1)) / (h_s * h_s);
}

}  // namespace

InHandMotion AnalyseInHandMotion(const mjModel& m, const CellIndex& idx, int target, const JointTrajectory& plan,
                                 const std::vector<ExecutedSample>& samples, const InHandMotionOptions& options) {
  InHandMotion out;
  if (samples.size() < 3 || target < 0 || target >= static_cast<int>(idx.object_bodies.size())) return out;
  out.analysed = true;
  // The plan's close and open times.
  double t_close = -1.0, t_open = plan.back().t_s;
  for (size_t i = 1; i < plan.size(); ++i) {
    if (t_close < 0.0 && plan[i].gripper > 0.5 && plan[i - 1].gripper <= 0.5) t_close = plan[i].t_s;
    if (t_close >= 0.0 && plan[i].gripper <= 0.5 && plan[i - 1].gripper > 0.5) {
      t_open = plan[i].t_s;
      break;
    }
  }
  if (t_close < 0.0) {
    out.mode = "never gripped";
    return out;
  }
  out.gripped = true;
  const int body = idx.object_bodies[target];
  const Eigen::Vector3d p_OCom(m.body_ipos[3 * body], m.body_ipos[3 * body + 1], m.body_ipos[3 * body + 2]);
  const double mass_kg = m.body_mass[body];
  const Eigen::Vector3d g_W(m.opt.gravity[0], m.opt.gravity[1], m.opt.gravity[2]);
  const auto X_WT = [&](size_t i) { return ToIsometry(samples[i].X_WT); };
  const auto X_WO = [&](size_t i) { return ToIsometry(samples[i].X_WO.at(static_cast<size_t>(target))); };
  const double z_start = samples.front().X_WO.at(static_cast<size_t>(target)).p_m[2];

  // Reference: the first sample after the fingers closed.
  size_t ref = 0;
  while (ref < samples.size() && samples[ref].t_s < t_close + options.close_s) ++ref;
  if (ref >= samples.size()) return out;
  out.grasp_t_s = samples[ref].t_s;
  out.release_t_s = t_open;
  const Eigen::Isometry3d X_TO_ref = X_WT(ref).inverse() * X_WO(ref);
  out.X_OT_grasp = X_TO_ref.inverse();
  const Eigen::Vector3d p_TCom = X_TO_ref * p_OCom;
  out.grasp_com_offset_m = std::hypot(p_TCom.x(), p_TCom.z());

  // Held interval [ref, release): slide, turn, onset, load.
  const double h_s = samples.size() > 1 ? samples[1].t_s - samples[0].t_s : 0.0;
  const auto p_T = [&](size_t i) -> Eigen::Vector3d { return X_WT(i).translation(); };
  const auto p_Com = [&](size_t i) -> Eigen::Vector3d { return X_WO(i) * p_OCom; };
  bool onset_is_turn = false;
  for (size_t i = ref; i < samples.size() && samples[i].t_s < t_open; ++i) {
    const Eigen::Isometry3d X_TO = X_WT(i).inverse() * X_WO(i);
    const double slide_m = (X_TO.translation() - X_TO_ref.translation()).norm();
    const double turn_deg = Eigen::AngleAxisd(X_TO.linear() * X_TO_ref.linear().transpose()).angle() * 180.0 / M_PI;
    out.max_slide_m = std::max(out.max_slide_m, slide_m);
    out.max_turn_deg = std::max(out.max_turn_deg, turn_deg);
    out.lifted |= samples[i].X_WO.at(static_cast<size_t>(target)).p_m[2] > z_start + options.lift_detect_m;
    const bool moving = slide_m > options.slide_onset_m || turn_deg > options.turn_onset_deg;
    if (out.onset_t_s < 0.0 && moving) {
      out.onset_t_s = samples[i].t_s;
      onset_is_turn = turn_deg > options.turn_onset_deg;
      out.onset_tcp_accel_m_s2 = AccelAt(i, samples.size(), p_T, h_s).norm();
      // Phase: closing, or the TCP's vertical motion in the held part.
      const double vz = i > 0 && i + 1 < samples.size() && h_s > 0 ? (p_T(i + 1).z() - p_T(i - 1).z()) / (2 * h_s) : 0.0;
      out.onset_phase = samples[i].t_s < t_close + options.close_s ? "closing"
                        : vz > options.vertical_speed_m_s        ? "lift"
                        : vz < -options.vertical_speed_m_s       ? "place descent"
                                                                 : "transfer";
    }
    // The force the hand must exert on the object, m (a - g), until it starts to move.
    if (out.onset_t_s < 0.0)
      out.load_peak_N = std::max(out.load_peak_N, mass_kg * (AccelAt(i, samples.size(), p_Com, h_s) - g_W).norm());
  }
  out.mode = !out.lifted                ? "never lifted"
             : out.onset_t_s < 0.0      ? "held until release"
             : onset_is_turn            ? "turned in hand"
                                        : "slid in hand";
  return out;
}

std::string Describe(const InHandMotion& motion, double predicted_rejection_N) {
  if (!motion.analysed) return "not analysed";
  std::ostringstream s;
  s.setf(std::ios::fixed);
  s.precision(1);
  s << motion.mode;
  if (motion.onset_t_s >= 0.0)
    s << " (" << motion.max_turn_deg << " deg, " << motion.max_slide_m * 1000.0 << " mm) from t=" << motion.onset_t_s
      << " s during " << motion.onset_phase << ", TCP " << motion.onset_tcp_accel_m_s2 << " m/s^2";
  s << "; grasp " << motion.grasp_com_offset_m * 1000.0 << " mm off the centre of mass; load " << motion.load_peak_N
    << " N";
  if (predicted_rejection_N >= 0.0) s << " vs predicted rejection " << predicted_rejection_N << " N";
  return s.str();
}

}  // namespace twinpick::twin
