// `twinpick eval`: plan, execute and judge the target pick-and-place over many scenes.
#include <iostream>

#include "app/commands.h"
#include "app/evaluation.h"
#include "app/replay_pipeline.h"

namespace twinpick::app {

void RegisterEvalCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("eval", "Plan + execute + judge the target pick over many scenes; results table");
  cmd->footer(
      "For seeds S .. S+M-1: generate the scene, plan the target's pick-and-place, execute it in the twin,\n"
      "judge it, classify failures (no grasp, IK, trajectory, PRM, drop, tipped, not on rack, off target,\n"
      "robot contact). Writes OUT/results.md and OUT/results.json; OUT/checkpoint.jsonl lets the same\n"
      "command resume after an interruption. Exit 0 when it ran (whatever the success rate), 2 bad input.");
  auto config = std::make_shared<EvaluationConfig>();
  cmd->add_option("--planner", config->planner, "oracle or scripted")->capture_default_str();
  cmd->add_option("--scenario", config->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--scenes", config->scenes, "number of scenes M")->capture_default_str();
  cmd->add_option("--seed", config->seed, "first seed S")->capture_default_str();
  cmd->add_option("--out", config->out_dir, "results folder (default: recordings/eval_<planner>_s<N>_seed<S>_n<M>)");
  cmd->add_flag("--record", config->record, "also write a run directory (log + CSV, no video) per trial");
  cmd->callback([config, &exit_code]() {
    if (config->out_dir.empty())
      config->out_dir = DefaultRecordingsDir() + "/eval_" + config->planner + "_s" + std::to_string(config->scenario) +
                        "_seed" + std::to_string(config->seed) + "_n" + std::to_string(config->scenes);
    std::cerr << "twinpick eval: planner " << config->planner << ", scenario " << config->scenario << ", "
              << config->scenes << " scene(s) from seed " << config->seed << " -> " << config->out_dir << "\n";
    const auto trials = RunEvaluation(*config, std::cerr);
    std::cout << SummaryMarkdown(*config, trials).substr(0, 2000);
    std::cout << "\nresults: " << config->out_dir << "/results.md\n";
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
