// Benchmarks of the twin: physics step of the cell with 5 objects, replay real-time factor
// (scripted pick-and-place, no video), and replay with 640x480 video at 30 fps.
// Figures: docs/benchmarks.md.  Run: build/tests/twinpick_bench --benchmark_filter=Twin
#include <benchmark/benchmark.h>

#include <chrono>
#include <filesystem>
#include <optional>

#include "workflows/validation/run_recorder.h"
#include "planner/scripted/scripted_pick_place.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "twin/flat_face_contacts.h"
#include "twin/gravity_compensation.h"
#include "twin/object_catalog.h"
#include "twin/scene.h"

namespace twinpick {
namespace {

// The scene of a benchmark: scenario 1 with exactly `objects` objects.
twin::Scene BenchScene(int objects, std::uint64_t seed) {
  static const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  twin::SceneOptions o;
  o.min_objects = objects;
  o.max_objects = objects;
  return twin::GenerateScene(1, seed, catalog, twin::MjcfDir(), o);
}

// The benchmarks' physics argument: 0 the twin's step (implicit-fast update, the table's top-face
// contacts), 1 the implicit-fast update with MuJoCo's box-mesh contacts everywhere, 2 MuJoCo 2.2.2's
// own step (its implicit integrator and contacts).
twin::ExecutorOptions PhysicsArg(std::int64_t arg) {
  twin::ExecutorOptions o;
  o.integrator = arg == 2 ? twin::Integrator::kMuJoCoImplicit : twin::Integrator::kImplicitFast;
  o.flat_face_contacts = arg == 0;
  return o;
}

void BM_TwinPhysicsStep5Objects(benchmark::State& state) {
  const twin::Scene scene = BenchScene(5, 11);
  auto m = twin::LoadSceneModel(scene, twin::MjcfDir());
  auto d = twin::MakeData(*m);
  const auto idx = twin::CellIndex::Resolve(*m);
  const auto q = planner::ReadyConfiguration();
  for (int j = 0; j < 7; ++j) {
    d->qpos[idx.arm_qpos[j]] = q[j];
    d->ctrl[idx.arm_actuator[j]] = q[j];
  }
  mj_forward(m.get(), d.get());
  const twin::ExecutorOptions physics = PhysicsArg(state.range(0));
  twin::PhysicsStepper stepper(*m, physics.integrator);
  std::optional<twin::FlatFaceContactScope> flat_faces;
  if (physics.flat_face_contacts) flat_faces.emplace();
  // One physics step as the executor takes it: step1, gravity feed-forward, step2.
  for (auto _ : state) {
    mj_step1(m.get(), d.get());
    twin::ApplyArmGravityCompensation(*m, *d, idx);
    stepper.Step2(*m, *d);
  }
  state.counters["nv"] = m->nv;
  state.counters["ncon"] = d->ncon;
}
BENCHMARK(BM_TwinPhysicsStep5Objects)->ArgName("physics")->Arg(0)->Arg(1)->Arg(2)->Unit(benchmark::kMicrosecond);

// Replay of the scripted pick-and-place in a scene of range(0) objects; real-time factor =
// simulated s / wall s.
// The video looks the benchmark compares.
workflows::VideoOptions VideoLook(int look) {
  workflows::VideoOptions vo;
  vo.robot_meshes = look != 0;
  vo.captions = look != 0;
  vo.msaa_samples = (look == 2 || look == 4) ? 4 : 0;
  vo.shadows = look == 3 || look == 4;
  vo.layout = look == 5 ? "quad" : "single";
  return vo;
}

// MuJoCo's stage timers (mjcb_time) in microseconds.
mjtNum MicrosecondsNow() {
  return 1e-3 * std::chrono::duration<double, std::nano>(std::chrono::steady_clock::now().time_since_epoch()).count();
}

// Mean microseconds per physics step of MuJoCo's main stages, as benchmark counters.
void ReportStageTimers(benchmark::State& state, const mjData& d, long steps) {
  const auto per_step = [&](int timer) { return d.timer[timer].duration / std::max(1L, steps); };
  state.counters["collision_us"] = per_step(mjTIMER_POS_COLLISION);
  state.counters["make_constraint_us"] = per_step(mjTIMER_POS_MAKE);
  state.counters["solver_us"] = per_step(mjTIMER_CONSTRAINT);
  state.counters["position_us"] = per_step(mjTIMER_POSITION);
  state.counters["velocity_us"] = per_step(mjTIMER_VELOCITY);
}

void ReplayBench(benchmark::State& state, bool video) {
  const twin::Scene scene = BenchScene(static_cast<int>(state.range(0)), 1);
  auto m = twin::LoadSceneModel(scene, twin::MjcfDir());
  const auto idx = twin::CellIndex::Resolve(*m);
  auto d0 = twin::MakeData(*m);
  mj_forward(m.get(), d0.get());
  const auto plan = planner::PlanScriptedPickPlace(*m, *d0, idx, scene.target_object, scene.place_target_W_m);
  if (!plan.ok) {
    state.SkipWithError(plan.message.c_str());
    return;
  }
  mjcb_time = MicrosecondsNow;
  double sim_s = 0.0, wall_s = 0.0;
  const twin::ExecutorOptions executor = PhysicsArg(video ? state.range(2) : state.range(1));
  for (auto _ : state) {
    auto d = twin::MakeData(*m);
    mj_forward(m.get(), d.get());
    const auto t0 = std::chrono::steady_clock::now();
    twin::ExecutionResult r;
    if (video) {
      workflows::VideoOptions vo = VideoLook(static_cast<int>(state.range(1)));
      vo.enabled = true;
      const std::string dir = "/tmp/twinpick_bench_video";
      std::filesystem::create_directories(dir);
      workflows::RunRecorder rec(scene, plan.plan, vo, dir + "/video.mp4", dir);
      r = twin::ExecuteTrajectory(*m, *d, idx, plan.plan, executor,
                                  [&rec](const mjData& dd) { rec.AddFrame(dd); }, 1.0 / vo.fps);
      rec.Finish();
      state.counters["render_s"] = rec.render_wall_s();
      state.counters["encode_s"] = rec.encode_wall_s();
      state.counters["render_ms_per_frame"] = 1000.0 * rec.render_wall_s() / std::max(1, rec.frames());
      state.counters["encode_ms_per_frame"] = 1000.0 * rec.encode_wall_s() / std::max(1, rec.frames());
    } else {
      r = twin::ExecuteTrajectory(*m, *d, idx, plan.plan, executor);
    }
    wall_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    sim_s += r.sim_time_s;
    ReportStageTimers(state, *d, r.steps);
    state.counters["physics_s"] = r.physics_wall_s;
  }
  mjcb_time = nullptr;  // the timers are this benchmark's only: the other benchmarks run without them
  state.counters["realtime_factor"] = sim_s / wall_s;
  state.counters["sim_s"] = sim_s / static_cast<double>(state.iterations());
}
void BM_TwinReplayNoVideo(benchmark::State& state) { ReplayBench(state, false); }
void BM_TwinReplayVideo640x480at30fps(benchmark::State& state) { ReplayBench(state, true); }
BENCHMARK(BM_TwinReplayNoVideo)->ArgNames({"objects", "physics"})
    ->Args({3, 0})->Args({5, 0})->Args({3, 1})->Args({5, 1})->Args({3, 2})->Args({5, 2})->Unit(benchmark::kMillisecond)->Iterations(3);
// look (docs/rendering.md "Video looks"): 0 collision geoms, no captions (before issue 16); 1 the
// default (visual meshes, captions); 2 + 4x MSAA; 3 + shadows; 4 + both; 5 the 2x2 view.
// physics as above.
BENCHMARK(BM_TwinReplayVideo640x480at30fps)->ArgNames({"objects", "look", "physics"})
    ->Args({3, 1, 0})->Args({5, 0, 0})->Args({5, 1, 0})->Args({5, 2, 0})->Args({5, 3, 0})->Args({5, 4, 0})
    ->Args({5, 5, 0})->Args({5, 1, 1})->Args({5, 1, 2})->Unit(benchmark::kMillisecond)->Iterations(1);

}  // namespace
}  // namespace twinpick
