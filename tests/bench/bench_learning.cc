// Benchmarks of the grasp networks: Detect (encoder + heads + embedding) on the oneDNN and the
// default LibTorch convolution paths, 1 and 2 intra-op threads; 100 diffusion steps for a batch of 8
// with the Eigen MLP (DenoisingTwists) and with the LibTorch module; one joint training step.
// Figures: docs/networks.md.  Run: build/tests/twinpick_bench --benchmark_filter=Learning
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdio>
#include <random>

#include "tests/learning/blob_grid.h"
#include "planner/learning/grasp_networks.h"
#include "planner/learning/network_checks.h"
#include "planner/learning/trainer.h"
#include "planner/learning/weights_file.h"

namespace twinpick {
namespace {

namespace learning = planner::learning;
using planner::perception::TsdfGrid;
using planner::testing::BlobGrid;


// Args: {oneDNN on, threads}.
void BM_LearningDetect(benchmark::State& state) {
  learning::SetOneDnnConvolution(state.range(0) != 0);
  const auto nets = learning::GraspNetworks::CreateUntrained(1);
  learning::SetNetworkThreads(static_cast<int>(state.range(1)));
  const TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  for (auto _ : state) benchmark::DoNotOptimize(nets->Detect(scene, target));
  learning::SetOneDnnConvolution(true);
  learning::SetNetworkThreads(2);
}
BENCHMARK(BM_LearningDetect)->Args({1, 1})->Args({1, 2})->Args({0, 1})->Args({0, 2})->Unit(benchmark::kMillisecond);

// 100 reverse steps (DenoisingTwists + ApplyTwist) for 8 poses; arg 0: Eigen MLP, 1: LibTorch MLP.
void BM_LearningDiffusion100StepsBatch8(benchmark::State& state) {
  const auto nets = learning::GraspNetworks::CreateUntrained(1);
  learning::SetNetworkThreads(static_cast<int>(state.range(1)));
  const learning::DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    std::vector<Eigen::Isometry3d> X = nets->SampleInitialPoses(v, 8, rng);
    for (int k = learning::kDiffusionSteps; k >= 1; --k) {
      std::vector<learning::Vector6d> V;
      if (state.range(0) == 0) {
        V = nets->DenoisingTwists(v, X, k, 2, &rng);
      } else {
        V = learning::PredictDisplacements(*nets, v, X, k, 2, learning::MlpBackend::kLibTorch);
      }
      for (size_t i = 0; i < X.size(); ++i) X[i] = learning::ApplyTwist(X[i], V[i]);
    }
    benchmark::DoNotOptimize(X);
  }
  learning::SetNetworkThreads(2);
}
BENCHMARK(BM_LearningDiffusion100StepsBatch8)->Args({0, 1})->Args({1, 1})->Args({1, 2})->Unit(benchmark::kMillisecond);

// The same 100 steps for 8 poses one pose at a time, as the planner's candidate threads step
// them: arg 0 DenoisingTwists with a batch of one, 1 the folded PoseDenoiser (issue 13).
void BM_LearningDiffusion100Steps8PosesOneByOne(benchmark::State& state) {
  const auto nets = learning::GraspNetworks::CreateUntrained(1);
  learning::SetNetworkThreads(1);
  const learning::DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  const auto denoiser = nets->MakeDenoiser(v, 2);
  std::mt19937_64 rng(3);
  for (auto _ : state) {
    std::vector<Eigen::Isometry3d> X = nets->SampleInitialPoses(v, 8, rng);
    for (Eigen::Isometry3d& x : X) {
      for (int k = learning::kDiffusionSteps; k >= 1; --k) {
        const learning::Vector6d V = state.range(0) == 0 ? nets->DenoisingTwists(v, {x}, k, 2, &rng)[0]
                                                         : denoiser->Twist(x, k, &rng);
        x = learning::ApplyTwist(x, V);
      }
    }
    benchmark::DoNotOptimize(X);
  }
  learning::SetNetworkThreads(2);
}
BENCHMARK(BM_LearningDiffusion100Steps8PosesOneByOne)->Arg(0)->Arg(1)->Unit(benchmark::kMillisecond);

// The pose critic (issue 12) on 8 poses: features (34 probes + heads) and the Eigen MLP.
void BM_LearningPoseCritic8(benchmark::State& state) {
  const auto untrained = learning::GraspNetworks::CreateUntrained(1);
  learning::ModelInfo info;
  info.pose_critic = true;  // initialised weights, marked as holding a critic
  const std::string path = "/tmp/twinpick_bench_critic.pt";
  learning::SaveGraspNetworks(*untrained, info, path);
  const auto nets = learning::GraspNetworks::Load(path);
  const learning::DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  std::mt19937_64 rng(3);
  const std::vector<Eigen::Isometry3d> X = nets->SampleInitialPoses(v, 8, rng);
  for (auto _ : state) benchmark::DoNotOptimize(nets->PoseValidness(v, X));
  std::remove(path.c_str());
}
BENCHMARK(BM_LearningPoseCritic8)->Unit(benchmark::kMicrosecond);

// The full reverse process as the planner's floating-hand path calls it (8 poses).
void BM_LearningSampleGraspPoses8(benchmark::State& state) {
  const auto nets = learning::GraspNetworks::CreateUntrained(1);
  const learning::DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  std::mt19937_64 rng(4);
  for (auto _ : state) benchmark::DoNotOptimize(learning::SampleGraspPoses(*nets, v, 8, 2, rng));
}
BENCHMARK(BM_LearningSampleGraspPoses8)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twinpick
