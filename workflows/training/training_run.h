#pragma once
// One training run (`twinpick train`): load the TPGS samples of a folder, train the networks
// (planner/learning/trainer.h, checkpointed and resumable), compute the validation figures on the
// held-out split (and on another folder, --val-data), and write the JSON report beside the weights.
#include <atomic>
#include <iosfwd>
#include <string>

#include "planner/learning/trainer.h"

namespace twinpick::workflows {

// What one `twinpick train` run is given (the command's flags).
struct TrainingRun {
  std::string data, out, checkpoint, report, val_data;
  int epochs = 20, max_scenes = 0, val_samples = 8, val_sample_scenes = 60;
  bool diffusion_only = false, no_bin_conditioning = false;
  planner::learning::TrainOptions opt;
};

enum class TrainStatus { kDone, kInterrupted };

// Runs it; progress goes to log. *stop set (e.g. by SIGINT) ends training at the next batch
// with the checkpoint written: kInterrupted. Throws InputError naming the flag for bad input.
TrainStatus RunTraining(TrainingRun& run, std::ostream& log, const std::atomic<bool>* stop);

}  // namespace twinpick::workflows
