#include "planner/pickplace/initial_configurations.h"

#include <cmath>
#include <vector>

#include "planner/motion/pick_place_motion.h"
#include "planner/parallel/parallel_for.h"

namespace twinpick::planner::pickplace {
namespace {

constexpr double kPi = 3.14159265358979323846;

bool Free(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
          const kinematics::Vector7d& q, const InitialConfigurationOptions& o) {
  return motion::ConfigurationFree(kin, collision, q, o.env_margin_m, o.self_margin_m);
}

// The configuration a short IK (joint limits, no collision rows) reaches toward X_W_target from q_seed.
kinematics::Vector7d Toward(const kinematics::ArmKinematics& kin, const kinematics::Vector7d& q_seed,
                            const Eigen::Isometry3d& X_W_target, int iterations, const diffik::DiffIkOptions& options) {
  return diffik::SolvePoseIk(kin, nullptr, q_seed, X_W_target, options, 1e-3, 1e-2, iterations).q_rad;
}

}  // namespace

Eigen::Isometry3d TopDownPose(const Eigen::Vector3d& p_W_m, double yaw_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  // z_H = -z_W; x_H, y_H turned by yaw about the vertical.
  X.linear() = Eigen::AngleAxisd(yaw_rad, Eigen::Vector3d::UnitZ()).toRotationMatrix() *
               Eigen::AngleAxisd(kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  X.translation() = p_W_m;
  return X;
}

InitialSeeds MakeInitialSeeds(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                              const Eigen::Vector3d& p_target_top_W_m, const Eigen::Vector3d& p_place_target_W_m,
                              const kinematics::Vector7d& q_ready_rad, const InitialConfigurationOptions& options) {
  // Top-down above a point, raised until the configuration is free.
  const auto above = [&](const Eigen::Vector3d& p, double height_m) {
    for (int raise = 0; raise < 4; ++raise) {
      const Eigen::Isometry3d X = TopDownPose(p + Eigen::Vector3d(0, 0, height_m + 0.05 * raise), 0.0);
      const kinematics::Vector7d q = Toward(kin, q_ready_rad, X, 3 * options.ik_iterations, options.diffik);
      if (Free(kin, collision, q, options)) return q;
    }
    return q_ready_rad;
  };
  InitialSeeds s;
  s.q_above_target_rad = above(p_target_top_W_m, options.above_target_m);
  s.q_place_rad = above(p_place_target_W_m, options.above_place_m);
  return s;
}

InitialConfigurations MakeInitialConfigurations(const kinematics::ArmKinematics& kin,
                                                const kinematics::CollisionModel& collision,
                                                const InitialSeeds& seeds,
                                                const std::vector<Eigen::Isometry3d>& X_WH_init,
                                                const Eigen::Vector3d& p_target_top_W_m,
                                                const InitialConfigurationOptions& options, std::mt19937_64& rng) {
  InitialConfigurations out;
  out.q_place_rad = seeds.q_place_rad;
  const int n = static_cast<int>(X_WH_init.size());
  // Every pose's IK on its own (no randomness); then the fallbacks' yaws in pose order, so that
  // the generator's draws do not depend on the thread count; then the fallbacks' IKs.
  out.q_pick_rad.resize(n);
  std::vector<char> free(n, 0);
  parallel::ParallelFor(n, options.threads, [&](int i) {
    out.q_pick_rad[i] = Toward(kin, seeds.q_above_target_rad, X_WH_init[i], options.ik_iterations, options.diffik);
    free[i] = Free(kin, collision, out.q_pick_rad[i], options) ? 1 : 0;
  });
  std::uniform_real_distribution<double> yaw(-kPi / 2.0, kPi / 2.0);
  std::vector<int> fallback;
  std::vector<double> yaw_rad;
  for (int i = 0; i < n; ++i)
    if (!free[i]) {
      fallback.push_back(i);
      yaw_rad.push_back(yaw(rng));
    }
  out.fallbacks = static_cast<int>(fallback.size());
  const Eigen::Vector3d p_above = p_target_top_W_m + Eigen::Vector3d(0, 0, options.above_target_m);
  parallel::ParallelFor(out.fallbacks, options.threads, [&](int f) {
    const kinematics::Vector7d q = Toward(kin, seeds.q_above_target_rad, TopDownPose(p_above, yaw_rad[f]),
                                          options.ik_iterations, options.diffik);
    out.q_pick_rad[fallback[f]] = Free(kin, collision, q, options) ? q : seeds.q_above_target_rad;
  });
  return out;
}

std::vector<Eigen::Isometry3d> HeuristicInitialPoses(const Eigen::Vector3d& centre_W_m, double half_m, int count,
                                                     double max_tilt_rad, std::mt19937_64& rng) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<Eigen::Isometry3d> poses;
  for (int i = 0; i < count; ++i) {
    const Eigen::Vector3d p = centre_W_m + half_m * Eigen::Vector3d(u(rng), u(rng), u(rng));
    Eigen::Isometry3d X = TopDownPose(p, kPi / 2.0 * u(rng));
    const Eigen::Vector3d axis = Eigen::Vector3d(u(rng), u(rng), 0.0).normalized();
    if (axis.allFinite())
      X.linear() = Eigen::AngleAxisd(max_tilt_rad * std::abs(u(rng)), axis).toRotationMatrix() * X.linear();
    poses.push_back(X);
  }
  return poses;
}

}  // namespace twinpick::planner::pickplace
