// Time parametrisation: knots within the velocity and acceleration limits (finite differences),
// strictly increasing times, through every waypoint, at rest at both ends; dense smooth paths
// without stopping, sharp corners almost at rest; dwells and appending.
#include <gtest/gtest.h>

#include <cmath>
#include <random>
#include <vector>

#include "planner/motion/pick_place_motion.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

Vector7d Q(const twinpick::TrajectoryPoint& p) { return Eigen::Map<const Vector7d>(p.q_rad.data()); }

// Largest ratio of finite-difference joint velocity / acceleration to its limit over the knots
// from index `from` (rest assumed before the first and after the last knot).
struct KnotStats {
  double max_v_ratio = 0.0, max_a_ratio = 0.0;
  double first_speed = 0.0, last_speed = 0.0;  // FD speed [rad/s] of the first and last interval
  bool times_increase = true;
};
KnotStats Stats(const twinpick::JointTrajectory& traj, const TimingOptions& timing, size_t from = 0) {
  KnotStats s;
  std::vector<Vector7d> v;
  for (size_t k = from; k + 1 < traj.size(); ++k) {
    const double dt = traj[k + 1].t_s - traj[k].t_s;
    if (!(dt > 0.0)) s.times_increase = false;
    v.push_back((Q(traj[k + 1]) - Q(traj[k])) / dt);
  }
  for (size_t k = 0; k < v.size(); ++k) {
    s.max_v_ratio = std::max(s.max_v_ratio, v[k].cwiseQuotient(timing.v_max_rad_s).cwiseAbs().maxCoeff());
    const Vector7d v_prev = k == 0 ? Vector7d::Zero() : v[k - 1];
    const Vector7d a = (v[k] - v_prev) / timing.knot_period_s;
    s.max_a_ratio = std::max(s.max_a_ratio, a.cwiseQuotient(timing.a_max_rad_s2).cwiseAbs().maxCoeff());
  }
  const Vector7d a_end = -v.back() / timing.knot_period_s;
  s.max_a_ratio = std::max(s.max_a_ratio, a_end.cwiseQuotient(timing.a_max_rad_s2).cwiseAbs().maxCoeff());
  s.first_speed = v.front().norm();
  s.last_speed = v.back().norm();
  return s;
}

// Distance from q to the polyline through the knots.
double DistanceToKnots(const twinpick::JointTrajectory& traj, const Vector7d& q) {
  double best = 1e9;
  for (size_t k = 0; k + 1 < traj.size(); ++k) {
    const Vector7d a = Q(traj[k]), b = Q(traj[k + 1]);
    const double len2 = (b - a).squaredNorm();
    const double f = len2 > 0 ? std::clamp((q - a).dot(b - a) / len2, 0.0, 1.0) : 0.0;
    best = std::min(best, (a + f * (b - a) - q).norm());
  }
  return best;
}

void ExpectWithinLimits(const twinpick::JointTrajectory& traj, const TimingOptions& timing, const std::vector<Vector7d>& path) {
  const KnotStats s = Stats(traj, timing);
  EXPECT_TRUE(s.times_increase);
  EXPECT_LE(s.max_v_ratio, 1.0 + 1e-6);
  EXPECT_LE(s.max_a_ratio, 1.05);
  // At rest at both ends: the first and last intervals move no faster than a_max * T.
  EXPECT_LE(s.first_speed, timing.a_max_rad_s2.maxCoeff() * timing.knot_period_s * 1.01);
  EXPECT_LE(s.last_speed, timing.a_max_rad_s2.maxCoeff() * timing.knot_period_s * 1.01);
  for (size_t i = 0; i < path.size(); ++i) EXPECT_LT(DistanceToKnots(traj, path[i]), 1e-3) << "waypoint " << i;
  for (int j = 0; j < 7; ++j) {
    EXPECT_DOUBLE_EQ(traj.front().q_rad[j], path.front()[j]);
    EXPECT_DOUBLE_EQ(traj.back().q_rad[j], path.back()[j]);
  }
}

Vector7d Ready() {
  Vector7d q;
  q << 0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785;
  return q;
}

// A dense smooth curve (an arc in joint space, 5 mrad spacing) like a tracked Cartesian segment.
std::vector<Vector7d> DenseArc(int n, double step_rad) {
  std::vector<Vector7d> path;
  Vector7d dir1, dir2;
  dir1 << 1, 0.5, -0.3, 0.8, 0.2, -0.6, 1.0;
  dir2 << -0.2, 0.7, 0.4, -0.3, 0.9, 0.1, -0.5;
  dir1.normalize();
  dir2 = (dir2 - dir2.dot(dir1) * dir1).normalized();
  const double radius = n * step_rad / 1.5;  // 1.5 rad of arc in all
  for (int i = 0; i <= n; ++i) {
    const double phi = 1.5 * i / n;
    path.push_back(Ready() + radius * (std::sin(phi) * dir1 + (1 - std::cos(phi)) * dir2));
  }
  return path;
}

TEST(TimeParametrization, DefaultsAreHalfThePandaVelocityLimitsAndTwoRadPerS2) {
  const TimingOptions t;
  EXPECT_DOUBLE_EQ(t.v_max_rad_s[0], 0.5 * 2.175);
  EXPECT_DOUBLE_EQ(t.v_max_rad_s[6], 0.5 * 2.61);
  EXPECT_DOUBLE_EQ(t.a_max_rad_s2[3], 2.0);
  EXPECT_DOUBLE_EQ(t.knot_period_s, 0.02);
}

TEST(TimeParametrization, DenseSmoothPathStaysWithinLimitsAndDoesNotStopAtWaypoints) {
  const TimingOptions timing;
  const auto path = DenseArc(200, 0.005);
  twinpick::JointTrajectory traj;
  AppendTimedPath(path, 0.0, timing, &traj);
  ASSERT_GT(traj.size(), 10u);
  ExpectWithinLimits(traj, timing, path);
  // Uniform knot period.
  for (size_t k = 1; k < traj.size(); ++k) EXPECT_NEAR(traj[k].t_s - traj[k - 1].t_s, timing.knot_period_s, 1e-9);
  // Keeps moving: in the middle 60 % of the duration the speed never drops below 40 % of its peak.
  std::vector<double> speed;
  for (size_t k = 0; k + 1 < traj.size(); ++k) speed.push_back((Q(traj[k + 1]) - Q(traj[k])).norm() / timing.knot_period_s);
  const double peak = *std::max_element(speed.begin(), speed.end());
  const size_t a = speed.size() / 5, b = speed.size() - speed.size() / 5;
  for (size_t k = a; k < b; ++k) EXPECT_GT(speed[k], 0.4 * peak) << "knot " << k;
}

TEST(TimeParametrization, SharpCornerIsPassedNearlyAtRest) {
  const TimingOptions timing;
  Vector7d corner = Ready(), end = Ready();
  corner[0] += 1.0;
  end[0] += 1.0;
  end[3] += 0.8;
  const std::vector<Vector7d> path = {Ready(), corner, end};
  twinpick::JointTrajectory traj;
  AppendTimedPath(path, 1.0, timing, &traj);
  ExpectWithinLimits(traj, timing, path);
  // The knot nearest the corner moves slowly.
  size_t nearest = 0;
  for (size_t k = 0; k < traj.size(); ++k)
    if ((Q(traj[k]) - corner).norm() < (Q(traj[nearest]) - corner).norm()) nearest = k;
  ASSERT_GT(nearest, 0u);
  ASSERT_LT(nearest + 1, traj.size());
  const double v_corner = (Q(traj[nearest + 1]) - Q(traj[nearest - 1])).norm() / (2 * timing.knot_period_s);
  EXPECT_LT(v_corner, 0.06);
  for (const auto& p : traj) EXPECT_EQ(p.gripper, 1.0);
}

TEST(TimeParametrization, SingleJointMoveTakesTheTrapezoidTime) {
  const TimingOptions timing;
  Vector7d goal = Ready();
  goal[0] += 2.0;
  twinpick::JointTrajectory traj;
  AppendTimedPath({Ready(), goal}, 0.0, timing, &traj);
  ExpectWithinLimits(traj, timing, {Ready(), goal});
  // Cruise at v_max with the tangential acceleration share (70 % of a_max): v/a + L/v.
  const double v = timing.v_max_rad_s[0], a = 0.7 * timing.a_max_rad_s2[0];
  const double expected_s = v / a + 2.0 / v;
  EXPECT_GE(traj.back().t_s, expected_s - 1e-9);
  EXPECT_LE(traj.back().t_s, expected_s + timing.knot_period_s + 1e-9);
  EXPECT_GT(Stats(traj, timing).max_v_ratio, 0.99);  // actually reaches the speed limit
}

TEST(TimeParametrization, RandomPolylinesStayWithinLimits) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-0.6, 0.6);
  TimingOptions timing;
  timing.a_max_rad_s2 << 3, 2, 2.5, 2, 4, 4, 4;
  for (int trial = 0; trial < 20; ++trial) {
    std::vector<Vector7d> path = {Ready()};
    const int n = 2 + trial % 6;
    for (int i = 0; i < n; ++i) {
      Vector7d step;
      for (int j = 0; j < 7; ++j) step[j] = u(rng) * (trial % 3 == 0 ? 0.02 : 1.0);
      path.push_back(path.back() + step);
    }
    twinpick::JointTrajectory traj;
    AppendTimedPath(path, 0.0, timing, &traj);
    SCOPED_TRACE("trial " + std::to_string(trial));
    ExpectWithinLimits(traj, timing, path);
  }
}

TEST(TimeParametrization, AppendsAfterTheLastKnotAndChecksContinuity) {
  const TimingOptions timing;
  Vector7d mid = Ready();
  mid[1] += 0.3;
  twinpick::JointTrajectory traj;
  AppendTimedPath({Ready(), mid}, 0.0, timing, &traj);
  const size_t first_part = traj.size();
  const double t_first = traj.back().t_s;
  AppendTimedPath({mid, Ready()}, 1.0, timing, &traj);
  ASSERT_GT(traj.size(), first_part);
  EXPECT_NEAR(traj[first_part].t_s, t_first + timing.knot_period_s, 1e-12);
  EXPECT_EQ(traj[first_part].gripper, 1.0);
  EXPECT_EQ(traj[first_part - 1].gripper, 0.0);
  ExpectWithinLimits(traj, timing, {Ready(), mid, Ready()});
  // A path that does not start at the last knot is refused.
  EXPECT_THROW(AppendTimedPath({mid, Ready()}, 0.0, timing, &traj), twinpick::InputError);
  // A path of one configuration adds nothing to a non-empty trajectory.
  const size_t before = traj.size();
  AppendTimedPath({Ready()}, 0.0, timing, &traj);
  EXPECT_EQ(traj.size(), before);
}

TEST(TimeParametrization, DwellHoldsTheConfigurationWithTheNewCommand) {
  const TimingOptions timing;
  Vector7d goal = Ready();
  goal[5] -= 0.4;
  twinpick::JointTrajectory traj;
  AppendTimedPath({Ready(), goal}, 0.0, timing, &traj);
  const size_t n = traj.size();
  const double t_end = traj.back().t_s;
  AppendDwell(1.0, 1.0, &traj);
  ASSERT_GT(traj.size(), n);
  EXPECT_NEAR(traj.back().t_s, t_end + 1.0, 1e-12);
  for (size_t k = n; k < traj.size(); ++k) {
    EXPECT_GT(traj[k].t_s, traj[k - 1].t_s);
    EXPECT_LE(traj[k].t_s - traj[k - 1].t_s, 0.02 + 1e-12);
    EXPECT_EQ(traj[k].gripper, 1.0);
    for (int j = 0; j < 7; ++j) EXPECT_EQ(traj[k].q_rad[j], goal[j]);
  }
  twinpick::JointTrajectory empty;
  EXPECT_THROW(AppendDwell(1.0, 1.0, &empty), twinpick::InputError);
  EXPECT_THROW(AppendDwell(-1.0, 1.0, &traj), twinpick::InputError);
}

TEST(TimeParametrization, RejectsBadOptions) {
  TimingOptions timing;
  timing.v_max_rad_s[2] = 0.0;
  twinpick::JointTrajectory traj;
  EXPECT_THROW(AppendTimedPath({Ready(), Ready()}, 0.0, timing, &traj), twinpick::InputError);
  EXPECT_THROW(AppendTimedPath({}, 0.0, TimingOptions{}, &traj), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::motion
