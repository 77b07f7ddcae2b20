// Benchmarks of the single-view TSDF (planner/perception): one 640 x 480 depth image of a sphere
// and a box on the table (ray-cast analytically, f = 540 px, top-down like cam_pick) integrated
// into a 40^3 volume, full and target-masked, and the whole perception input (both volumes +
// the target cloud). Figures: docs/perception.md.
// Run: build/tests/twinpick_bench --benchmark_filter=Tsdf
#include <benchmark/benchmark.h>

#include "planner/perception/tsdf.h"
#include "tests/perception/synthetic_scene.h"

namespace twinpick {
namespace {

using planner::perception::DepthImage;

// The benchmark image, made once.
const DepthImage& BenchImage() {
  static const DepthImage image = [] {
    testing::SyntheticScene scene;
    testing::SyntheticShape sphere;
    sphere.centre_W_m = {0.60, 0.14, 0.04};
    sphere.radius_m = 0.04;
    sphere.label = 1;
    testing::SyntheticShape box;
    box.is_box = true;
    box.centre_W_m = {0.50, 0.06, 0.04};
    box.half_W_m = {0.03, 0.03, 0.04};
    box.label = 2;
    scene.shapes = {sphere, box};
    DepthImage im = testing::MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
    testing::RenderSynthetic(scene, &im);
    return im;
  }();
  return image;
}

const Eigen::Vector3d kTarget_W_m(0.50, 0.06, 0.04);

// One volume per iteration (label 0: full scene; label 2: the box, masked). Includes the input
// validation (one pass over the 307200 depths).
void BM_TsdfIntegrate(benchmark::State& state) {
  const DepthImage& image = BenchImage();
  const auto label = static_cast<std::uint16_t>(state.range(0));
  const Eigen::Vector3d origin = planner::perception::CubeOriginForTarget(kTarget_W_m, 0.0);
  for (auto _ : state) {
    auto grid = planner::perception::IntegrateDepth(image, origin, {}, label);
    benchmark::DoNotOptimize(grid.values.data());
  }
}
BENCHMARK(BM_TsdfIntegrate)->Arg(0)->Arg(2)->ArgName("label")->Unit(benchmark::kMicrosecond);

// Validation alone: the part of each call that is not the integration.
void BM_TsdfValidateImage(benchmark::State& state) {
  const DepthImage& image = BenchImage();
  for (auto _ : state) {
    std::string why;
    benchmark::DoNotOptimize(image.IsValid(&why));
  }
}
BENCHMARK(BM_TsdfValidateImage)->Unit(benchmark::kMicrosecond);

// The planner's whole perception input: both volumes + the target's cloud.
void BM_TsdfPerceptionInput(benchmark::State& state) {
  const DepthImage& image = BenchImage();
  for (auto _ : state) {
    auto input = planner::perception::BuildPerceptionInput(image, 1, kTarget_W_m);
    benchmark::DoNotOptimize(input.target.values.data());
  }
}
BENCHMARK(BM_TsdfPerceptionInput)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace twinpick
