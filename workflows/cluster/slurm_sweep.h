#pragma once
// `twinpick submit`: an eval, grasp-eval or datagen sweep as a Slurm job array -- one array task
// per shard (SLURM_ARRAY_TASK_ID -> --shard i/N), requeued on pre-emption or failure (the
// shard resumes from its checkpoint), and a merge job that runs after every task has ended
// and writes the joined table. docs/cluster.md.
#include <iosfwd>
#include <string>
#include <vector>

namespace twinpick::workflows {

struct SlurmSweep {
  std::string command;                // eval, grasp-eval or datagen
  std::vector<std::string> args;      // its flags, without --shard / --out / --merge / --threads
  int shards = 4;                     // N array tasks, in [1, 1000]
  std::string out_dir;                // the sweep folder (absolute after Validate; on the shared filesystem)
  std::string program;                // the twinpick the nodes run ("" = this executable)
  std::string partition;              // "" = the cluster's default
  std::string time_limit = "04:00:00";  // per task, sbatch --time
  int cpus_per_task = 2;              // sbatch --cpus-per-task; eval gets --threads of it
  std::string memory = "8G";          // sbatch --mem
  int max_retries = 2;                // a task that exits neither 0 nor 2 (bad input) requeues itself this often
  std::vector<std::string> sbatch_args;  // more #SBATCH lines, as given (e.g. --account=X)

  // Throws InputError naming the flag and the allowed range (or the forbidden passthrough flag);
  // makes out_dir and program absolute.
  void Validate();
  std::string ShardDir(int i) const;  // eval / grasp-eval: OUT/shard_<i>of<N>; datagen: OUT/dataset
  std::string MergedDir() const;      // eval / grasp-eval: OUT/merged; datagen: OUT/dataset
};

std::string ArrayScript(const SlurmSweep& sweep);  // OUT/slurm/array.sbatch
std::string MergeScript(const SlurmSweep& sweep);  // OUT/slurm/merge.sbatch

struct SubmittedSweep {
  std::string array_job_id;  // "" for a dry run
  std::string merge_job_id;
  std::string array_script, merge_script;
};

// Writes both scripts (and OUT/slurm/logs/), then -- unless dry_run -- submits the array with
// sbatch and the merge with --dependency=afterany:<array>, and records OUT/slurm/jobs.json.
// Throws std::runtime_error with sbatch's own message when submission fails.
SubmittedSweep SubmitSweep(const SlurmSweep& sweep, bool dry_run, std::ostream& log);

// One shell word: single-quoted unless it is made of safe characters only.
std::string ShellQuote(const std::string& word);

}  // namespace twinpick::workflows
