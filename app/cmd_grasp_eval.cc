// `twinpick grasp-eval`: the floating-hand grasp benchmark of the FF or the diffusion detector.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "workflows/evaluation/grasp_eval_merge.h"
#include "workflows/evaluation/grasp_evaluation.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/validation/replay_pipeline.h"
#include "planner/learning/grasp_networks.h"
#include "common/input_error.h"

namespace twinpick::app {

void RegisterGraspEvalCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("grasp-eval", "Floating-hand grasp evaluation (VGN-like) of the FF or diffusion detector");
  cmd->footer(
      "For scenes k = 0 .. M-1 (seed S+k): 1-5 held-out objects (eval set) in the scenario-1 pick square;\n"
      "cam_pick is rendered, both TSDF volumes are built around the target (highest centroid), the networks\n"
      "detect, and ONE grasp is tried with the floating 2F-85 (no arm): ff = the best FF grasp by quality;\n"
      "diffusion = --samples poses per GRS bin from the highest bin down, kept when the TCP voxel's validness\n"
      ">= 0.5, the highest predicted GRS wins. Writes OUT/results.md, OUT/results.json; OUT/checkpoint.jsonl\n"
      "resumes the same command. --shard i/N runs the scenes k with k % N == i; join the shards with\n"
      "twinpick grasp-eval --merge DIR... --out OUT. Exit 0 when it ran (whatever the success rate), 2 bad input.\n"
      "docs/grasp_eval.md, docs/cluster.md");
  auto config = std::make_shared<GraspEvalConfig>();
  config->detector.clear();
  cmd->add_option("--detector", config->detector, "ff or diffusion (required unless --merge)");
  cmd->add_option("--scenes", config->scenes, "number of scenes M, in [1, 100000]")->capture_default_str();
  cmd->add_option("--seed", config->seed, "first scene seed S")->capture_default_str();
  cmd->add_option("--weights", config->weights, "network weights (default: assets/models/grasp_networks.pt)");
  cmd->add_option("--out", config->out_dir, "results folder (default: recordings/grasp-eval-<detector>-s<S>-m<M>)");
  cmd->add_option("--depth-noise", config->depth_noise, "cam_pick noise model: none, kinect or d435 (docs/depth_noise.md)")
      ->capture_default_str();
  cmd->add_option("--samples", config->samples, "diffusion: poses sampled per GRS bin, in [1, 4096]")->capture_default_str();
  // Test-only: freshly initialised networks instead of a weights file (marked UNTRAINED everywhere).
  cmd->add_option("--untrained-seed", config->untrained_seed, "")->group("");
  cmd->add_option("--objects", config->objects,
                  "object catalog JSON or folder of meshes with <stem>.json descriptors; its \"eval\" objects make the "
                  "scenes (default: the shipped held-out set), e.g. assets/objects/wide/catalog.json");
  cmd->add_flag("--no-pose-critic", [config](std::int64_t) { config->pose_critic = false; },
                "diffusion: mask by the voxel validness only, not by the weights' pose critic");
  cmd->add_option("--quality-threshold", config->quality_threshold,
                  "ff: the smoothed validness a grasp needs, in [0, 1] (below it for every voxel: no detection; VGN's 0.9 "
                  "until 2026-12-21)")
      ->capture_default_str();
  cmd->add_option("--selection", config->selection,
                  "diffusion: how the grasp is chosen among the masked samples: checked (the hand-region check, then an "
                  "approach clear of the camera's points, then the pose critic), planner (the diffusion planner's "
                  "hand-region order, then GRS) or grs (highest GRS); docs/grasp_eval.md")
      ->capture_default_str();
  cmd->add_option("--mask-stats", config->mask_stats,
                  "diffusion: per scene, try this many unmasked top-bin samples in the floating hand and report the "
                  "masks' precision / recall, in [0, 64]")
      ->capture_default_str();
  auto shard = std::make_shared<std::string>("0/1");
  cmd->add_option("--shard", *shard, "i/N: this run does the scenes k with k % N == i")->capture_default_str();
  auto merge = std::make_shared<std::vector<std::string>>();
  cmd->add_option("--merge", *merge, "join these shard folders into --out instead of running")->expected(1, -1);
  auto allow_mismatch = std::make_shared<bool>(false);
  cmd->add_flag("--allow-provenance-mismatch", *allow_mismatch,
                "--merge: join folders written by different builds or with different weights / objects");
  cmd->callback([config, shard, merge, allow_mismatch, &exit_code]() {
    if (!merge->empty()) {
      const GraspEvalMergeSummary m = MergeGraspEvaluations(*merge, config->out_dir, *allow_mismatch);
      std::cout << "twinpick grasp-eval: merged " << m.shards << " of " << m.shard_count << " shard(s), " << m.trials
                << " scene(s)" << (m.complete ? "" : " (INCOMPLETE)") << " into " << config->out_dir << "/results.md\n";
      exit_code = kExitOk;
      return;
    }
    // --merge needs no --detector (the shards' results say what ran); a run does.
    if (config->detector.empty()) throw twinpick::InputError("--detector", "detector", "is required: ff or diffusion");
    ParseShardText(*shard, &config->shard_index, &config->shard_count);
    if (config->untrained_seed < -1) {
      throw twinpick::InputError("--untrained-seed", "untrained_seed", "must be >= 0");
    }
    if (config->Untrained() && !config->weights.empty()) {
      throw twinpick::InputError("--untrained-seed", "untrained_seed", "cannot be combined with --weights");
    }
    if (config->out_dir.empty()) {
      config->out_dir = DefaultRecordingsDir() + "/grasp-eval-" + config->detector + "-s" + std::to_string(config->seed) +
                        "-m" + std::to_string(config->scenes);
      if (config->shard_count > 1)
        config->out_dir += "-shard" + std::to_string(config->shard_index) + "of" + std::to_string(config->shard_count);
    }
    config->Validate();

    // The networks: trained weights, or (tests) untrained ones, said loudly.
    std::unique_ptr<planner::learning::GraspNetworks> nets;
    std::string label;
    if (config->Untrained()) {
      nets = planner::learning::GraspNetworks::CreateUntrained(static_cast<std::uint64_t>(config->untrained_seed));
      label = "UNTRAINED (CreateUntrained seed " + std::to_string(config->untrained_seed) + ")";
      std::cerr << "twinpick grasp-eval: WARNING: UNTRAINED networks (seed " << config->untrained_seed
                << "): the results test the pipeline only\n";
    } else {
      nets = planner::learning::GraspNetworks::Load(config->WeightsPath());
      label = config->WeightsPath();
    }
    std::cerr << "twinpick grasp-eval: " << config->detector << " detector, " << config->scenes << " scene(s) from seed "
              << config->seed << ", networks " << label << "\n";

    const auto trials = RunGraspEvaluation(*config, *nets, label, std::cerr);
    const GraspEvalSummary s = SummariseGraspTrials(trials);
    std::cout << "twinpick grasp-eval: " << config->detector << (config->Untrained() ? " (UNTRAINED networks)" : "") << ": "
              << s.successes << "/" << s.trials << " successes (" << 100.0 * s.success_rate << " %); wrote "
              << config->out_dir << "/results.md\n";
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
