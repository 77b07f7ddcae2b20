#include "workflows/evaluation/grasp_eval_merge.h"

#include <algorithm>
#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "workflows/evaluation/grasp_evaluation.h"
#include "workflows/report/provenance.h"

namespace twinpick::workflows {
namespace {

nlohmann::json ReadGraspResults(const std::string& dir) {
  const std::string path = dir + "/results.json";
  std::ifstream in(path);
  if (!in) throw InputError(path, "", "missing: run that grasp-eval shard first, or name another folder");
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("schema", "") != "twinpick.grasp_eval" || j.value("version", 0) != 1)
      throw InputError(path, "schema", "not a twinpick.grasp_eval version 1 file");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw InputError(path, "", std::string("malformed results: ") + e.what());
  }
}

}  // namespace

GraspEvalMergeSummary MergeGraspEvaluations(const std::vector<std::string>& dirs, const std::string& out_dir,
                                            bool allow_provenance_mismatch) {
  if (dirs.empty()) throw InputError("--merge", "merge", "needs at least one results folder");
  if (out_dir.empty()) throw InputError("--out", "out", "--merge needs --out, the merged folder");
  GraspEvalConfig config;
  nlohmann::json group, provenance, networks;
  std::vector<int> shards;
  std::vector<GraspTrialRecord> trials;
  bool every_shard_finished = true;
  for (const std::string& dir : dirs) {
    const std::string source = dir + "/results.json";
    const nlohmann::json results = ReadGraspResults(dir);
    const GraspEvalConfig shard = GraspEvalConfigFromJson(results.at("config"), source);
    // The first folder sets the configuration and provenance the others must share.
    if (&dir == &dirs.front()) {
      config = shard;
      group = shard.GroupIdentity();
      provenance = results.value("provenance", nlohmann::json());
      networks = results.value("networks", nlohmann::json::object());
    }
    for (const auto& [key, value] : group.items()) {
      const nlohmann::json theirs = shard.GroupIdentity().value(key, nlohmann::json());
      if (theirs != value)
        throw InputError(source, "config." + key,
                         theirs.dump() + " differs from " + value.dump() + " of " + dirs.front() +
                             ": only shards of one grasp evaluation are merged");
    }
    const std::string changed = ProvenanceDifference(provenance, results.value("provenance", nlohmann::json()));
    if (!changed.empty() && !allow_provenance_mismatch)
      throw InputError(source, "provenance",
                       "differs from " + dirs.front() + "/results.json: " + changed +
                           "; results of different builds or inputs are not joined unless --allow-provenance-mismatch is given");
    if (shard.shard_count != config.shard_count)
      throw InputError(source, "shard", "shard count " + std::to_string(shard.shard_count) + " differs from " +
                                            std::to_string(config.shard_count) + " of " + dirs.front());
    if (std::find(shards.begin(), shards.end(), shard.shard_index) != shards.end())
      throw InputError(source, "shard", "shard " + std::to_string(shard.shard_index) + "/" +
                                            std::to_string(shard.shard_count) + " is given twice");
    shards.push_back(shard.shard_index);
    every_shard_finished = every_shard_finished && results.value("complete", false);
    try {
      for (const auto& t : results.at("trials")) trials.push_back(GraspTrialFromJson(t));
    } catch (const std::exception& e) {
      throw InputError(source, "trials", std::string("malformed trial: ") + e.what());
    }
  }
  // One table over all the scenes, in scene order, as an unsharded run writes it.
  std::sort(trials.begin(), trials.end(), [](const auto& a, const auto& b) { return a.scene_index < b.scene_index; });
  GraspEvalMergeSummary summary;
  summary.shards = static_cast<int>(shards.size());
  summary.shard_count = config.shard_count;
  summary.trials = static_cast<int>(trials.size());
  summary.complete = every_shard_finished && summary.shards == config.shard_count;
  GraspEvalConfig merged = config;
  merged.shard_index = 0;
  merged.shard_count = 1;
  merged.out_dir = out_dir;
  std::filesystem::create_directories(out_dir);
  WriteGraspEvalResults(out_dir, merged, networks, trials, summary.complete, provenance, dirs);
  return summary;
}

}  // namespace twinpick::workflows
