// The whole planning pipeline on recorded requests: frame in (depth + mask + pose estimate, as
// `twinpick plan --frames` reads them) -> validated-ready trajectory out, for the diffusion and
// the DFS baseline planners. The requests are fixed frame folders in assets/bench_requests/
// (written by `twinpick scene --depth-noise kinect --pose-error default`, seeds 701-705 of each
// scenario; cam_pick only, depth as millimetre PNG), so the figures reproduce without running an
// evaluation. Each iteration plans every request of the scenario once; the counters are the
// median and p95 of the per-request planner time (ms) and the plans found.
// Args: {planner (0 diffusion, 1 baseline), scenario, threads (the baseline's: its perception stage),
// denoising steps (diffusion; 100 = every k)}.
// Figures: docs/benchmarks.md.  Run: build/tests/twinpick_bench --benchmark_filter=Pipeline
#include <benchmark/benchmark.h>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "workflows/evaluation/scene_planning.h"
#include "workflows/validation/sensor_capture.h"
#include "planner/pickplace/pick_place_planner.h"
#include "twin/data_paths.h"
#include "twin/render/frame_io.h"

namespace twinpick {
namespace {

// One recorded request, read once: its frame (target pixels only) and pose estimate.
struct RecordedRequest {
  std::string name;
  std::vector<planner::perception::DepthImage> frames;
  planner::pickplace::TargetPoseEstimate estimate;
};

std::vector<RecordedRequest> LoadRequests(int scenario) {
  std::vector<RecordedRequest> out;
  const std::filesystem::path dir = std::filesystem::path(twin::AssetsDir()) / "bench_requests";
  std::vector<std::filesystem::path> folders;
  for (const auto& e : std::filesystem::directory_iterator(dir))
    if (e.is_directory() && e.path().filename().string().rfind("s" + std::to_string(scenario) + "_", 0) == 0)
      folders.push_back(e.path());
  std::sort(folders.begin(), folders.end());
  for (const auto& f : folders) {
    const render::TargetSpec target = render::ReadTargetSpec(f.string());
    const render::SensorFrame frame = render::ReadSensorFrameFiles(f.string(), target.camera);
    out.push_back({f.filename().string(), {workflows::TargetOnlyImage(frame, target.mask_label)},
                   {target.X_WO, target.upright_axis_O}});
  }
  return out;
}

// Stages shown as mean milliseconds per request (PickPlaceResult::timings_s keys).
constexpr const char* kStages[] = {"tsdf", "world_model", "detect", "detect_heads", "initial_configurations",
                                   "denoising", "polish", "selection", "motion"};

double Percentile(std::vector<double> v, double q) {
  std::sort(v.begin(), v.end());
  return v[static_cast<size_t>(std::min<double>(v.size() - 1, std::floor(q * (v.size() - 1) + 0.5)))];
}

void BM_PipelineRecordedRequests(benchmark::State& state) {
  const std::string planner_name = state.range(0) == 0 ? "diffusion" : "baseline";
  const int scenario = static_cast<int>(state.range(1));
  const std::vector<RecordedRequest> requests = LoadRequests(scenario);
  if (requests.empty()) {
    state.SkipWithError("no recorded requests in assets/bench_requests");
    return;
  }
  workflows::PlanSceneOptions options;
  options.planner.threads = static_cast<int>(state.range(2));
  options.planner.denoising_steps = static_cast<int>(state.range(3));
  double load_s = 0.0;
  std::string label;
  const auto networks = workflows::LoadPlannerNetworks(options, &load_s, &label);
  const twin::StaticCell& cell = workflows::CachedStaticCell(scenario);
  const auto planner = planner::pickplace::MakePickPlacePlanner(planner_name);
  std::vector<double> times_ms;
  int plans = 0;
  double qp_solves = 0.0, steps = 0.0;
  std::map<std::string, double> stage_sum_s;  // the planner's own stage timings, summed
  // Every request once per iteration; per-request wall times for the median and p95.
  for (auto _ : state) {
    for (const RecordedRequest& r : requests) {
      const auto request = workflows::MakeSensorRequest(r.frames, r.estimate, cell, networks.get(), options.planner);
      const auto t0 = std::chrono::steady_clock::now();
      const auto result = planner->Plan(request);
      times_ms.push_back(std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count());
      plans += result.ok ? 1 : 0;
      qp_solves += result.denoising_qp_solves;
      steps += result.denoising_steps;
      for (const char* stage : kStages)
        if (result.timings_s.count(stage)) stage_sum_s[stage] += result.timings_s.at(stage);
      benchmark::DoNotOptimize(result);
    }
  }
  state.counters["median_ms"] = Percentile(times_ms, 0.5);
  state.counters["p95_ms"] = Percentile(times_ms, 0.95);
  state.counters["plans_per_pass"] = static_cast<double>(plans) / static_cast<double>(state.iterations());
  state.counters["requests"] = static_cast<double>(requests.size());
  if (steps > 0) state.counters["qp_per_step"] = qp_solves / steps;
  for (const auto& [stage, sum_s] : stage_sum_s) state.counters["mean_" + stage + "_ms"] = 1e3 * sum_s / times_ms.size();
}
BENCHMARK(BM_PipelineRecordedRequests)
    ->ArgNames({"planner", "scenario", "threads", "steps"})
    ->Args({0, 1, 1, 100})->Args({0, 1, 2, 100})->Args({0, 1, 1, 25})->Args({0, 1, 2, 25})
    ->Args({1, 1, 1, 100})->Args({1, 1, 2, 100})
    ->Args({0, 2, 1, 100})->Args({0, 2, 2, 100})->Args({0, 2, 1, 25})->Args({0, 2, 2, 25})
    ->Args({1, 2, 1, 100})->Args({1, 2, 2, 100})
    ->Args({0, 3, 1, 100})->Args({0, 3, 2, 100})->Args({0, 3, 1, 25})->Args({0, 3, 2, 25})
    ->Args({1, 3, 1, 100})->Args({1, 3, 2, 100})
    ->Iterations(3)
    ->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twinpick
