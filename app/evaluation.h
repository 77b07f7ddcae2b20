#pragma once
// The single-pick evaluation: for each of M scenes (seeds S .. S+M-1) plan the target's
// pick-and-place, execute it in the twin, judge it, and classify every failure. Results are
// checkpointed per scene (a re-run of the same command resumes) and summarised as Markdown
// and JSON.
#include <ostream>
#include <string>
#include <vector>

namespace twinpick::app {

struct EvaluationConfig {
  std::string planner = "oracle";
  int scenario = 1;
  int scenes = 50;
  unsigned long long seed = 0;
  std::string out_dir;            // results folder (created; holds checkpoint.jsonl, results.md/json)
  bool record = false;            // also write a run directory (log, no video) per trial
  void Validate() const;          // throws twin::InputError naming the flag
};

struct TrialResult {
  unsigned long long seed = 0;
  int objects = 0;
  std::string target;             // object name
  std::string outcome;            // "success" or a failure class
  std::string message;
  double plan_s = 0.0;
  double motion_s = 0.0;          // plan duration of the trajectory [s]
  std::vector<std::pair<std::string, double>> stage_s;  // planning time per stage
};

// Runs (or resumes) the evaluation; returns the trials in seed order.
std::vector<TrialResult> RunEvaluation(const EvaluationConfig& config, std::ostream& progress);

// Markdown table of the summary (success rate, failure classes, time per stage median / p95).
std::string SummaryMarkdown(const EvaluationConfig& config, const std::vector<TrialResult>& trials);

}  // namespace twinpick::app
