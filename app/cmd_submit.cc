// `twinpick submit`: run an eval, grasp-eval or datagen sweep as a Slurm job array plus a merge job.
#include <iostream>
#include <memory>

#include "app/commands.h"
#include "common/input_error.h"
#include "workflows/cluster/slurm_sweep.h"

namespace twinpick::app {

void RegisterSubmitCommand(CLI::App& app, int& exit_code) {
  CLI::App* cmd = app.add_subcommand("submit", "Run an eval / grasp-eval / datagen sweep as a Slurm job array");
  cmd->footer(
      "Usage: twinpick submit --shards N --out DIR [options] -- eval|grasp-eval|datagen FLAGS...\n"
      "Writes DIR/slurm/array.sbatch (array task i runs the command with --shard i/N --out DIR/shard_<i>of<N>;\n"
      "datagen: all into DIR/dataset) and DIR/slurm/merge.sbatch (after every task: the joined table in\n"
      "DIR/merged), submits both with sbatch and records the job ids in DIR/slurm/jobs.json. A task that is\n"
      "pre-empted or fails is requeued and resumes its shard from the checkpoint. DIR must be on a filesystem\n"
      "all nodes see. Exit codes: 0 submitted, 1 sbatch failed, 2 bad input. docs/cluster.md");
  auto sweep = std::make_shared<SlurmSweep>();
  auto dry_run = std::make_shared<bool>(false);
  cmd->add_option("--shards", sweep->shards, "array tasks N, in [1, 1000]")->required();
  cmd->add_option("--out", sweep->out_dir, "sweep folder (shards, merged table, slurm/ scripts and logs)")->required();
  cmd->add_option("--partition", sweep->partition, "Slurm partition (default: the cluster's)");
  cmd->add_option("--time", sweep->time_limit, "time limit per task (sbatch --time)")->capture_default_str();
  cmd->add_option("--cpus-per-task", sweep->cpus_per_task, "cores per task, in [1, 256] (eval: its --threads)")
      ->capture_default_str();
  cmd->add_option("--mem", sweep->memory, "memory per task (sbatch --mem)")->capture_default_str();
  cmd->add_option("--max-retries", sweep->max_retries, "requeues of a task that fails (not bad input), in [0, 20]")
      ->capture_default_str();
  cmd->add_option("--sbatch-arg", sweep->sbatch_args, "another #SBATCH option, e.g. --account=lab (repeatable)");
  cmd->add_option("--program", sweep->program, "the twinpick the nodes run (default: this one)");
  cmd->add_flag("--dry-run", *dry_run, "write the scripts and print the sbatch commands; submit nothing");
  // Everything after -- : the sweep's command and its flags.
  auto rest = std::make_shared<std::vector<std::string>>();
  cmd->add_option("sweep", *rest, "after --: eval|grasp-eval|datagen and its flags")->expected(-1);
  cmd->callback([rest, sweep, dry_run, &exit_code]() {
    if (rest->empty()) throw twinpick::InputError("submit", "command", "give the sweep after --: eval, grasp-eval or datagen FLAGS...");
    sweep->command = rest->front();
    sweep->args.assign(rest->begin() + 1, rest->end());
    sweep->Validate();
    try {
      SubmitSweep(*sweep, *dry_run, std::cout);
    } catch (const std::runtime_error& e) {
      if (dynamic_cast<const twinpick::InputError*>(&e) != nullptr) throw;
      std::cerr << "twinpick submit: " << e.what() << "\n";
      exit_code = kExitTaskFailed;
      return;
    }
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
