// `twinpick eval`: the clutter protocol over many scenes (or --merge: join evaluation folders).
#include <iostream>

#include "app/commands.h"
#include "workflows/evaluation/eval_merge.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/validation/replay_pipeline.h"
#include "common/input_error.h"

namespace twinpick::app {

void RegisterEvalCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("eval", "Clutter-protocol evaluation of a planner over many scenes; results table");
  cmd->footer(
      "For scenes k = 0 .. M-1 (seed S+k, 1-5 held-out objects): plan the pick-and-place of the object with\n"
      "the highest centroid, execute it in the twin with physics, judge it; a placed object is removed, the\n"
      "rest re-settle and the next target is planned; 2 consecutive failures end a scene. SR = successes /\n"
      "trials, CR = successes / objects. Failure classes: no candidate, invalid grasp, IK, trajectory, PRM,\n"
      "drop, tipped, not on rack, off target, not released, robot contact, other (docs/results.md).\n"
      "Writes OUT/results.md, OUT/results.json, OUT/time_histogram.png; OUT/checkpoint.jsonl resumes the\n"
      "same command after an interruption. --shard i/N runs the scenes k with k % N == i; join the shards'\n"
      "folders (and other evaluations, e.g. the other planner) with: twinpick eval --merge DIR... --out OUT.\n"
      "Exit 0 when it ran (whatever the success ratio), 2 bad input.");
  auto config = std::make_shared<EvaluationConfig>();
  auto shard = std::make_shared<std::string>("0/1");
  auto merge = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--planner", config->planner, "oracle, scripted, diffusion or baseline")->capture_default_str();
  cmd->add_option("--scenario", config->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--scenes", config->scenes, "number of scenes M, in [1, 100000]")->capture_default_str();
  cmd->add_option("--seed", config->seed, "first seed S")->capture_default_str();
  cmd->add_option("--min-objects", config->min_objects, "fewest objects per scene, in [1, 5]")->capture_default_str();
  cmd->add_option("--max-objects", config->max_objects, "most objects per scene, in [--min-objects, 5]")->capture_default_str();
  cmd->add_option("--shard", *shard, "i/N: this run does the scenes k with k % N == i")->capture_default_str();
  cmd->add_option("--threads", config->threads,
                  "perception planners' threads (diffusion: the candidates; both: the perception stage and the motion's two sides), 0 = all "
                  "cores (results do not depend on it; give 1 to each of several shards run side by side)")
      ->capture_default_str();
  cmd->add_option("--out", config->out_dir,
                  "results folder (default: recordings/eval_<planner>_s<N>_seed<S>_n<M>[_shard<i>of<N>])");
  cmd->add_flag("--record", config->record, "also write a run directory (log + video) per trial under OUT/runs");
  cmd->add_flag("--no-grs-sort", config->no_grs_sort, "ablation (diffusion): survivors not sorted by GRS");
  cmd->add_flag("--no-valid-mask", config->no_valid_mask, "ablation (diffusion): no validness mask");
  cmd->add_flag("--no-pose-critic", config->no_pose_critic,
                "ablation (diffusion): do not apply the weights' pose critic (docs/networks.md)");
  cmd->add_flag("--no-bin-conditioning", config->no_bin_conditioning, "ablation (diffusion): no GRS-bin conditioning");
  cmd->add_flag("--no-hand-region-order", config->no_hand_region_order,
                "ablation (diffusion): survivors not ordered by the hand-region check (docs/pickplace.md)");
  cmd->add_flag("--no-pad-overlap-order", config->no_pad_overlap_order,
                "ablation (diffusion): the hand-region order ignores how far the target reaches into the pads");
  cmd->add_flag("--no-hand-region-defer", config->no_hand_region_defer,
                "ablation (diffusion): a bin tries its survivors that failed the hand-region check before the next bin");
  cmd->add_option("--weights", config->weights, "network weights file (diffusion / baseline), e.g. the detector-free model");
  cmd->add_flag("--preplace-refine", config->preplace_refine,
                "re-estimate the object's pose in the hand at the rack camera and re-solve the place");
  cmd->add_option("--depth-noise", config->depth_noise,
                  "depth-camera noise of the perception planners' frames: none, kinect or d435 (docs/depth_noise.md)")
      ->capture_default_str();
  cmd->add_option("--pose-error", config->pose_error,
                  "target pose estimate error (sigma): none, default = 3,3,1 or MM,YAW_DEG,TILT_DEG")
      ->capture_default_str();
  cmd->add_option("--objects,--catalog", config->catalog,
                  "object catalog JSON (its \"eval\" objects make the scenes) or a folder of meshes with <stem>.json "
                  "descriptors (default: the shipped held-out set), e.g. assets/objects/wide/catalog.json or "
                  "assets/objects/ycb_shared.json");
  cmd->add_option("--validate-trials", config->validate_trials,
                  "diffusion / baseline: validate each candidate plan with N perturbed runs in the perceived twin of the "
                  "capture before executing it, [0, 10000] (0 = off; docs/validation.md)")
      ->capture_default_str();
  cmd->add_option("--validate-min-success", config->validate_min_success,
                  "--validate-trials: the 95 % lower bound a plan needs, [0, 1]")
      ->capture_default_str();
  cmd->add_option("--max-validations", config->validate_max_plans, "--validate-trials: plans validated per trial, [1, 64]")
      ->capture_default_str();
  cmd->add_option("--ff-threshold", config->ff_threshold,
                  "baseline: the FF detector's quality threshold, [0, 1] (default: the planner's 0.7; docs/results.md)");
  cmd->add_option("--critic-threshold", config->critic_threshold,
                  "diffusion: the pose critic's probability a survivor needs, [0, 1] (default: the planner's 0.5; "
                  "docs/results.md)");
  cmd->add_option("--denoising-steps", config->denoising_steps,
                  "diffusion: reverse steps over the network's 100-step schedule, [1, 100] (default: the planner's; "
                  "docs/benchmarks.md)");
  cmd->add_option("--merge", *merge, "join these evaluation folders into --out instead of running")->expected(1, -1);
  auto allow_mismatch = std::make_shared<bool>(false);
  cmd->add_flag("--allow-provenance-mismatch", *allow_mismatch,
                "--merge: join folders written by different builds or with different weights / objects (noted in the table)");
  cmd->callback([config, shard, merge, allow_mismatch, &exit_code]() {
    if (!merge->empty()) {
      if (config->out_dir.empty()) throw twinpick::InputError("--out", "out", "--merge needs --out, the merged folder");
      const auto groups = MergeEvaluations(*merge, *allow_mismatch);
      WriteMergedResults(config->out_dir, groups);
      std::cout << SummaryTableHeader();
      for (const auto& g : groups)
        std::cout << SummaryTableRow(g.config.Label() + (g.complete ? "" : " (INCOMPLETE)"), Summarise(g.trials));
      std::cout << "\nmerged " << merge->size() << " folder(s) into " << groups.size() << " evaluation(s): "
                << config->out_dir << "/results.md\n";
      exit_code = kExitOk;
      return;
    }
    ParseShard(*shard, config.get());
    if (config->out_dir.empty()) {
      config->out_dir = DefaultRecordingsDir() + "/eval_" + config->planner + "_s" + std::to_string(config->scenario) +
                        "_seed" + std::to_string(config->seed) + "_n" + std::to_string(config->scenes);
      if (config->shard_count > 1)
        config->out_dir += "_shard" + std::to_string(config->shard_index) + "of" + std::to_string(config->shard_count);
    }
    config->Validate();
    std::cerr << "twinpick eval: " << config->Label() << ", " << config->scenes << " scene(s) from seed " << config->seed
              << (config->shard_count > 1 ? ", shard " + *shard : std::string()) << " -> " << config->out_dir << "\n";
    const auto trials = RunEvaluation(*config, std::cerr);
    std::cout << SummaryTableHeader() << SummaryTableRow(config->Label(), Summarise(trials));
    std::cout << "\nresults: " << config->out_dir << "/results.md\n";
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
