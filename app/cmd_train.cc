// `twinpick train --data DIR --out PATH`: train the grasp networks on TPGS scene samples (joint
// detector + diffusion loss, or the diffusion model alone), with checkpoints, resume and a report.
#include <atomic>
#include <csignal>
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "common/input_error.h"
#include "workflows/training/training_run.h"

namespace twinpick::app {

namespace {

std::atomic<bool> g_stop{false};
extern "C" void OnSigint(int) { g_stop = true; }

}  // namespace

void RegisterTrainCommand(CLI::App& app, int& exit_code) {
  auto f = std::make_shared<TrainingRun>();
  CLI::App* cmd = app.add_subcommand("train", "Train the grasp networks (detector + SE(3) diffusion) on TPGS samples");
  cmd->add_option("--data", f->data, "folder of scene samples (*.tpgs, `twinpick datagen`)")->required();
  cmd->add_option("--out", f->out, "weights file to write (atomically)")->required();
  cmd->add_option("--epochs", f->epochs, "epochs, [1, 10000] (default 20)");
  cmd->add_flag("--diffusion-only", f->diffusion_only, "train the diffusion model alone (ablation: no detector loss)");
  cmd->add_flag("--no-bin-conditioning", f->no_bin_conditioning, "ablation: the GRS-bin input is always zero");
  cmd->add_flag("--resume", f->opt.resume, "continue from the checkpoint (same scenes, model, optimiser, position)");
  cmd->add_option("--init", f->opt.init_weights,
                  "fine-tune: start from this weights file instead of a random initialisation (a --resume run "
                  "continues from its checkpoint instead)");
  cmd->add_option("--val-fraction", f->opt.val_fraction, "share of scenes held out for validation, (0, 0.5] (default 0.1)");
  cmd->add_option("--seed", f->opt.seed, "seed of the initialisation, split and noise (default 1)");
  cmd->add_option("--threads", f->opt.threads, "LibTorch intra-op threads, [1, 64] (default 2)");
  cmd->add_option("--checkpoint", f->checkpoint, "checkpoint file (default: <out>.ckpt)");
  cmd->add_option("--report", f->report, "JSON report (default: <out>.report.json)");
  cmd->add_option("--batch", f->opt.batch_scenes, "scenes per batch, [1, 64] (default 4)");
  cmd->add_option("--lr", f->opt.learning_rate, "Adam learning rate, (0, 1) (default 5e-4)");
  cmd->add_option("--poses-per-scene", f->opt.poses_per_scene, "diffusion draws per scene and batch (default 16)");
  cmd->add_option("--max-scenes", f->max_scenes, "use the first N samples only (0: all)");
  cmd->add_option("--max-batches", f->opt.max_batches_per_epoch, "batches per epoch at most (0: all)");
  cmd->add_option("--progress-every", f->opt.progress_every, "batches per progress line (default 10)");
  cmd->add_option("--val-data", f->val_data,
                  "after training, also report the validation figures and losses on this folder's scenes (e.g. "
                  "held-out shapes: `twinpick datagen --object-set eval`)");
  cmd->add_option("--val-samples", f->val_samples, "SampleGraspPoses outputs per validation scene (default 8)");
  cmd->callback([f, &exit_code] {
    try {
      // Ctrl-C stops at the next batch with the checkpoint written (resume with --resume).
      g_stop = false;
      auto previous = std::signal(SIGINT, OnSigint);
      const TrainStatus status = RunTraining(*f, std::cout, &g_stop);
      std::signal(SIGINT, previous);
      exit_code = status == TrainStatus::kDone ? kExitOk : kExitTaskFailed;
    } catch (const twinpick::InputError& e) {
      std::cerr << "error: " << e.what() << "\n";
      exit_code = kExitBadInput;
    }
  });
}

}  // namespace twinpick::app
