#include "workflows/cluster/slurm_sweep.h"

#include <cstdio>
#include <filesystem>
#include <ostream>
#include <regex>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "twin/atomic_file.h"
#include "twin/data_paths.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;

// The flags the sweep sets itself, per shard.
bool IsReservedFlag(const std::string& arg) {
  for (const char* flag : {"--shard", "--out", "--merge", "--threads"}) {
    const std::string f = flag;
    if (arg == f || arg.rfind(f + "=", 0) == 0) return true;
  }
  return false;
}

std::string Join(const std::vector<std::string>& words) {
  std::string s;
  for (const auto& w : words) s += " " + ShellQuote(w);
  return s;
}

// Runs a command, returns its stdout; throws with its output when it exits non-zero.
std::string RunCapture(const std::string& command) {
  FILE* pipe = popen((command + " 2>&1").c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("cannot run: " + command);
  std::string out;
  char buf[512];
  while (fgets(buf, sizeof(buf), pipe) != nullptr) out += buf;
  const int status = pclose(pipe);
  if (status != 0) throw std::runtime_error("`" + command + "` failed: " + out);
  while (!out.empty() && (out.back() == '\n' || out.back() == '\r')) out.pop_back();
  return out;
}

// sbatch --parsable prints "<id>" or "<id>;<cluster>".
std::string JobId(const std::string& parsable) {
  const std::string id = parsable.substr(0, parsable.find(';'));
  if (!std::regex_match(id, std::regex("[0-9]+"))) throw std::runtime_error("sbatch printed no job id: " + parsable);
  return id;
}

// The #SBATCH header shared by both scripts.
std::string Header(const SlurmSweep& s, const std::string& name, const std::string& log) {
  std::ostringstream h;
  h << "#!/bin/bash\n"
    << "# Written by `twinpick submit` (docs/cluster.md); submit again with sbatch to rerun.\n"
    << "#SBATCH --job-name=" << name << "\n"
    << "#SBATCH --output=" << log << "\n"
    << "#SBATCH --open-mode=append\n"
    << "#SBATCH --time=" << s.time_limit << "\n"
    << "#SBATCH --mem=" << s.memory << "\n";
  if (!s.partition.empty()) h << "#SBATCH --partition=" << s.partition << "\n";
  for (const auto& a : s.sbatch_args) h << "#SBATCH " << a << "\n";
  return h.str();
}

}  // namespace

std::string ShellQuote(const std::string& word) {
  if (!word.empty() && std::regex_match(word, std::regex("[A-Za-z0-9_./:=,+@%-]+"))) return word;
  std::string q = "'";
  for (char c : word) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

void SlurmSweep::Validate() {
  if (command != "eval" && command != "grasp-eval" && command != "datagen")
    throw InputError("submit", "command", "'" + command + "' is not one of: eval, grasp-eval, datagen (give it after --)");
  for (const auto& a : args)
    if (IsReservedFlag(a))
      throw InputError("submit", a,
                       "is set per shard by the sweep (--out: folders under the sweep's --out; --threads: "
                       "--cpus-per-task); leave it out");
  if (shards < 1 || shards > 1000) throw InputError("--shards", "shards", std::to_string(shards) + " outside [1, 1000]");
  if (out_dir.empty()) throw InputError("--out", "out", "needs the sweep folder (on the filesystem every node sees)");
  if (cpus_per_task < 1 || cpus_per_task > 256)
    throw InputError("--cpus-per-task", "cpus_per_task", std::to_string(cpus_per_task) + " outside [1, 256]");
  if (max_retries < 0 || max_retries > 20)
    throw InputError("--max-retries", "max_retries", std::to_string(max_retries) + " outside [0, 20]");
  if (!std::regex_match(time_limit, std::regex("([0-9]+-)?[0-9]{1,3}(:[0-9]{2}){0,2}")))
    throw InputError("--time", "time", "'" + time_limit + "' is not a Slurm time (MM, HH:MM:SS or D-HH:MM:SS)");
  if (!std::regex_match(memory, std::regex("[0-9]+[KMGT]?")))
    throw InputError("--mem", "mem", "'" + memory + "' is not a Slurm memory size (e.g. 8G, 4000M)");
  for (const auto& a : sbatch_args)
    if (a.rfind("--", 0) != 0 || a.find('\n') != std::string::npos)
      throw InputError("--sbatch-arg", "sbatch_arg", "'" + a + "' must be one --option[=value]");
  out_dir = fs::absolute(out_dir).lexically_normal().string();
  if (program.empty()) program = twin::ExecutableDir() + "/twinpick";
  program = fs::absolute(program).lexically_normal().string();
  if (!fs::is_regular_file(program)) throw InputError("--program", "program", "no twinpick at " + program);
}

std::string SlurmSweep::ShardDir(int i) const {
  if (command == "datagen") return out_dir + "/dataset";
  return out_dir + "/shard_" + std::to_string(i) + "of" + std::to_string(shards);
}

std::string SlurmSweep::MergedDir() const { return command == "datagen" ? out_dir + "/dataset" : out_dir + "/merged"; }

std::string ArrayScript(const SlurmSweep& s) {
  std::ostringstream b;
  b << Header(s, "twinpick-" + s.command, s.out_dir + "/slurm/logs/shard_%a.log")
    << "#SBATCH --array=0-" << (s.shards - 1) << "\n"
    << "#SBATCH --cpus-per-task=" << s.cpus_per_task << "\n"
    << "#SBATCH --requeue\n"
    << "set -uo pipefail\n\n"
    << "# One shard per array task; a requeued task runs the same shard and resumes from its checkpoint.\n"
    << "i=${SLURM_ARRAY_TASK_ID:?run this script with sbatch}\n"
    << "n=" << s.shards << "\n"
    << "restart=${SLURM_RESTART_COUNT:-0}\n"
    << "echo \"twinpick submit: shard $i/$n on $(hostname), restart $restart, $(date -u +%FT%TZ)\"\n";
  // Shard folder per task (eval / grasp-eval) or the one dataset folder (datagen).
  const std::string dir = s.command == "datagen" ? ShellQuote(s.ShardDir(0))
                                                  : ShellQuote(s.out_dir) + "/shard_${i}of${n}";
  b << ShellQuote(s.program) << " " << s.command << Join(s.args) << " --shard \"$i/$n\" --out " << dir;
  if (s.command == "eval") b << " --threads \"${SLURM_CPUS_PER_TASK:-1}\"";
  b << "\nstatus=$?\n"
    << "# Bad input (2) fails for good; anything else but success requeues the task (at most " << s.max_retries
    << " times).\n"
    << "if [ \"$status\" -ne 0 ] && [ \"$status\" -ne 2 ] && [ \"$restart\" -lt " << s.max_retries << " ]; then\n"
    << "  echo \"twinpick submit: shard $i exited $status; requeueing it (restart $((restart + 1)) of " << s.max_retries
    << ")\"\n"
    << "  scontrol requeue \"${SLURM_ARRAY_JOB_ID}_${i}\"\n"
    << "fi\n"
    << "exit \"$status\"\n";
  return b.str();
}

std::string MergeScript(const SlurmSweep& s) {
  std::ostringstream b;
  b << Header(s, "twinpick-" + s.command + "-merge", s.out_dir + "/slurm/logs/merge.log")
    << "#SBATCH --cpus-per-task=1\n"
    << "set -euo pipefail\n\n"
    << "echo \"twinpick submit: merge on $(hostname), $(date -u +%FT%TZ)\"\n";
  if (s.command == "datagen") {
    // Every shard wrote into the one dataset folder: the same command without --shard finds every
    // scene present (skips them) and rewrites the dataset card over all of them.
    b << "exec " << ShellQuote(s.program) << " datagen" << Join(s.args) << " --out " << ShellQuote(s.MergedDir()) << "\n";
  } else {
    b << "exec " << ShellQuote(s.program) << " " << s.command << " --merge";
    for (int i = 0; i < s.shards; ++i) b << " " << ShellQuote(s.ShardDir(i));
    b << " --out " << ShellQuote(s.MergedDir()) << "\n";
  }
  return b.str();
}

SubmittedSweep SubmitSweep(const SlurmSweep& sweep, bool dry_run, std::ostream& log) {
  SubmittedSweep r;
  const fs::path slurm_dir = fs::path(sweep.out_dir) / "slurm";
  fs::create_directories(slurm_dir / "logs");
  r.array_script = (slurm_dir / "array.sbatch").string();
  r.merge_script = (slurm_dir / "merge.sbatch").string();
  twin::WriteFileAtomic(r.array_script, ArrayScript(sweep));
  twin::WriteFileAtomic(r.merge_script, MergeScript(sweep));
  fs::permissions(r.array_script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  fs::permissions(r.merge_script, fs::perms::owner_exec | fs::perms::group_exec, fs::perm_options::add);
  log << "twinpick submit: wrote " << r.array_script << " (" << sweep.shards << " task(s)) and " << r.merge_script << "\n";
  if (dry_run) {
    log << "twinpick submit: dry run; submit with:\n  id=$(sbatch --parsable " << r.array_script << ")\n"
        << "  sbatch --dependency=afterany:$id " << r.merge_script << "\n";
    return r;
  }
  // The array, then the merge once every task has ended (it reports any shard without results).
  r.array_job_id = JobId(RunCapture("sbatch --parsable " + ShellQuote(r.array_script)));
  r.merge_job_id =
      JobId(RunCapture("sbatch --parsable --dependency=afterany:" + r.array_job_id + " " + ShellQuote(r.merge_script)));
  const nlohmann::json jobs = {{"array_job", r.array_job_id}, {"merge_job", r.merge_job_id},
                               {"command", sweep.command},    {"args", sweep.args},
                               {"shards", sweep.shards},      {"program", sweep.program},
                               {"merged", sweep.MergedDir()}, {"logs", (slurm_dir / "logs").string()}};
  twin::WriteFileAtomic((slurm_dir / "jobs.json").string(), jobs.dump(2) + "\n");
  log << "twinpick submit: array job " << r.array_job_id << ", merge job " << r.merge_job_id << " (after the array); "
      << "results: " << sweep.MergedDir() << "; logs: " << (slurm_dir / "logs").string() << "\n";
  return r;
}

}  // namespace twinpick::workflows
