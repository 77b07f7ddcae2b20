// Benchmarks of the differential IK on the cell's Panda: one SolveStep (with and without the
// collision limit), SolvePoseIk to random reachable targets from ready, SolvePickPlace on the
// typical pick at (0.5, 0.1) and place on the rack (each mode). Figures: docs/diffik.md.
// Run: build/tests/twinpick_bench --benchmark_filter=DiffIk
#include <benchmark/benchmark.h>

#include <random>

#include "planner/diffik/diffik.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick {
namespace {

using planner::diffik::Vector7d;

struct BenchCell {
  twin::ModelPtr model = twin::LoadCellModel(twin::MjcfDir());
  twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  planner::kinematics::ArmKinematics kin{*model, idx};
  planner::kinematics::CollisionModel collision{*model, idx, kin};
};

const BenchCell& Cell() {
  static const BenchCell cell;
  return cell;
}

Vector7d Ready() {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

// Reachable targets: FK of configurations near ready with the TCP above the table.
std::vector<Eigen::Isometry3d> Targets(int count) {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-0.7, 0.7);
  std::vector<Eigen::Isometry3d> out;
  while (static_cast<int>(out.size()) < count) {
    Vector7d q = Ready();
    for (int j = 0; j < 7; ++j)
      q[j] = std::clamp(q[j] + u(rng), Cell().kin.q_min_rad()[j] + 0.05, Cell().kin.q_max_rad()[j] - 0.05);
    const Eigen::Isometry3d X = Cell().kin.TcpPose(q);
    if (X.translation().z() >= 0.05) out.push_back(X);
  }
  return out;
}

void BM_DiffIkSolveStep(benchmark::State& state) {
  const bool with_collision = state.range(0) != 0;
  const auto& cell = Cell();
  planner::diffik::FrameTask task;
  task.X_W_target = Targets(1)[0];
  planner::qp::DenseQpSolver solver;
  const planner::diffik::DiffIkOptions o;
  int rows = 0;
  for (auto _ : state) {
    const auto s = planner::diffik::SolveStep(cell.kin, with_collision ? &cell.collision : nullptr, Ready(), task,
                                              Ready(), o, solver);
    rows = s.collision_rows;
    benchmark::DoNotOptimize(s.dq_rad);
  }
  state.counters["collision_rows"] = rows;
}
BENCHMARK(BM_DiffIkSolveStep)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

void BM_DiffIkSolvePoseIk(benchmark::State& state) {
  const bool with_collision = state.range(0) != 0;
  const auto& cell = Cell();
  const auto targets = Targets(24);
  size_t i = 0;
  double iterations = 0, solves = 0, converged = 0;
  for (auto _ : state) {
    const auto r = planner::diffik::SolvePoseIk(cell.kin, with_collision ? &cell.collision : nullptr, Ready(),
                                                targets[i++ % targets.size()], planner::diffik::DiffIkOptions{});
    iterations += r.iterations;
    converged += r.converged ? 1 : 0;
    solves += 1;
  }
  state.counters["iterations"] = iterations / solves;
  state.counters["converged"] = converged / solves;
}
BENCHMARK(BM_DiffIkSolvePoseIk)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The typical pick-place: object at (0.5, 0.1) grasped from above, placed upright on the rack.
planner::diffik::PickPlaceSpec TypicalSpec(planner::diffik::PlaceMode mode) {
  planner::diffik::PickPlaceSpec s;
  s.X_WO_pick.translation() = Eigen::Vector3d(0.50, 0.10, 0.05);
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();
  X_OH.linear() = (Eigen::AngleAxisd(0.4, Eigen::Vector3d::UnitZ()) * Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()))
                      .toRotationMatrix();
  X_OH.translation() = Eigen::Vector3d(0.0, 0.0, 0.01);
  s.X_WH_pick = s.X_WO_pick * X_OH;
  s.X_WO_place.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  s.X_WO_place.translation() = Eigen::Vector3d(0.40, -0.40, 0.11);
  s.place_mode = mode;
  s.region_half_extent_m = Eigen::Vector2d(0.03, 0.02);
  return s;
}

void BM_DiffIkSolvePickPlace(benchmark::State& state) {
  const auto mode = static_cast<planner::diffik::PlaceMode>(state.range(0));
  const auto& cell = Cell();
  const auto spec = TypicalSpec(mode);
  int iterations = 0;
  bool ok = false;
  for (auto _ : state) {
    const auto r = planner::diffik::SolvePickPlace(cell.kin, &cell.collision, spec, Ready(), planner::diffik::DiffIkOptions{});
    iterations = r.iterations;
    ok = r.ok;
  }
  state.counters["iterations"] = iterations;
  state.counters["ok"] = ok ? 1 : 0;
}
// 0 kSinglePose, 1 kUprightAnyYaw, 2 kRegion.
BENCHMARK(BM_DiffIkSolvePickPlace)->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twinpick
