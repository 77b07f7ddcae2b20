#include "workflows/evaluation/eval_merge.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include "workflows/report/histogram_image.h"
#include "workflows/report/provenance.h"
#include "twin/atomic_file.h"
#include "common/input_error.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;

nlohmann::json ReadResults(const std::string& dir) {
  const std::string path = dir + "/results.json";
  std::ifstream in(path);
  if (!in) throw twinpick::InputError(path, "", "missing: run that evaluation (shard) first, or name another folder");
  try {
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.value("schema", "") != "twinpick.eval_results" || j.value("version", 0) != 2)
      throw twinpick::InputError(path, "schema", "not a twinpick.eval_results version 2 file");
    return j;
  } catch (const nlohmann::json::exception& e) {
    throw twinpick::InputError(path, "", std::string("malformed results: ") + e.what());
  }
}

}  // namespace

std::vector<MergedEvaluation> MergeEvaluations(const std::vector<std::string>& dirs, bool allow_provenance_mismatch) {
  if (dirs.empty()) throw twinpick::InputError("--merge", "merge", "needs at least one results folder");
  std::vector<MergedEvaluation> groups;
  std::vector<nlohmann::json> group_ids;
  nlohmann::json first_provenance;
  for (const std::string& dir : dirs) {
    const nlohmann::json results = ReadResults(dir);
    const std::string source = dir + "/results.json";
    // Every folder from the same build and inputs as the first, unless told otherwise.
    const nlohmann::json provenance = results.value("provenance", nlohmann::json());
    if (&dir == &dirs.front()) first_provenance = provenance;
    const std::string changed = ProvenanceDifference(first_provenance, provenance);
    if (!changed.empty() && !allow_provenance_mismatch)
      throw twinpick::InputError(source, "provenance",
                                 "differs from " + dirs.front() + "/results.json: " + changed +
                                     "; results of different builds or inputs are not joined unless "
                                     "--allow-provenance-mismatch is given");
    const EvaluationConfig config = ConfigFromJson(results.at("config"), source);
    const nlohmann::json id = config.GroupIdentity();
    auto it = std::find(group_ids.begin(), group_ids.end(), id);
    if (it == group_ids.end()) {
      group_ids.push_back(id);
      MergedEvaluation g;
      g.config = config;
      g.config.shard_index = 0;
      g.config.shard_count = 1;
      g.shard_count = config.shard_count;
      g.provenance = provenance;
      groups.push_back(g);
      it = group_ids.end() - 1;
    }
    MergedEvaluation& g = groups[static_cast<size_t>(it - group_ids.begin())];
    if (!changed.empty()) g.provenance_differences.push_back(dir + ": " + changed);
    if (config.shard_count != g.shard_count)
      throw twinpick::InputError(source, "shard",
                             "shard count " + std::to_string(config.shard_count) + " differs from " +
                                 std::to_string(g.shard_count) + " of another shard of this evaluation");
    if (std::find(g.shards.begin(), g.shards.end(), config.shard_index) != g.shards.end())
      throw twinpick::InputError(source, "shard", "shard " + std::to_string(config.shard_index) + "/" +
                                                  std::to_string(config.shard_count) + " is given twice");
    g.shards.push_back(config.shard_index);
    g.dirs.push_back(dir);
    try {
      for (const auto& t : results.at("trials")) g.trials.push_back(TrialFromJson(t));
    } catch (const nlohmann::json::exception& e) {
      throw twinpick::InputError(source, "trials", std::string("malformed trial: ") + e.what());
    }
  }
  for (auto& g : groups) {
    std::sort(g.shards.begin(), g.shards.end());
    std::stable_sort(g.trials.begin(), g.trials.end(), [](const TrialRecord& a, const TrialRecord& b) {
      return a.scene_index != b.scene_index ? a.scene_index < b.scene_index : a.trial < b.trial;
    });
    g.complete = static_cast<int>(g.shards.size()) == g.shard_count;
  }
  return groups;
}

bool ComparePaired(const MergedEvaluation& a, const MergedEvaluation& b, PairedComparison* out) {
  const EvaluationConfig &x = a.config, &y = b.config;
  if (x.scenario != y.scenario || x.seed != y.seed || x.scenes != y.scenes || x.min_objects != y.min_objects ||
      x.max_objects != y.max_objects)
    return false;
  // First trial of each scene, by scene index.
  std::map<int, bool> first_a, first_b;
  for (const auto& t : a.trials)
    if (t.trial == 0) first_a[t.scene_index] = t.outcome == "success";
  for (const auto& t : b.trials)
    if (t.trial == 0) first_b[t.scene_index] = t.outcome == "success";
  PairedComparison c;
  for (const auto& [k, sa] : first_a) {
    const auto it = first_b.find(k);
    if (it == first_b.end()) continue;
    const bool sb = it->second;
    (sa && sb ? c.both : sa ? c.only_a : sb ? c.only_b : c.neither) += 1;
  }
  // Exact McNemar: two-sided binomial test of min(only_a, only_b) out of the discordant pairs.
  const int n = c.only_a + c.only_b, m = std::min(c.only_a, c.only_b);
  double tail = 0.0, choose = 1.0;
  for (int i = 0; i <= m; ++i) {
    if (i > 0) choose = choose * (n - i + 1) / i;
    tail += choose * std::pow(0.5, n);
  }
  c.mcnemar_p = n == 0 ? 1.0 : std::min(1.0, 2.0 * tail);
  *out = c;
  return true;
}

void WriteMergedResults(const std::string& out_dir, const std::vector<MergedEvaluation>& groups) {
  fs::create_directories(out_dir);
  std::ostringstream md;
  md << "# Evaluations merged\n\n" << SummaryTableHeader();
  for (const auto& g : groups) {
    std::string label = g.config.Label();
    if (!g.complete)
      label += " (INCOMPLETE: " + std::to_string(g.shards.size()) + " of " + std::to_string(g.shard_count) + " shards)";
    md << SummaryTableRow(label, Summarise(g.trials));
  }
  md << "\n";
  // Paired comparisons of the groups that share their scenes.
  std::ostringstream paired;
  for (size_t i = 0; i < groups.size(); ++i)
    for (size_t j = i + 1; j < groups.size(); ++j) {
      PairedComparison c;
      if (!ComparePaired(groups[i], groups[j], &c)) continue;
      paired << "| A: " << groups[i].config.Label() << " | B: " << groups[j].config.Label() << " | " << c.both << " | "
             << c.only_a << " | " << c.only_b << " | " << c.neither << " | " << std::setprecision(3) << c.mcnemar_p
             << " | " << (c.mcnemar_p < 0.05 ? (c.only_a > c.only_b ? "A better" : "B better") : "too few scenes to order them")
             << " |\n";
    }
  if (!paired.str().empty())
    md << "Paired on each scene's first trial (the same initial state):\n\n"
       << "| A | B | both | only A | only B | neither | McNemar p | |\n|---|---|---|---|---|---|---|---|\n"
       << paired.str() << "\n";
  nlohmann::json merged = {{"schema", "twinpick.eval_merged"}, {"version", 1}, {"groups", nlohmann::json::array()}};
  std::vector<HistogramSeries> series;
  for (const auto& g : groups) {
    md << "Merged from " << g.shards.size() << " of " << g.shard_count << " shard(s):";
    for (const auto& d : g.dirs) md << " `" << d << "`";
    md << "\n\n";
    for (const auto& note : g.provenance_differences)
      md << "> **Provenance differs** (joined with --allow-provenance-mismatch): " << note << "\n\n";
    md << SummaryMarkdown(g.config, g.trials, g.provenance) << "\n";
    nlohmann::json r = ResultsJson(g.config, g.trials, g.provenance);
    r["shards"] = g.shards;
    r["shard_count"] = g.shard_count;
    r["complete"] = g.complete;
    r["dirs"] = g.dirs;
    r["provenance_differences"] = g.provenance_differences;
    merged["groups"].push_back(r);
    HistogramSeries s;
    s.label = g.config.Label();
    for (const auto& t : g.trials) s.values_s.push_back(t.plan_s);
    series.push_back(s);
  }
  twin::WriteFileAtomic(out_dir + "/results.json", merged.dump(2));
  twin::WriteFileAtomic(out_dir + "/results.md", md.str());
  HistogramOptions options;
  options.title = "Planning time per trial";
  WriteHistogramPng(out_dir + "/time_histogram.png", series, options);
}

}  // namespace twinpick::workflows
