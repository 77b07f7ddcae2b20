// Benchmarks of planner/kinematics: FK, FK + TCP Jacobian, ClosePairs against the cell's
// primitives (ready pose, near the table), with a 300-point object cloud, self pairs.
// Figures: docs/kinematics.md.  Run: build/tests/twinpick_bench --benchmark_filter=Kin
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "twin/scene.h"

namespace twinpick::planner::kinematics {
namespace {

// The cell with scenario 3's obstacles beside the rack, its kinematics and collision model.
struct KinBench {
  twin::ModelPtr m;
  twin::CellIndex idx;
  std::unique_ptr<ArmKinematics> kin;
  std::unique_ptr<CollisionModel> cm;
  KinBench() {
    std::string xml = "<worldbody>";
    const auto obstacles = twin::ScenarioObstacles(3);
    for (size_t i = 0; i < obstacles.size(); ++i) {
      const auto& b = obstacles[i];
      xml += "<body name=\"obstacle_" + std::to_string(i) + "\" pos=\"" + std::to_string(b.p_W_m.x()) + " " +
             std::to_string(b.p_W_m.y()) + " " + std::to_string(b.p_W_m.z()) + "\"><geom type=\"box\" size=\"" +
             std::to_string(b.half_size_m.x()) + " " + std::to_string(b.half_size_m.y()) + " " +
             std::to_string(b.half_size_m.z()) + "\"/></body>";
    }
    m = twin::LoadCellModel(twin::MjcfDir(), xml + "</worldbody>");
    idx = twin::CellIndex::Resolve(*m);
    kin = std::make_unique<ArmKinematics>(*m, idx);
    cm = std::make_unique<CollisionModel>(*m, idx, *kin);
  }
};

KinBench& Bench() {
  static KinBench b;
  return b;
}

Vector7d Ready() {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

// A ready-like configuration with the gripper pointing down and the TCP 3-6 cm above the table.
Vector7d NearTable(const ArmKinematics& kin) {
  std::mt19937 rng(1);
  std::uniform_real_distribution<double> u(-0.8, 0.8);
  for (;;) {
    Vector7d q = Ready();
    for (int j = 0; j < 7; ++j) q[j] += u(rng);
    q = q.cwiseMax(kin.q_min_rad()).cwiseMin(kin.q_max_rad());
    const Eigen::Isometry3d X = kin.TcpPose(q);
    if (X.translation().z() > 0.03 && X.translation().z() < 0.06 && X.linear().col(2).z() < -0.9) return q;
  }
}

std::vector<Vector7d> RandomConfigurations(const ArmKinematics& kin, int n) {
  std::mt19937 rng(2);
  std::vector<Vector7d> qs;
  for (int i = 0; i < n; ++i) {
    Vector7d q;
    for (int j = 0; j < 7; ++j) q[j] = std::uniform_real_distribution<double>(kin.q_min_rad()[j], kin.q_max_rad()[j])(rng);
    qs.push_back(q);
  }
  return qs;
}

void BM_KinFk(benchmark::State& state) {
  const auto& kin = *Bench().kin;
  const auto qs = RandomConfigurations(kin, 64);
  ArmKinematics::Frames f;
  size_t i = 0;
  for (auto _ : state) {
    kin.ComputeFrames(qs[i++ & 63], &f);
    benchmark::DoNotOptimize(f);
  }
}
BENCHMARK(BM_KinFk);

void BM_KinFkTcpJacobian(benchmark::State& state) {
  const auto& kin = *Bench().kin;
  const auto qs = RandomConfigurations(kin, 64);
  Eigen::Isometry3d X;
  Jacobian6x7 J;
  size_t i = 0;
  for (auto _ : state) {
    kin.TcpPoseAndJacobian(qs[i++ & 63], &X, &J);
    benchmark::DoNotOptimize(J);
  }
}
BENCHMARK(BM_KinFkTcpJacobian);

// ClosePairs (threshold 5 cm) at one configuration, FK included.
void RunClosePairs(benchmark::State& state, const CollisionModel& cm, const Vector7d& q) {
  const auto& kin = *Bench().kin;
  ArmKinematics::Frames f;
  size_t pairs = 0;
  for (auto _ : state) {
    kin.ComputeFrames(q, &f);
    const auto p = cm.ClosePairs(f, 0.05);
    pairs = p.size();
    benchmark::DoNotOptimize(p.data());
  }
  state.counters["pairs"] = static_cast<double>(pairs);
  state.counters["shapes"] = cm.num_shapes();
}

void BM_KinClosePairsReady(benchmark::State& state) { RunClosePairs(state, *Bench().cm, Ready()); }
BENCHMARK(BM_KinClosePairsReady)->Unit(benchmark::kMicrosecond);

void BM_KinClosePairsNearTable(benchmark::State& state) {
  RunClosePairs(state, *Bench().cm, NearTable(*Bench().kin));
}
BENCHMARK(BM_KinClosePairsNearTable)->Unit(benchmark::kMicrosecond);

void BM_KinClosePairsNearTableCloud300(benchmark::State& state) {
  // An object cloud (a 6 x 6 x 10 cm box's surface, 1 cm voxels: ~300 points) under the gripper.
  auto& b = Bench();
  CollisionModel cm(*b.m, b.idx, *b.kin);
  const Vector7d q = NearTable(*b.kin);
  const Eigen::Vector3d p_T = b.kin->TcpPose(q).translation();
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  const Eigen::Vector3d half(0.03, 0.03, 0.05), c(p_T.x() + 0.07, p_T.y(), 0.05);
  std::vector<Eigen::Vector3d> raw;
  for (int k = 0; k < 5000; ++k) {
    Eigen::Vector3d p(u(rng) * half.x(), u(rng) * half.y(), u(rng) * half.z());
    p[k % 3] = (k % 2 ? 1 : -1) * half[k % 3];
    raw.push_back(c + p);
  }
  cm.AddPointCloud(raw, 0.01, "object");
  state.counters["cloud_points"] = static_cast<double>(VoxelDownsample(raw, 0.01).size());
  RunClosePairs(state, cm, q);
}
BENCHMARK(BM_KinClosePairsNearTableCloud300)->Unit(benchmark::kMicrosecond);

void BM_KinSelfPairs(benchmark::State& state) {
  const auto& kin = *Bench().kin;
  const auto& cm = *Bench().cm;
  const auto qs = RandomConfigurations(kin, 64);
  ArmKinematics::Frames f;
  size_t i = 0;
  for (auto _ : state) {
    kin.ComputeFrames(qs[i++ & 63], &f);
    const auto p = cm.CloseSelfPairs(f, 0.05);
    benchmark::DoNotOptimize(p.data());
  }
  state.counters["checked_pairs"] = static_cast<double>(cm.self_pairs().size());
}
BENCHMARK(BM_KinSelfPairs)->Unit(benchmark::kMicrosecond);

void BM_KinInCollisionRandom(benchmark::State& state) {
  // The PRM's validity check: environment and self, margin 0, random configurations.
  const auto& kin = *Bench().kin;
  const auto& cm = *Bench().cm;
  const auto qs = RandomConfigurations(kin, 64);
  ArmKinematics::Frames f;
  size_t i = 0;
  for (auto _ : state) {
    kin.ComputeFrames(qs[i++ & 63], &f);
    benchmark::DoNotOptimize(cm.InCollision(f, 0.0));
  }
}
BENCHMARK(BM_KinInCollisionRandom)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace twinpick::planner::kinematics
