// Benchmarks of offscreen rendering and video encoding on the full cell with five boxes,
// 640x480. Figures: docs/rendering.md.  Run: build/tests/twinpick_bench --benchmark_filter=Render
#include <benchmark/benchmark.h>

#include <unistd.h>

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/render/video_writer.h"

namespace twinpick::render {
namespace {

// Five boxes in the pick area.
std::string FiveBoxes() {
  std::string xml = "<worldbody>";
  for (int i = 0; i < 5; ++i) {
    const double x = 0.45 + 0.05 * i, y = -0.05 + 0.04 * (i % 3);
    xml += "<body name='obj_" + std::to_string(i) + "' pos='" + std::to_string(x) + " " + std::to_string(y) +
           " 0.03'><freejoint/><geom type='box' size='0.02 0.02 0.03' rgba='0.8 0.3 0.2 1'/></body>";
  }
  return xml + "</worldbody>";
}

// The cell, its data after mj_forward and one 640x480 renderer, shared by all benchmarks.
struct Cell {
  twin::ModelPtr model = twin::LoadCellModel(twin::MjcfDir(), FiveBoxes());
  twin::DataPtr data = twin::MakeData(*model);
  std::unique_ptr<OffscreenRenderer> renderer;
  Cell() {
    mj_forward(model.get(), data.get());
    renderer = std::make_unique<OffscreenRenderer>(*model, 640, 480);
  }
};
Cell& SharedCell() {
  static Cell cell;
  return cell;
}

void BM_RenderRgbOverview(benchmark::State& state) {
  Cell& cell = SharedCell();
  const CameraView view = CameraView::Fixed(*cell.model, twin::names::kOverviewCamera);
  for (auto _ : state) benchmark::DoNotOptimize(cell.renderer->RenderRgb(*cell.data, view).data);
  state.SetLabel(cell.renderer->GlDescription());
}
BENCHMARK(BM_RenderRgbOverview)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderRgbOverviewMsaa4(benchmark::State& state) {
  Cell& cell = SharedCell();
  RendererOptions options;
  options.msaa_samples = 4;
  OffscreenRenderer renderer(*cell.model, 640, 480, options);
  const CameraView view = CameraView::Fixed(*cell.model, twin::names::kOverviewCamera);
  for (auto _ : state) benchmark::DoNotOptimize(renderer.RenderRgb(*cell.data, view).data);
}
BENCHMARK(BM_RenderRgbOverviewMsaa4)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderDepthPick(benchmark::State& state) {
  Cell& cell = SharedCell();
  const CameraView view = CameraView::Fixed(*cell.model, twin::names::kPickCamera);
  for (auto _ : state) benchmark::DoNotOptimize(cell.renderer->RenderDepth(*cell.data, view).data);
}
BENCHMARK(BM_RenderDepthPick)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderSegmentationPick(benchmark::State& state) {
  Cell& cell = SharedCell();
  const CameraView view = CameraView::Fixed(*cell.model, twin::names::kPickCamera);
  for (auto _ : state) benchmark::DoNotOptimize(cell.renderer->RenderSegmentation(*cell.data, view).data);
}
BENCHMARK(BM_RenderSegmentationPick)->Unit(benchmark::kMillisecond)->UseRealTime();

void BM_RenderSensorFramePick(benchmark::State& state) {
  Cell& cell = SharedCell();
  for (auto _ : state) {
    SensorFrame frame = CaptureSensorFrame(*cell.renderer, *cell.data, twin::names::kPickCamera);
    benchmark::DoNotOptimize(frame.depth_m.data);
  }
}
BENCHMARK(BM_RenderSensorFramePick)->Unit(benchmark::kMillisecond)->UseRealTime();

// Encode one 640x480 frame; frames cycle through 30 overview renders from a moving free camera.
void BM_RenderEncodeFrame(benchmark::State& state, const std::string& codec) {
  Cell& cell = SharedCell();
  std::vector<cv::Mat> frames;
  for (int i = 0; i < 30; ++i) {
    const CameraView view = CameraView::Free(Eigen::Vector3d(0.45, 0.0, 0.2), 1.8, 20.0 + 2.0 * i, -30.0);
    frames.push_back(cell.renderer->RenderRgb(*cell.data, view));
  }
  const std::string path = (std::filesystem::temp_directory_path() /
                            ("twinpick_bench_" + codec + "_" + std::to_string(::getpid()) + ".mp4")).string();
  VideoWriter writer(path, 640, 480, 30.0, {codec});
  size_t i = 0;
  for (auto _ : state) writer.Write(frames[i++ % frames.size()]);
  writer.Close();
  std::filesystem::remove(path);
  state.SetLabel(writer.Codec());
}
BENCHMARK_CAPTURE(BM_RenderEncodeFrame, mp4v, std::string("mp4v"))->Unit(benchmark::kMillisecond)->UseRealTime();
BENCHMARK_CAPTURE(BM_RenderEncodeFrame, avc1, std::string("avc1"))->Unit(benchmark::kMillisecond)->UseRealTime();

}  // namespace
}  // namespace twinpick::render
