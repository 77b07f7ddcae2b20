#pragma once
// Training of the grasp networks (torch-free interface): the joint loss (detector heads + diffusion,
// the encoder receives both gradients) or the diffusion model alone (the ablation: the encoder is
// trained only through the diffusion loss, the FF heads stay at their initialisation). Adam, a
// validation split by scene, a progress line every N batches, a checkpoint (model + optimiser +
// position) after every epoch and when stopped, resume, and the final weights file.
#include <atomic>
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "planner/learning/grasp_networks.h"
#include "planner/learning/training_data.h"

namespace twinpick::planner::learning {

struct TrainOptions {
  int epochs = 20;
  bool joint = true;                // false: --diffusion-only
  bool bin_conditioning = true;     // false: --no-bin-conditioning
  double val_fraction = 0.1;        // share of the scenes held out, (0, 0.5]
  std::uint64_t seed = 1;
  int threads = 2;                  // LibTorch intra-op threads
  int batch_scenes = 4;             // scenes per batch
  int poses_per_scene = 16;         // diffusion draws per scene and batch
  double learning_rate = 5e-4;      // Adam; cosine decay to 10 % over the epochs
  double bin_dropout = 0.15;        // share of diffusion draws trained without the bin (grs_bin = -1)
  int progress_every = 10;          // batches per progress line
  int max_batches_per_epoch = 0;    // 0: all (tests use a few)
  std::string out_path;             // final weights file
  std::string checkpoint_path;      // empty: out_path + ".ckpt"
  bool resume = false;
  std::string init_weights;         // fine-tune: start from this weights file (ignored on resume)
  std::string dataset_id;
  // Throws twinpick::InputError("--<flag>", ...) for a value out of range.
  void Validate() const;
  std::string CheckpointPath() const { return checkpoint_path.empty() ? out_path + ".ckpt" : checkpoint_path; }
};

struct LossTerms {
  double validness = 0, grs = 0, rotation = 0, width = 0, diffusion = 0, total = 0;
  double critic = 0;  // pose critic BCE (issue 12)
};

struct EpochRecord {
  int epoch = 0;        // 1-based
  LossTerms train, val;
  double wall_s = 0;    // this epoch
};

enum class TrainStatus { kFinished, kInterrupted };

struct TrainResult {
  TrainStatus status = TrainStatus::kFinished;
  int epochs_done = 0;
  std::vector<EpochRecord> history;           // every epoch, also those before a resume
  std::vector<std::string> train_scenes, val_scenes;
  double wall_s = 0;                          // this run
  std::int64_t train_poses = 0;
};

// Runs (or resumes) the training on the given scenes. With opt.resume and an existing checkpoint,
// the split, the model, the optimiser and the position come from the checkpoint (scenes are
// matched by name; a missing one is an InputError). Returns kInterrupted when *stop became true
// (a checkpoint was written at the batch boundary). Writes opt.out_path when finished.
TrainResult Train(const std::vector<TrainingScene>& scenes, const TrainOptions& opt, std::ostream& log,
                  const std::atomic<bool>* stop = nullptr);

// The scene names stored in a checkpoint (empty when the file does not exist).
std::vector<std::string> CheckpointSceneNames(const std::string& checkpoint_path);

// The training losses on scenes without gradient, with noise drawn from seed (joint: all terms).
LossTerms EvaluateLosses(const GraspNetworks& nets, const std::vector<TrainingScene>& scenes, bool joint,
                         bool bin_conditioning, std::uint64_t seed);

}  // namespace twinpick::planner::learning
