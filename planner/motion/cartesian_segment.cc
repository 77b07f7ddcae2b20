// Straight Cartesian segments of the TCP: waypoints linear in position and slerped in rotation,
// each solved by differential IK from the previous configuration (collision limit active),
// then checked for tracking error, joint jumps and collisions.
#include <algorithm>
#include <cmath>
#include <sstream>
#include <string>

#include "planner/motion/pick_place_motion.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  return Eigen::AngleAxisd(R_a.transpose() * R_b).angle();
}

void CheckOptions(const CartesianOptions& o) {
  const auto check = [](bool ok, const char* field, const char* range) {
    if (!ok) throw twinpick::InputError("cartesian options", field, range);
  };
  check(o.max_spacing_m > 1e-4 && o.max_spacing_m <= 0.1, "max_spacing_m", "must be in (0.0001, 0.1] m");
  check(o.position_tol_m > 0.0 && o.position_tol_m <= 0.05, "position_tol_m", "must be in (0, 0.05] m");
  check(o.rotation_tol_rad > 0.0 && o.rotation_tol_rad <= 0.5, "rotation_tol_rad", "must be in (0, 0.5] rad");
  check(o.max_rotation_step_rad > 1e-4 && o.max_rotation_step_rad <= 0.5, "max_rotation_step_rad",
        "must be in (0.0001, 0.5] rad");
  check(o.max_joint_jump_rad > 0.0 && o.max_joint_jump_rad <= 3.0, "max_joint_jump_rad", "must be in (0, 3] rad");
  std::string why;
  if (!o.diffik.IsValid(&why)) throw twinpick::InputError("cartesian options", "diffik", why);
}

std::string Fixed(double v, int digits) {
  std::ostringstream s;
  s.precision(digits);
  s << std::fixed << v;
  return s.str();
}

}  // namespace

CartesianResult TrackStraightSegment(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel* collision,
                                     const Vector7d& q_start, const Eigen::Isometry3d& X_W_end,
                                     const CartesianOptions& options) {
  CheckOptions(options);
  if (!q_start.allFinite() || !X_W_end.matrix().allFinite())
    throw twinpick::InputError("cartesian segment", "q_start/X_W_end", "must be finite");
  CartesianResult result;
  result.q_path.push_back(q_start);

  // Waypoints: spacing <= max_spacing_m along the line and <= max_rotation_step_rad of rotation.
  const Eigen::Isometry3d X_W_start = kin.TcpPose(q_start);
  const Eigen::Vector3d p0 = X_W_start.translation(), p1 = X_W_end.translation();
  const Eigen::Quaterniond r0(X_W_start.linear()), r1(Eigen::Quaterniond(X_W_end.linear()).normalized());
  const double length_m = (p1 - p0).norm();
  const double angle_rad = RotationAngle(X_W_start.linear(), X_W_end.linear());
  const int n = std::max({1, static_cast<int>(std::ceil(length_m / options.max_spacing_m - 1e-9)),
                          static_cast<int>(std::ceil(angle_rad / options.max_rotation_step_rad - 1e-9))});

  // IK per waypoint, seeded (and posture-pulled) from the previous configuration; it iterates
  // to a tenth of the check tolerances.
  const double ik_position_tol = 0.1 * options.position_tol_m, ik_rotation_tol = 0.1 * options.rotation_tol_rad;
  Vector7d q = q_start;
  for (int i = 1; i <= n; ++i) {
    const double f = static_cast<double>(i) / n;
    Eigen::Isometry3d X_W_i = Eigen::Isometry3d::Identity();
    X_W_i.translation() = p0 + f * (p1 - p0);
    X_W_i.linear() = r0.slerp(f, r1).toRotationMatrix();
    const diffik::IkResult ik = diffik::SolvePoseIk(kin, collision, q, X_W_i, options.diffik, ik_position_tol, ik_rotation_tol);
    const std::string where = "waypoint " + std::to_string(i) + "/" + std::to_string(n);

    // Tracking error against the straight line.
    const Eigen::Isometry3d X_WT = kin.TcpPose(ik.q_rad);
    const double e_p = (X_WT.translation() - X_W_i.translation()).norm();
    const double e_r = RotationAngle(X_WT.linear(), X_W_i.linear());
    result.max_position_error_m = std::max(result.max_position_error_m, e_p);
    result.max_rotation_error_rad = std::max(result.max_rotation_error_rad, e_r);
    if (e_p > options.position_tol_m || e_r > options.rotation_tol_rad) {
      result.message = where + ": TCP error " + Fixed(e_p * 1000, 2) + " mm / " + Fixed(e_r * 180 / M_PI, 2) +
                       " deg exceeds " + Fixed(options.position_tol_m * 1000, 2) + " mm / " +
                       Fixed(options.rotation_tol_rad * 180 / M_PI, 2) + " deg (IK: " + ik.message + ")";
      return result;
    }
    // Consecutive configurations must not jump (another IK branch).
    const double jump = (ik.q_rad - q).cwiseAbs().maxCoeff();
    if (jump > options.max_joint_jump_rad) {
      Eigen::Index joint = 0;
      (ik.q_rad - q).cwiseAbs().maxCoeff(&joint);
      result.message = where + ": IK branch jump, joint " + std::to_string(joint + 1) + " moved " + Fixed(jump, 3) +
                       " rad (limit " + Fixed(options.max_joint_jump_rad, 3) + ")";
      return result;
    }
    // No penetration (the collision limit keeps the margin where it can).
    if (collision != nullptr) {
      kinematics::ArmKinematics::Frames frames;
      kin.ComputeFrames(ik.q_rad, &frames);
      if (collision->InCollision(frames, 0.0)) {
        result.message = where + ": in collision: " + DescribeCollision(kin, *collision, ik.q_rad, 0.0);
        return result;
      }
    }
    q = ik.q_rad;
    result.q_path.push_back(q);
  }
  result.ok = true;
  result.message = std::to_string(n) + " waypoints over " + Fixed(length_m * 1000, 1) + " mm, max error " +
                   Fixed(result.max_position_error_m * 1000, 3) + " mm / " +
                   Fixed(result.max_rotation_error_rad * 180 / M_PI, 3) + " deg";
  return result;
}

}  // namespace twinpick::planner::motion
