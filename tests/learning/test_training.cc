// Training on synthetic TPGS samples through the real code path: labels from a sample file, a few
// Adam steps lower the loss, a stopped run checkpoints and resumes, the weights file carries the card.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <filesystem>
#include <sstream>
#include <unistd.h>

#include "planner/grasp/grasp_dataset.h"
#include "planner/learning/diffusion_process.h"
#include "planner/learning/trainer.h"
#include "planner/learning/training_data.h"
#include "planner/learning/validation.h"
#include "common/input_error.h"

namespace twinpick::planner::learning {
namespace {

namespace fs = std::filesystem;

// A scene with a box-like blob at a seed-dependent place, grasps above it and negatives around.
grasp::GraspSample SyntheticSample(std::uint64_t seed) {
  grasp::GraspSample s;
  s.seed = seed;
  s.num_objects = 1;
  s.target_name = "blob";
  const Eigen::Vector3d origin(0.4 + 0.01 * (seed % 3), -0.15, 0.0);
  for (auto* g : {&s.scene, &s.target}) {
    g->origin_W_m = origin;
    g->values.assign(40 * 40 * 40, 1.0f);
  }
  const int ci = 18 + static_cast<int>(seed % 5);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) {
        const double d = std::max({std::abs(i - ci) - 4.0, std::abs(j - 20) - 4.0, k - 10.0});
        const float v = static_cast<float>(std::clamp(d / 4.0, -1.0, 1.0));
        s.scene.values[s.scene.Index(i, j, k)] = v;
        s.target.values[s.target.Index(i, j, k)] = v;
      }
  const Eigen::Vector3d top = origin + 0.0075 * Eigen::Vector3d(ci + 0.5, 20.5, 10.5);
  for (int g = 0; g < 6; ++g) {
    grasp::GraspLabel label;
    label.X_WH.linear() = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix() *
                          Eigen::AngleAxisd(0.3 * g, Eigen::Vector3d::UnitZ()).toRotationMatrix();
    label.X_WH.translation() = top + Eigen::Vector3d(0.004 * (g - 3), 0.0, 0.0);
    label.valid = g < 4;
    label.grs_N = 10.0 + 8.0 * g;
    label.width_m = 0.06;
    s.grasps.push_back(label);
  }
  for (int n = 0; n < 20; ++n) s.negative_points_W_m.push_back(origin + Eigen::Vector3d(0.02 + 0.01 * n, 0.05, 0.2));
  return s;
}

struct SyntheticData {
  std::string dir;
  std::vector<TrainingScene> scenes;
  explicit SyntheticData(int count) {
    dir = (fs::temp_directory_path() / ("twinpick_train_" + std::to_string(::getpid()))).string();
    fs::create_directories(dir);
    for (int i = 0; i < count; ++i) {
      const std::string path = dir + "/scene_" + std::to_string(i) + ".tpgs";
      grasp::WriteGraspSample(SyntheticSample(i), path);
    }
    for (const auto& file : grasp::ListGraspSamples(dir))
      scenes.push_back(MakeTrainingScene(grasp::ReadGraspSample(file), fs::path(file).filename().string()));
  }
  ~SyntheticData() { fs::remove_all(dir); }
};

TEST(TrainingData, LabelsFromASampleFile) {
  SyntheticData data(1);
  ASSERT_EQ(data.scenes.size(), 1u);
  const TrainingScene& s = data.scenes[0];
  EXPECT_EQ(s.voxels.size(), 6u + 20u);
  ASSERT_EQ(s.poses.size(), 4u);
  EXPECT_EQ(s.poses[0].grs_bin, 0);   // 10 N
  EXPECT_EQ(s.poses[1].grs_bin, 1);   // 18 N
  EXPECT_EQ(s.poses[2].grs_bin, 1);   // 26 N
  EXPECT_EQ(s.poses[3].grs_bin, 2);   // 34 N
  EXPECT_EQ(s.HighestBin(), 2);
  int valid = 0;
  for (const auto& v : s.voxels) valid += v.valid;
  EXPECT_EQ(valid, 4);
  EXPECT_EQ(GrsBinOf(14.9), 0);
  EXPECT_EQ(GrsBinOf(15.0), 1);
  EXPECT_EQ(GrsBinOf(30.5), 2);
}

// A short joint run on the synthetic scenes: batches of 2, one thread, a high rate.
TrainOptions SmallRun(const std::string& out_path, int epochs) {
  TrainOptions opt;
  opt.epochs = epochs;
  opt.batch_scenes = 2;
  opt.threads = 1;
  opt.learning_rate = 3e-3;
  opt.seed = 4;
  opt.progress_every = 100;
  opt.out_path = out_path;
  return opt;
}

TEST(Training, FewStepsLowerTheLossOnTwoSamples) {
  SyntheticData data(3);   // 2 train + 1 val
  TrainOptions opt = SmallRun(data.dir + "/nets.pt", 30);
  opt.dataset_id = "synthetic";
  std::ostringstream log;
  const auto before = GraspNetworks::CreateUntrained(opt.seed);
  const TrainResult r = Train(data.scenes, opt, log);
  ASSERT_EQ(r.status, TrainStatus::kFinished) << log.str();
  ASSERT_EQ(r.train_scenes.size(), 2u);
  std::vector<TrainingScene> train;
  for (const auto& s : data.scenes)
    if (std::find(r.train_scenes.begin(), r.train_scenes.end(), s.name) != r.train_scenes.end()) train.push_back(s);
  const auto after = GraspNetworks::Load(opt.out_path);
  const LossTerms l0 = EvaluateLosses(*before, train, true, true, 11);
  const LossTerms l1 = EvaluateLosses(*after, train, true, true, 11);
  EXPECT_LT(l1.total, 0.8 * l0.total) << log.str();
  EXPECT_LT(l1.grs + l1.rotation + l1.width, l0.grs + l0.rotation + l0.width);
  EXPECT_LT(l1.diffusion, l0.diffusion);
  EXPECT_LT(l1.critic, l0.critic);  // valid grasps against backed-out, slid and invalid ones
  EXPECT_TRUE(after->info().pose_critic);
  EXPECT_EQ(after->info().epochs, 30);
  EXPECT_EQ(after->info().training_samples, 2);
  EXPECT_EQ(after->info().dataset, "synthetic");
  EXPECT_TRUE(after->info().joint_training);
  // The validation figures run on the trained file.
  std::vector<const TrainingScene*> val{&data.scenes[0]};
  const ValidationFigures f = ComputeValidationFigures(*after, val, 2, 1, 3);
  EXPECT_EQ(f.scenes, 1);
  EXPECT_EQ(f.sampled_poses, 2);
  EXPECT_GE(f.validness_ap, 0.0);
  EXPECT_LE(f.validness_ap, 1.0);
  // Issue 12 figures: the voxel-nearest rotation error, and the critic scored on the label grasps.
  EXPECT_GE(f.rotation_error_voxel_nearest_deg, 0.0);
  EXPECT_LE(f.rotation_error_voxel_nearest_deg, 180.0);
  EXPECT_TRUE(f.has_critic);
  EXPECT_EQ(f.critic_examples, 6);
  EXPECT_GE(f.critic_accuracy, 0.0);
  EXPECT_LE(f.critic_accuracy, 1.0);
}

TEST(Training, FineTuningStartsFromTheInitWeights) {
  SyntheticData data(3);
  const TrainOptions opt = SmallRun(data.dir + "/trained.pt", 20);
  std::ostringstream log;
  ASSERT_EQ(Train(data.scenes, opt, log).status, TrainStatus::kFinished) << log.str();
  const auto trained = GraspNetworks::Load(opt.out_path);
  // One more epoch at a vanishing rate from the trained file keeps its losses; from scratch
  // (another seed's initialisation) the same epoch does not reach them.
  TrainOptions tune = opt;
  tune.epochs = 1;
  tune.learning_rate = 1e-9;
  tune.init_weights = opt.out_path;
  tune.out_path = data.dir + "/tuned.pt";
  ASSERT_EQ(Train(data.scenes, tune, log).status, TrainStatus::kFinished) << log.str();
  EXPECT_NE(log.str().find("initialised from " + opt.out_path), std::string::npos);
  TrainOptions scratch = tune;
  scratch.init_weights.clear();
  scratch.out_path = data.dir + "/scratch.pt";
  ASSERT_EQ(Train(data.scenes, scratch, log).status, TrainStatus::kFinished);
  const LossTerms l_trained = EvaluateLosses(*trained, data.scenes, true, true, 11);
  const LossTerms l_tuned = EvaluateLosses(*GraspNetworks::Load(tune.out_path), data.scenes, true, true, 11);
  const LossTerms l_scratch = EvaluateLosses(*GraspNetworks::Load(scratch.out_path), data.scenes, true, true, 11);
  EXPECT_NEAR(l_tuned.total, l_trained.total, 1e-4 * l_trained.total);
  EXPECT_GT(l_scratch.total, 1.2 * l_trained.total);
  // A missing init file is an InputError naming it.
  tune.init_weights = data.dir + "/none.pt";
  tune.out_path = data.dir + "/x.pt";
  EXPECT_THROW(Train(data.scenes, tune, log), twinpick::InputError);
}

TEST(TrainingData, InvalidGraspsAndNegativePointsAreKeptForTheCritic) {
  SyntheticData data(1);
  const TrainingScene& s = data.scenes[0];
  EXPECT_EQ(s.invalid_poses.size(), 2u);
  EXPECT_EQ(s.negative_points_W_m.size(), 20u);
}

TEST(Training, StoppedRunCheckpointsAndResumes) {
  SyntheticData data(3);
  TrainOptions opt;
  opt.epochs = 2;
  opt.batch_scenes = 1;
  opt.seed = 9;
  opt.joint = false;   // the ablation path
  opt.out_path = data.dir + "/nets.pt";
  std::ostringstream log;
  std::atomic<bool> stop{true};
  const TrainResult first = Train(data.scenes, opt, log, &stop);
  EXPECT_EQ(first.status, TrainStatus::kInterrupted);
  EXPECT_TRUE(fs::exists(opt.CheckpointPath()));
  EXPECT_FALSE(fs::exists(opt.out_path));
  EXPECT_EQ(CheckpointSceneNames(opt.CheckpointPath()).size(), 3u);
  // Resuming with other ablation flags is refused.
  TrainOptions wrong = opt;
  wrong.resume = true;
  wrong.joint = true;
  EXPECT_THROW(Train(data.scenes, wrong, log), twinpick::InputError);
  opt.resume = true;
  const TrainResult second = Train(data.scenes, opt, log);
  ASSERT_EQ(second.status, TrainStatus::kFinished) << log.str();
  EXPECT_EQ(second.history.size(), 2u);
  EXPECT_NE(log.str().find("resuming from"), std::string::npos);
  const auto nets = GraspNetworks::Load(opt.out_path);
  EXPECT_FALSE(nets->info().joint_training);
  EXPECT_EQ(nets->info().epochs, 2);
}

TEST(Training, OptionsOutOfRangeAreInputErrors) {
  TrainOptions opt;
  opt.out_path = "x.pt";
  opt.val_fraction = 0.0;
  EXPECT_THROW(opt.Validate(), twinpick::InputError);
  opt.val_fraction = 0.1;
  opt.epochs = 0;
  EXPECT_THROW(opt.Validate(), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::learning

namespace twinpick::planner::learning {
namespace {

TEST(Training, ReverseProcessOfAModelTrainedOnOnePoseLandsNearIt) {
  // Two copies of a scene with one valid grasp (one trains, one validates).
  const std::string dir = (fs::temp_directory_path() / ("twinpick_onepose_" + std::to_string(::getpid()))).string();
  fs::create_directories(dir);
  grasp::GraspSample s = SyntheticSample(1);
  s.grasps.resize(1);
  s.grasps[0].valid = true;
  s.grasps[0].X_WH.linear() = Eigen::AngleAxisd(2.5, Eigen::Vector3d(1, 1, 0).normalized()).toRotationMatrix();
  grasp::WriteGraspSample(s, dir + "/a.tpgs");
  grasp::WriteGraspSample(s, dir + "/b.tpgs");
  std::vector<TrainingScene> scenes;
  for (const auto& file : grasp::ListGraspSamples(dir))
    scenes.push_back(MakeTrainingScene(grasp::ReadGraspSample(file), fs::path(file).filename().string()));
  TrainOptions opt;
  opt.joint = false;
  opt.epochs = 50;
  opt.batch_scenes = 1;
  opt.threads = 1;
  opt.poses_per_scene = 256;
  opt.learning_rate = 3e-3;
  opt.seed = 2;
  opt.out_path = dir + "/nets.pt";
  opt.progress_every = 1000;
  std::ostringstream log;
  ASSERT_EQ(Train(scenes, opt, log).status, TrainStatus::kFinished);
  const auto nets = GraspNetworks::Load(opt.out_path);
  perception::TsdfGrid a, b;
  a.origin_W_m = b.origin_W_m = scenes[0].origin_W_m;
  a.values = scenes[0].scene;
  b.values = scenes[0].target;
  const DetectorVolumes v = nets->Detect(a, b);
  std::mt19937_64 rng(5);
  const auto X = SampleGraspPoses(*nets, v, 8, scenes[0].poses[0].grs_bin, rng);
  const Eigen::Isometry3d& X0 = scenes[0].poses[0].X_WH;
  double pos = 0, approach = 0, rot = 0, start = 0;
  std::mt19937_64 rng0(5);
  for (const auto& x : nets->SampleInitialPoses(v, 8, rng0)) start += (x.translation() - X0.translation()).norm() / 8;
  for (const auto& x : X) {
    pos += (x.translation() - X0.translation()).norm() / 8;
    rot += RotationLog(NearestSymmetricRotation(X0.linear(), x.linear()) * x.linear().transpose()).norm() / 8;
    approach += std::acos(std::clamp(x.linear().col(2).dot(X0.linear().col(2)), -1.0, 1.0)) / 8;
  }
  std::cout << "one-pose model: mean TCP error " << pos * 1000 << " mm (start " << start * 1000 << " mm), approach axis " << approach * 180 / M_PI
            << " deg, rotation " << rot * 180 / M_PI << " deg\n";
  EXPECT_LT(pos, 0.3 * start);
  EXPECT_LT(pos, 0.03);
  // The approach axis converges in these few steps; the turn about it (a period-pi target because of
  // the gripper symmetry) needs far more training (docs/diffusion.md), so it is not asserted here.
  EXPECT_LT(approach, 15.0 * M_PI / 180.0);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace twinpick::planner::learning
