// Benchmarks of the motion core: validity check, LazyPRM roadmap growth and queries (fresh and
// on a reused roadmap) around a wall, a 15 cm straight segment, time parametrisation of a dense
// path, and the whole BuildPickPlaceMotion. Figures: docs/motion.md.
// Run: build/tests/twinpick_bench --benchmark_filter=Motion
#include <benchmark/benchmark.h>

#include <cmath>
#include <memory>

#include "planner/motion/pick_place_motion.h"
#include "tests/twin/cell_fixture.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick {
namespace {

using planner::motion::Vector7d;
namespace motion = planner::motion;
namespace kin = planner::kinematics;

struct BenchCell {
  twin::ModelPtr model;
  twin::CellIndex idx;
  std::unique_ptr<kin::ArmKinematics> kin;
  std::unique_ptr<kin::CollisionModel> collision;
};

// The cell with a 16 x 10 x 45 cm wall in front of the robot (as in tests/motion).
const BenchCell& WallCell() {
  static const BenchCell cell = [] {
    BenchCell c;
    c.model = twin::LoadCellModel(twin::MjcfDir(),
                                  "<worldbody><body name=\"obstacle_0\" pos=\"0.35 0 0.225\">"
                                  "<geom name=\"obstacle_0_box\" type=\"box\" size=\"0.08 0.05 0.225\"/>"
                                  "</body></worldbody>");
    c.idx = twin::CellIndex::Resolve(*c.model);
    c.kin = std::make_unique<kin::ArmKinematics>(*c.model, c.idx);
    c.collision = std::make_unique<kin::CollisionModel>(*c.model, c.idx, *c.kin);
    return c;
  }();
  return cell;
}

Vector7d Ready() {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

Vector7d Side(double q1_rad) {
  Vector7d q = Ready();
  q[0] = q1_rad;
  return q;
}

void BM_MotionValidityCheck(benchmark::State& state) {
  const auto& c = WallCell();
  const Vector7d q = Side(0.6);
  for (auto _ : state) benchmark::DoNotOptimize(motion::ConfigurationFree(*c.kin, *c.collision, q, 0.01, 0.002));
}
BENCHMARK(BM_MotionValidityCheck);

// Growing a roadmap of 1000 validity-checked milestones (PrmOptions::roadmap_milestones).
void BM_MotionPrmRoadmapGrowth(benchmark::State& state) {
  const auto& c = WallCell();
  double vertices = 0;
  for (auto _ : state) {
    motion::JointPathPlanner planner(*c.kin, *c.collision);
    vertices += planner.GrowRoadmap(1.0);
  }
  state.counters["milestones"] = benchmark::Counter(vertices / state.iterations());
}
BENCHMARK(BM_MotionPrmRoadmapGrowth)->Unit(benchmark::kMillisecond)->Iterations(5);

// One query around the wall on a roadmap built beforehand and reused across iterations (edge
// validity cached from earlier iterations).
void BM_MotionPrmQueryReusedRoadmap(benchmark::State& state) {
  const auto& c = WallCell();
  motion::JointPathPlanner planner(*c.kin, *c.collision);
  planner.GrowRoadmap(0.2);
  int failures = 0;
  for (auto _ : state) failures += planner.Plan(Side(0.6), Side(-0.6)).ok ? 0 : 1;
  state.counters["failures"] = failures;
  state.counters["milestones"] = planner.roadmap_vertices();
}
BENCHMARK(BM_MotionPrmQueryReusedRoadmap)->Unit(benchmark::kMillisecond);

// PlanJointPath from scratch: roadmap (1000 milestones) + query + simplification + re-check.
void BM_MotionPrmFresh(benchmark::State& state) {
  const auto& c = WallCell();
  int failures = 0;
  for (auto _ : state) failures += motion::PlanJointPath(*c.kin, *c.collision, Side(0.6), Side(-0.6)).ok ? 0 : 1;
  state.counters["failures"] = failures;
}
BENCHMARK(BM_MotionPrmFresh)->Unit(benchmark::kMillisecond)->Iterations(5);

// Ready pose straight down 15 cm: 30 waypoints, diff-IK with the collision limit.
void BM_MotionStraightSegment15cm(benchmark::State& state) {
  const auto& c = WallCell();
  const Vector7d q0 = Side(0.6);
  Eigen::Isometry3d X_end = c.kin->TcpPose(q0);
  X_end.translation().z() -= 0.15;
  for (auto _ : state) benchmark::DoNotOptimize(motion::TrackStraightSegment(*c.kin, c.collision.get(), q0, X_end).ok);
}
BENCHMARK(BM_MotionStraightSegment15cm)->Unit(benchmark::kMillisecond);

// Timing law on a dense 200-waypoint arc (5 mrad spacing).
void BM_MotionTimeParametrizationDense200(benchmark::State& state) {
  std::vector<Vector7d> path;
  Vector7d dir = Vector7d::Ones().normalized(), bend = Vector7d::Zero();
  bend[1] = 1.0;
  for (int i = 0; i <= 200; ++i) {
    const double phi = 1.5 * i / 200;
    path.push_back(Ready() + (1.0 / 1.5) * (std::sin(phi) * dir + (1 - std::cos(phi)) * bend));
  }
  const motion::TimingOptions timing;
  for (auto _ : state) {
    twinpick::JointTrajectory traj;
    motion::AppendTimedPath(path, 0.0, timing, &traj);
    benchmark::DoNotOptimize(traj.data());
  }
}
BENCHMARK(BM_MotionTimeParametrizationDense200)->Unit(benchmark::kMicrosecond);

// The whole motion of a top-down pick of a 72 mm cylinder (configurations from SolvePickPlace, solved once).
void BM_MotionBuildPickPlace(benchmark::State& state) {
  BenchCell c;
  c.model = twin::LoadCellModel(twin::MjcfDir(), testing::CylinderObjectXml(0, 0.036, 0.12, 0.3, "0.50 0.15 0.0"));
  c.idx = twin::CellIndex::Resolve(*c.model);
  c.kin = std::make_unique<kin::ArmKinematics>(*c.model, c.idx);
  c.collision = std::make_unique<kin::CollisionModel>(*c.model, c.idx, *c.kin);
  std::vector<Eigen::Vector3d> hull;
  for (int k = 0; k < 16; ++k)
    for (double z : {0.0, 0.12})
      hull.emplace_back(0.50 + 0.0368 * std::cos(k * M_PI / 8), 0.15 + 0.0368 * std::sin(k * M_PI / 8), z);
  const int shape = c.collision->AddConvexHull(hull, "obj_0");
  planner::diffik::PickPlaceSpec spec;
  spec.X_WH_pick.linear() = Eigen::Vector3d(1, -1, -1).asDiagonal();
  spec.X_WH_pick.translation() = Eigen::Vector3d(0.50, 0.15, 0.085);
  spec.X_WO_pick.translation() = Eigen::Vector3d(0.50, 0.15, 0.0);
  spec.X_WO_place.translation() = Eigen::Vector3d(0.40, -0.40, 0.068);
  c.collision->SetIgnored(shape, {6, 7}, true);
  const auto configs = planner::diffik::SolvePickPlace(*c.kin, c.collision.get(), spec, Ready(), {});
  c.collision->SetIgnored(shape, {6, 7}, false);
  if (!configs.ok) {
    state.SkipWithError(("SolvePickPlace failed: " + configs.message).c_str());
    return;
  }
  motion::PickPlaceMotionOptions options;
  options.target_shape = shape;
  int failures = 0;
  double duration_s = 0.0;
  for (auto _ : state) {
    const auto m = motion::BuildPickPlaceMotion(*c.kin, *c.collision, configs, Ready(), Ready(), options);
    failures += m.ok ? 0 : 1;
    duration_s = m.ok ? m.trajectory.back().t_s : 0.0;
  }
  state.counters["failures"] = failures;
  state.counters["plan_duration_s"] = duration_s;
}
BENCHMARK(BM_MotionBuildPickPlace)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twinpick
