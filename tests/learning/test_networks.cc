// The grasp networks: Detect shapes, determinism, the two MLP backends, the parity-folded
// upsampling convolution, save/load round trip and Load's input errors.
#include <dlfcn.h>
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <unistd.h>
#include <random>
#include <thread>

#include "tests/learning/blob_grid.h"
#include "planner/learning/diffusion_process.h"
#include "planner/learning/grasp_networks.h"
#include "planner/learning/network_checks.h"
#include "planner/learning/weights_file.h"
#include "common/input_error.h"

namespace twinpick::planner::learning {
namespace {

namespace fs = std::filesystem;
using planner::testing::BlobGrid;
using perception::TsdfGrid;


std::string TempPath(const std::string& name) {
  return (fs::temp_directory_path() / ("twinpick_learning_" + std::to_string(::getpid()) + "_" + name)).string();
}

std::vector<Eigen::Isometry3d> SomePoses(const DetectorVolumes& v, int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::vector<Eigen::Isometry3d> X(n);
  for (auto& x : X) x = SampleNoisePose(v.Centre_W(), rng);
  return X;
}

TEST(GraspNetworks, DetectShapesAndRanges) {
  const auto nets = GraspNetworks::CreateUntrained(3);
  const TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  const DetectorVolumes v = nets->Detect(scene, target);
  const size_t n = 40 * 40 * 40;
  EXPECT_EQ(v.side, 40);
  EXPECT_TRUE(v.origin_W_m.isApprox(scene.origin_W_m));
  ASSERT_EQ(v.validness.size(), n);
  ASSERT_EQ(v.grs_N.size(), n);
  ASSERT_EQ(v.quat_wxyz.size(), 4 * n);
  ASSERT_EQ(v.width_m.size(), n);
  ASSERT_EQ(v.scene_embedding.size(), static_cast<size_t>(kSceneEmbeddingSize));
  for (size_t i = 0; i < n; i += 97) {
    EXPECT_GE(v.validness[i], 0.0f);
    EXPECT_LE(v.validness[i], 1.0f);
    EXPECT_GE(v.grs_N[i], 0.0f);
    const double qn = Eigen::Vector4d(v.quat_wxyz[4 * i], v.quat_wxyz[4 * i + 1], v.quat_wxyz[4 * i + 2],
                                      v.quat_wxyz[4 * i + 3]).norm();
    EXPECT_NEAR(qn, 1.0, 1e-5);
    EXPECT_GE(v.width_m[i], 0.0f);
    EXPECT_LE(v.width_m[i], 0.0851f);
  }
  EXPECT_TRUE(v.Centre_W().isApprox(scene.origin_W_m + Eigen::Vector3d::Constant(0.15)));
}

TEST(GraspNetworks, DetectRejectsMismatchedGrids) {
  const auto nets = GraspNetworks::CreateUntrained(3);
  TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  target.origin_W_m.x() += 0.01;
  EXPECT_THROW(nets->Detect(scene, target), twinpick::InputError);
  target = BlobGrid(true);
  target.values.resize(100);
  EXPECT_THROW(nets->Detect(scene, target), twinpick::InputError);
}

TEST(GraspNetworks, EncoderThenHeadsOnAnotherThreadGiveDetectsVolumes) {
  // The diffusion planner runs the encoder first and the heads later, beside its candidates.
  const auto nets = GraspNetworks::CreateUntrained(5);
  const TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  const DetectorVolumes whole = nets->Detect(scene, target);
  DetectorVolumes split = nets->DetectEncoder(scene, target);
  EXPECT_EQ(split.scene_embedding, whole.scene_embedding);
  EXPECT_EQ(split.bottleneck.size(), static_cast<size_t>(kDetectorBottleneckSize));
  EXPECT_TRUE(split.validness.empty());
  EXPECT_TRUE(split.grs_N.empty());
  EXPECT_TRUE(split.Centre_W().isApprox(whole.Centre_W()));
  EXPECT_EQ(split.scene_tsdf, scene.values);
  std::thread([&] { nets->DetectHeads(&split); }).join();
  EXPECT_EQ(split.validness, whole.validness);
  EXPECT_EQ(split.grs_N, whole.grs_N);
  EXPECT_EQ(split.quat_wxyz, whole.quat_wxyz);
  EXPECT_EQ(split.width_m, whole.width_m);
  // Heads without the encoder's bottleneck: a clear error.
  DetectorVolumes empty;
  EXPECT_THROW(nets->DetectHeads(&empty), twinpick::InputError);
  EXPECT_THROW(nets->DetectHeads(nullptr), twinpick::InputError);
}

// Every voxel centre of the 40^3 cube of v, in storage order.
std::vector<Eigen::Vector3d> VoxelCentres(const DetectorVolumes& v) {
  std::vector<Eigen::Vector3d> p;
  for (int i = 0; i < v.side; ++i)
    for (int j = 0; j < v.side; ++j)
      for (int k = 0; k < v.side; ++k) p.push_back(v.origin_W_m + v.voxel_m * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5));
  return p;
}

// The heads' logits, then a few voxels decoded from them, equal DetectHeads there bit for bit.
void ExpectDecodedAtEqualsDetect(const GraspNetworks& nets) {
  const TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  const DetectorVolumes whole = nets.Detect(scene, target);
  DetectorVolumes lazy = nets.DetectEncoder(scene, target);
  nets.DetectHeadLogits(&lazy);
  EXPECT_EQ(lazy.head_logits20.size(), static_cast<size_t>(7 * 20 * 20 * 20));
  EXPECT_TRUE(lazy.validness.empty());
  // Two voxels first (the rest stay zero), then every voxel, the border ones included.
  const std::vector<Eigen::Vector3d> all = VoxelCentres(lazy);
  nets.DecodeHeadsAt(&lazy, {all[0], all[12345], lazy.origin_W_m - Eigen::Vector3d::Constant(0.01)});
  ASSERT_EQ(lazy.validness.size(), whole.validness.size());
  EXPECT_EQ(lazy.validness[12345], whole.validness[12345]);
  EXPECT_EQ(lazy.grs_N[0], whole.grs_N[0]);
  EXPECT_EQ(lazy.validness[12346], 0.0f);
  nets.DecodeHeadsAt(&lazy, all);
  EXPECT_EQ(lazy.validness, whole.validness);
  EXPECT_EQ(lazy.grs_N, whole.grs_N);
  EXPECT_EQ(lazy.quat_wxyz, whole.quat_wxyz);
  EXPECT_EQ(lazy.width_m, whole.width_m);
  // Without the logits: a clear error.
  DetectorVolumes empty = nets.DetectEncoder(scene, target);
  EXPECT_THROW(nets.DecodeHeadsAt(&empty, all), twinpick::InputError);
}

TEST(GraspNetworks, HeadsDecodedAtAFewVoxelsEqualDetectBitForBit) {
  ExpectDecodedAtEqualsDetect(*GraspNetworks::CreateUntrained(8));
  ExpectDecodedAtEqualsDetect(*GraspNetworks::Load(DefaultWeightsPath()));  // the shipped weights
}

TEST(GraspNetworks, UntrainedIsDeterministicFromSeed) {
  const auto a = GraspNetworks::CreateUntrained(11), b = GraspNetworks::CreateUntrained(11),
             c = GraspNetworks::CreateUntrained(12);
  const TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  const DetectorVolumes va = a->Detect(scene, target), vb = b->Detect(scene, target), vc = c->Detect(scene, target);
  EXPECT_EQ(va.validness, vb.validness);
  EXPECT_EQ(va.scene_embedding, vb.scene_embedding);
  EXPECT_NE(va.validness, vc.validness);
  const auto X = SomePoses(va, 4, 5);
  const auto ta = a->DenoisingTwists(va, X, 50, 1), tb = b->DenoisingTwists(vb, X, 50, 1);
  for (size_t i = 0; i < X.size(); ++i) EXPECT_EQ(ta[i], tb[i]);
}

TEST(GraspNetworks, EigenMlpMatchesLibTorch) {
  const auto nets = GraspNetworks::CreateUntrained(21);
  const DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  const auto X = SomePoses(v, 8, 9);
  for (int k : {1, 37, 100})
    for (int bin : {-1, 0, 2}) {
      const auto e = PredictDisplacements(*nets, v, X, k, bin, MlpBackend::kEigen);
      const auto t = PredictDisplacements(*nets, v, X, k, bin, MlpBackend::kLibTorch);
      ASSERT_EQ(e.size(), X.size());
      for (size_t i = 0; i < X.size(); ++i) EXPECT_LT((e[i] - t[i]).cwiseAbs().maxCoeff(), 2e-5) << "k " << k;
    }
}

TEST(GraspNetworks, DenoisingTwistIsStepFractionOfDisplacementPlusNoise) {
  const auto nets = GraspNetworks::CreateUntrained(4);
  const DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  const auto X = SomePoses(v, 3, 2);
  const auto D = PredictDisplacements(*nets, v, X, 40, 0, MlpBackend::kEigen);
  const auto V = nets->DenoisingTwists(v, X, 40, 0);
  for (size_t i = 0; i < X.size(); ++i) EXPECT_LT((V[i] - StepFraction(40) * D[i]).norm(), 1e-9);
  std::mt19937_64 rng(1);
  const auto Vn = nets->DenoisingTwists(v, X, 40, 0, &rng);
  EXPECT_GT((Vn[0] - V[0]).norm(), 1e-6);
  // The last step adds no noise.
  std::mt19937_64 rng1(1);
  const auto V1 = nets->DenoisingTwists(v, X, 1, 0), V1n = nets->DenoisingTwists(v, X, 1, 0, &rng1);
  EXPECT_EQ(V1[0], V1n[0]);
  EXPECT_THROW(nets->DenoisingTwists(v, X, 0, 0), twinpick::InputError);
  EXPECT_THROW(nets->DenoisingTwists(v, X, 101, 0), twinpick::InputError);
  EXPECT_THROW(nets->DenoisingTwists(v, X, 5, 3), twinpick::InputError);
}

TEST(GraspNetworks, PoseDenoiserGivesTheBatchTwistsForEveryStepAndBin) {
  // The folded one-pose MLP against DenoisingTwists, without and with noise (same generator).
  const auto nets = GraspNetworks::CreateUntrained(6);
  const DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  const auto X = SomePoses(v, 4, 3);
  for (const int bin : {-1, 0, 2}) {
    const auto denoiser = nets->MakeDenoiser(v, bin);
    for (const int k : {100, 57, 1}) {
      const auto V = nets->DenoisingTwists(v, X, k, bin);
      std::mt19937_64 a(k), b(k);
      const auto Vn = nets->DenoisingTwists(v, {X[1]}, k, bin, &a);
      for (size_t i = 0; i < X.size(); ++i) {
        const Vector6d W = denoiser->Twist(X[i], k);
        EXPECT_LT((W - V[i]).norm(), 1e-5 * (1.0 + V[i].norm())) << "bin " << bin << " k " << k << " pose " << i;
      }
      EXPECT_LT((denoiser->Twist(X[1], k, &b) - Vn[0]).norm(), 1e-5 * (1.0 + Vn[0].norm()));
    }
  }
  EXPECT_THROW(nets->MakeDenoiser(v, 3), twinpick::InputError);
  EXPECT_THROW(nets->MakeDenoiser(v, 0)->Twist(X[0], 0), twinpick::InputError);
  EXPECT_THROW(nets->MakeDenoiser(v, 0)->Twist(X[0], 101), twinpick::InputError);
  // A strided step: the displacement the network predicts at k, scaled to reach k_next.
  const auto denoiser = nets->MakeDenoiser(v, 1);
  const Vector6d D = (1.0 / StepFraction(60)) * denoiser->Twist(X[2], 60);
  EXPECT_LT((denoiser->Twist(X[2], 60, 56, nullptr) - ReverseTwist(D, 60, 56, nullptr)).norm(), 1e-6 * (1.0 + D.norm()));
  EXPECT_THROW(denoiser->Twist(X[0], 60, 60, nullptr), twinpick::InputError);
  EXPECT_THROW(denoiser->Twist(X[0], 60, -1, nullptr), twinpick::InputError);
}

TEST(GraspNetworks, OpenBlasWorkersFollowTheNetworkThreads) {
  // LibTorch's OpenBLAS keeps spinning worker threads unless told the count (issue 13: they took
  // 10 ms of the planner's 2-thread budget); the networks set it with their own.
  const auto nets = GraspNetworks::CreateUntrained(1);
  void* openblas = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_NOLOAD);
  if (openblas == nullptr) GTEST_SKIP() << "LibTorch's BLAS here is not OpenBLAS";
  using GetThreads = int (*)();
  const auto get = reinterpret_cast<GetThreads>(dlsym(openblas, "openblas_get_num_threads"));
  ASSERT_NE(get, nullptr);
  SetNetworkThreads(1);
  EXPECT_EQ(get(), 1);
  SetNetworkThreads(2);
  EXPECT_EQ(get(), 2);
  SetNetworkThreads(1);
}

TEST(GraspNetworks, SampleInitialAndGraspPoses) {
  const auto nets = GraspNetworks::CreateUntrained(4);
  const DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  std::mt19937_64 rng(7);
  const auto X0 = nets->SampleInitialPoses(v, 64, rng);
  ASSERT_EQ(X0.size(), 64u);
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& x : X0) {
    mean += x.translation() / 64.0;
    EXPECT_NEAR((x.linear().transpose() * x.linear() - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
  }
  EXPECT_LT((mean - v.Centre_W()).norm(), 0.05);
  std::mt19937_64 rng2(8);
  const auto X = SampleGraspPoses(*nets, v, 5, 2, rng2);
  ASSERT_EQ(X.size(), 5u);
  for (const auto& x : X) {
    EXPECT_TRUE(x.matrix().allFinite());
    EXPECT_NEAR(x.linear().determinant(), 1.0, 1e-6);
  }
}

TEST(GraspNetworks, ParityFoldedUpsampleConvEqualsReference) {
  EXPECT_LT(UpsampleConvParityMaxError(1, 5, 3, 4, 6), 1e-4);
  EXPECT_LT(UpsampleConvParityMaxError(2, 3, 4, 2, 5), 1e-4);
}

TEST(GraspNetworksFile, SaveLoadRoundTripGivesIdenticalOutputs) {
  const auto nets = GraspNetworks::CreateUntrained(31);
  ModelInfo info;
  info.epochs = 7;
  info.training_samples = 123;
  info.dataset = "unit-test";
  info.bin_conditioning = false;
  const std::string path = TempPath("roundtrip.pt");
  SaveGraspNetworks(*nets, info, path);
  const auto loaded = GraspNetworks::Load(path);
  EXPECT_EQ(loaded->info().epochs, 7);
  EXPECT_EQ(loaded->info().training_samples, 123);
  EXPECT_EQ(loaded->info().dataset, "unit-test");
  EXPECT_FALSE(loaded->info().bin_conditioning);
  EXPECT_TRUE(loaded->info().joint_training);
  const TsdfGrid scene = BlobGrid(false), target = BlobGrid(true);
  const DetectorVolumes a = nets->Detect(scene, target), b = loaded->Detect(scene, target);
  EXPECT_EQ(a.validness, b.validness);
  EXPECT_EQ(a.quat_wxyz, b.quat_wxyz);
  EXPECT_EQ(a.scene_embedding, b.scene_embedding);
  const auto X = SomePoses(a, 4, 3);
  const auto da = PredictDisplacements(*nets, a, X, 10, -1, MlpBackend::kEigen);
  const auto db = PredictDisplacements(*loaded, b, X, 10, -1, MlpBackend::kEigen);
  for (size_t i = 0; i < X.size(); ++i) EXPECT_EQ(da[i], db[i]);
  fs::remove(path);
}

// The error names the path (and the field where there is one).
void ExpectLoadError(const std::string& path, const std::string& field) {
  try {
    GraspNetworks::Load(path);
    FAIL() << "Load accepted " << path;
  } catch (const twinpick::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

TEST(GraspNetworksFile, LoadErrorsAreInputErrorsWithThePath) {
  const auto nets = GraspNetworks::CreateUntrained(1);
  ExpectLoadError(TempPath("missing.pt"), "not found");
  const std::string garbage = TempPath("garbage.pt");
  { std::ofstream(garbage) << "not a zip archive"; }
  ExpectLoadError(garbage, "not a twinpick weights file");
  const std::string version = TempPath("version.pt");
  WeightsFileDefect d;
  d.format_version = kModelFormatVersion + 1;
  SaveGraspNetworksWithDefect(*nets, version, d);
  ExpectLoadError(version, "format_version");
  const std::string shape = TempPath("shape.pt");
  d = WeightsFileDefect{};
  d.reshape_tensor = "detector.enc2_w";
  SaveGraspNetworksWithDefect(*nets, shape, d);
  ExpectLoadError(shape, "detector.enc2_w");
  const std::string omitted = TempPath("omitted.pt");
  d = WeightsFileDefect{};
  d.omit_tensor = "diffusion.lin1.weight";
  SaveGraspNetworksWithDefect(*nets, omitted, d);
  ExpectLoadError(omitted, "diffusion.lin1.weight");
  // A file with part of the pose critic is broken; the missing tensor is named.
  const std::string critic = TempPath("critic.pt");
  d = WeightsFileDefect{};
  d.omit_tensor = "critic.lin1.weight";
  SaveGraspNetworksWithDefect(*nets, critic, d);
  ExpectLoadError(critic, "critic.lin1.weight");
  for (const auto& p : {garbage, version, shape, omitted, critic}) fs::remove(p);
}

TEST(PoseCritic, UntrainedWeightsHoldNoCriticAndSayWhy) {
  const auto nets = GraspNetworks::CreateUntrained(5);
  EXPECT_FALSE(nets->info().pose_critic);
  const DetectorVolumes v = nets->Detect(BlobGrid(false), BlobGrid(true));
  EXPECT_EQ(v.scene_tsdf.size(), 40u * 40u * 40u);
  try {
    nets->PoseValidness(v, SomePoses(v, 2, 1));
    FAIL() << "PoseValidness ran without a critic";
  } catch (const twinpick::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("pose_critic"), std::string::npos) << e.what();
  }
}

TEST(PoseCritic, SavedCriticLoadsAndScoresPosesIdentically) {
  const auto nets = GraspNetworks::CreateUntrained(17);
  ModelInfo info;
  info.pose_critic = true;  // the file says its critic is trained (here: initialised)
  const std::string path = TempPath("critic_roundtrip.pt");
  SaveGraspNetworks(*nets, info, path);
  const auto loaded = GraspNetworks::Load(path);
  ASSERT_TRUE(loaded->info().pose_critic);
  const DetectorVolumes v = loaded->Detect(BlobGrid(false), BlobGrid(true));
  const auto X = SomePoses(v, 6, 9);
  const std::vector<float> p = loaded->PoseValidness(v, X);
  ASSERT_EQ(p.size(), X.size());
  for (float x : p) {
    EXPECT_GT(x, 0.0f);
    EXPECT_LT(x, 1.0f);
  }
  EXPECT_EQ(p, GraspNetworks::Load(path)->PoseValidness(v, X));  // same file, same scores
  // A pose moved into the blob changes what the critic sees (its probes read the volumes).
  std::vector<Eigen::Isometry3d> moved = X;
  moved[0].translation() = v.Centre_W();
  EXPECT_NE(loaded->PoseValidness(v, moved)[0], p[0]);
  fs::remove(path);
}

}  // namespace
}  // namespace twinpick::planner::learning
