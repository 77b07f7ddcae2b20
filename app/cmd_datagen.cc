// `twinpick datagen`: grasp-learning samples from the twin (app/datagen.h, docs/datagen.md).
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/datagen/datagen.h"
#include "common/input_error.h"

namespace twinpick::app {

void RegisterDatagenCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("datagen", "Generate grasp-learning data (TSDF volumes + grasp labels) from the twin");
  cmd->footer(
      "Scene i (0 <= i < --scenes) has seed S + i and scenario 1 + i % 2; it is generated with the\n"
      "training objects, rendered from cam_pick, turned into the two TSDF volumes, labelled (per-object\n"
      "grasp simulation cached in DIR/objects/<name>.json, projected into the scene) and written to\n"
      "DIR/scene_<seed>.tpgs (docs/grasp_dataset.md). Existing scene files are skipped (resume); --shard i/N\n"
      "takes the indices with i % N == shard. DIR/card.json and card.md are rewritten at the end.");
  struct Flags {
    DatagenOptions options;
    std::string shard = "0/1";
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("--out", flags->options.out_dir, "output folder (created)")->required();
  cmd->add_option("--scenes", flags->options.num_scenes, "number of scene indices, 1..1000000")->required();
  cmd->add_option("--seed", flags->options.seed, "first scene seed (scene i: seed + i)")->capture_default_str();
  cmd->add_option("--label-seed", flags->options.label_seed,
                  "seed of the per-object grasp labels (DIR/objects/<name>.json), independent of --seed")
      ->capture_default_str();
  cmd->add_option("--shard", flags->shard, "i/N: this process takes the indices with index % N == i")->capture_default_str();
  cmd->add_option("--object-set", flags->options.object_set, "train (default) or eval (held out)")->capture_default_str();
  cmd->add_option("--objects", flags->options.objects,
                  "object catalog JSON or a folder of meshes with <stem>.json descriptors (default: the shipped "
                  "catalog), e.g. assets/objects/wide/catalog.json");
  cmd->add_option("--depth-noise", flags->options.depth_noise,
                  "cam_pick noise model: none (exact render), kinect or d435 (docs/depth_noise.md)")->capture_default_str();
  cmd->add_option("--candidates", flags->options.candidates_per_object,
                  "antipodal candidates simulated per object (x 2 modes), 1..256; part of the label cache key")->capture_default_str();
  cmd->callback([flags, &exit_code] {
    DatagenOptions& o = flags->options;
    ParseShardText(flags->shard, &o.shard_index, &o.shard_count);
    o.command_line = "twinpick datagen --out " + o.out_dir + " --scenes " + std::to_string(o.num_scenes) +
                     " --seed " + std::to_string(o.seed) + " --label-seed " + std::to_string(o.label_seed) + " --shard " + flags->shard + " --object-set " +
                     o.object_set + (o.objects.empty() ? "" : " --objects " + o.objects) +
                     " --candidates " + std::to_string(o.candidates_per_object) + " --depth-noise " + o.depth_noise;
    o.Validate();
    const DatagenSummary summary = RunDatagen(o, std::cerr);
    exit_code = summary.failed > 0 ? kExitTaskFailed : kExitOk;
  });
}

}  // namespace twinpick::app
