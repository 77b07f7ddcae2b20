#pragma once
// `twinpick eval --merge DIR...`: join the results of evaluation folders (the shards of one
// evaluation run on several machines, and other evaluations beside them, e.g. both planners)
// into one table: one group per configuration (shard left out), its shards' trials combined.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "workflows/evaluation/evaluation.h"

namespace twinpick::workflows {

struct MergedEvaluation {
  EvaluationConfig config;          // the group's configuration, shard 0/1
  std::vector<TrialRecord> trials;  // every shard's trials, in (scene, trial) order
  std::vector<int> shards;          // shard indices merged
  int shard_count = 1;
  bool complete = false;            // every shard 0..N-1 present
  std::vector<std::string> dirs;    // where they came from
  nlohmann::json provenance;        // the first shard's (workflows/report/provenance.h)
  std::vector<std::string> provenance_differences;  // "DIR: field: a vs b", when joined anyway
};

// Reads DIR/results.json of every folder and groups them. Throws twinpick::InputError naming the
// folder for a missing or malformed results.json, a shard given twice, shards of one
// evaluation that disagree on the shard count, or -- unless allow_provenance_mismatch -- a
// folder whose provenance differs from the first folder's in a field results depend on
// (program version, git commit, build type, weights or catalogue hash), naming the field.
std::vector<MergedEvaluation> MergeEvaluations(const std::vector<std::string>& dirs,
                                               bool allow_provenance_mismatch = false);

// Paired comparison of two evaluations on the same scenes (scenario, seeds, scene count, object
// range): each scene's first trial (same initial state) succeeded in both, only in a, only in
// b, or in neither; McNemar's exact two-sided p on the discordant pairs.
struct PairedComparison {
  int both = 0, only_a = 0, only_b = 0, neither = 0;
  double mcnemar_p = 1.0;
};
// False when the two do not share their scenes.
bool ComparePaired(const MergedEvaluation& a, const MergedEvaluation& b, PairedComparison* out);

// Into out_dir: results.md (the table with one row per group, the paired comparisons of groups
// on the same scenes, then each group's own summary),
// results.json (schema twinpick.eval_merged: the groups as results.json objects) and
// time_histogram.png (every group overlaid), each atomically.
void WriteMergedResults(const std::string& out_dir, const std::vector<MergedEvaluation>& groups);

}  // namespace twinpick::workflows
