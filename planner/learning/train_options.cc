// TrainOptions' checks (torch-free: `twinpick train` checks its flags before opening the module).
#include "planner/learning/trainer.h"
#include "common/input_error.h"

namespace twinpick::planner::learning {

void TrainOptions::Validate() const {
  if (epochs < 1 || epochs > 10000) throw twinpick::InputError("--epochs", "", "must be in [1, 10000]");
  if (!(val_fraction > 0.0 && val_fraction <= 0.5)) throw twinpick::InputError("--val-fraction", "", "must be in (0, 0.5]");
  if (threads < 1 || threads > 64) throw twinpick::InputError("--threads", "", "must be in [1, 64]");
  if (batch_scenes < 1 || batch_scenes > 64) throw twinpick::InputError("--batch", "", "must be in [1, 64]");
  if (!(learning_rate > 0.0 && learning_rate < 1.0)) throw twinpick::InputError("--lr", "", "must be in (0, 1)");
  if (out_path.empty()) throw twinpick::InputError("--out", "", "a weights file path is required");
}

}  // namespace twinpick::planner::learning
