#include "app/evaluation.h"

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <sstream>

#include <nlohmann/json.hpp>

#include "app/replay_pipeline.h"
#include "app/scene_planning.h"
#include "twin/atomic_file.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "twin/gripper_state.h"
#include "twin/input_error.h"
#include "twin/judge.h"
#include "twin/object_catalog.h"

namespace twinpick::app {
namespace {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

// The failure class of an executed plan from its verdict.
std::string OutcomeOf(const twin::Verdict& v) {
  if (v.success) return "success";
  if (v.dropped) return "drop";
  if (v.tilt_deg > 15.0) return "tipped";
  if (!v.on_rack) return "not on rack";
  if (v.place_error_m > 0.05) return "off target";
  if (v.touching_gripper) return "not released";
  if (v.arm_contacts > 0) return "robot contact";
  return "other";
}

nlohmann::json ToJson(const TrialResult& t) {
  nlohmann::json j = {{"seed", t.seed}, {"objects", t.objects}, {"target", t.target}, {"outcome", t.outcome},
                      {"message", t.message}, {"plan_s", t.plan_s}, {"motion_s", t.motion_s}};
  for (const auto& [k, v] : t.stage_s) j["stage_s"][k] = v;
  return j;
}

TrialResult FromJson(const nlohmann::json& j) {
  TrialResult t;
  t.seed = j.at("seed").get<unsigned long long>();
  t.objects = j.at("objects").get<int>();
  t.target = j.at("target").get<std::string>();
  t.outcome = j.at("outcome").get<std::string>();
  t.message = j.at("message").get<std::string>();
  t.plan_s = j.at("plan_s").get<double>();
  t.motion_s = j.at("motion_s").get<double>();
  if (j.contains("stage_s"))
    for (const auto& [k, v] : j.at("stage_s").items()) t.stage_s.emplace_back(k, v.get<double>());
  return t;
}

double Quantile(std::vector<double> v, double q) {
  if (v.empty()) return 0.0;
  std::sort(v.begin(), v.end());
  const double pos = q * static_cast<double>(v.size() - 1);
  const size_t i = static_cast<size_t>(pos);
  const double f = pos - static_cast<double>(i);
  return i + 1 < v.size() ? v[i] * (1 - f) + v[i + 1] * f : v[i];
}

// One trial: scene, plan, execute, judge.
TrialResult RunTrial(const EvaluationConfig& config, const twin::ObjectCatalog& catalog, unsigned long long seed) {
  TrialResult t;
  t.seed = seed;
  const twin::Scene scene = twin::GenerateScene(config.scenario, seed, catalog, twin::MjcfDir());
  t.objects = static_cast<int>(scene.objects.size());
  t.target = scene.objects[scene.target_object].descriptor.name;
  const auto t0 = Clock::now();
  const ScenePlan plan = PlanScene(config.planner, scene);
  t.plan_s = std::chrono::duration<double>(Clock::now() - t0).count();
  for (const auto& [k, v] : plan.plan.meta.timings_s) t.stage_s.emplace_back(k, v);
  if (!plan.ok) {
    t.outcome = plan.failure;
    t.message = plan.message;
    return t;
  }
  t.motion_s = plan.plan.planned.back().t_s;
  twin::Verdict verdict;
  if (config.record) {
    ReplayRequest request;
    request.scene = scene;
    request.plan = plan.plan;
    request.recordings_dir = config.out_dir + "/runs";
    request.label = "eval_seed" + std::to_string(seed);
    std::ostringstream quiet;
    verdict = ReplayAndRecord(request, quiet).log.verdict;
  } else {
    twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
    const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
    twin::DataPtr data = twin::MakeData(*model);
    mj_forward(model.get(), data.get());
    const auto exec = twin::ExecuteTrajectory(*model, *data, idx, plan.plan.planned, twin::ExecutorOptions{});
    verdict = twin::JudgeOutcome(*model, *data, idx, JudgeTaskFor(scene, scene.target_object), exec);
  }
  t.outcome = OutcomeOf(verdict);
  t.message = verdict.reason;
  return t;
}

}  // namespace

void EvaluationConfig::Validate() const {
  CheckPlannerName(planner);
  if (scenario < 1 || scenario > 3) throw twin::InputError("--scenario", "scenario", "must be 1, 2 or 3");
  if (scenes < 1 || scenes > 100000) throw twin::InputError("--scenes", "scenes", "must be in [1, 100000]");
  if (out_dir.empty()) throw twin::InputError("--out", "out", "must name a folder");
}

std::vector<TrialResult> RunEvaluation(const EvaluationConfig& config, std::ostream& progress) {
  config.Validate();
  fs::create_directories(config.out_dir);
  const std::string checkpoint = config.out_dir + "/checkpoint.jsonl";
  const std::string config_line = nlohmann::json({{"planner", config.planner}, {"scenario", config.scenario},
                                                  {"seed", config.seed}}).dump();
  // Resume: earlier trials of the same configuration are kept, a different one is refused.
  std::map<unsigned long long, TrialResult> done;
  if (fs::exists(checkpoint)) {
    std::ifstream in(checkpoint);
    std::string line;
    std::getline(in, line);
    if (line != config_line)
      throw twin::InputError(checkpoint, "config", "the folder holds an evaluation of another configuration " + line +
                                                       "; use another --out");
    while (std::getline(in, line)) {
      if (line.empty()) continue;
      try {
        const TrialResult t = FromJson(nlohmann::json::parse(line));
        done[t.seed] = t;
      } catch (const std::exception&) {
        break;  // a torn last line from an interrupted run: redo that trial
      }
    }
    progress << "twinpick eval: resuming, " << done.size() << " trial(s) already in " << checkpoint << "\n";
  } else {
    std::ofstream(checkpoint) << config_line << "\n";
  }

  // Trials in seed order; each finished one is appended to the checkpoint at once.
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  std::ofstream out(checkpoint, std::ios::app);
  std::vector<TrialResult> trials;
  int successes = 0;
  for (int i = 0; i < config.scenes; ++i) {
    const unsigned long long seed = config.seed + static_cast<unsigned long long>(i);
    TrialResult t;
    if (done.count(seed)) {
      t = done[seed];
    } else {
      t = RunTrial(config, catalog, seed);
      out << ToJson(t).dump() << "\n";
      out.flush();
    }
    successes += t.outcome == "success";
    progress << "  [" << std::setw(3) << i + 1 << "/" << config.scenes << "] seed " << seed << ": " << std::left
             << std::setw(13) << t.outcome << std::right << " plan " << std::fixed << std::setprecision(3) << t.plan_s
             << " s  (" << successes << " successes so far)  " << t.target << "\n";
    trials.push_back(t);
  }

  // Results: Markdown and JSON, atomically.
  nlohmann::json results = {{"planner", config.planner}, {"scenario", config.scenario}, {"seed", config.seed},
                            {"scenes", config.scenes}};
  for (const auto& t : trials) results["trials"].push_back(ToJson(t));
  twin::WriteFileAtomic(config.out_dir + "/results.json", results.dump(2));
  twin::WriteFileAtomic(config.out_dir + "/results.md", SummaryMarkdown(config, trials));
  return trials;
}

std::string SummaryMarkdown(const EvaluationConfig& config, const std::vector<TrialResult>& trials) {
  std::ostringstream md;
  md << "# Evaluation: planner `" << config.planner << "`, scenario " << config.scenario << ", seeds " << config.seed
     << ".." << config.seed + trials.size() - 1 << "\n\n";
  md << "Command: `twinpick eval --planner " << config.planner << " --scenario " << config.scenario << " --scenes "
     << config.scenes << " --seed " << config.seed << "`\n\n";
  // Outcome counts.
  std::map<std::string, int> counts;
  for (const auto& t : trials) ++counts[t.outcome];
  const double n = static_cast<double>(trials.size());
  md << "| outcome | trials | share |\n|---|---|---|\n";
  for (const auto& [k, c] : counts)
    md << "| " << k << " | " << c << " | " << std::fixed << std::setprecision(1) << 100.0 * c / n << " % |\n";
  md << "\n**Success rate: " << std::setprecision(1) << 100.0 * counts["success"] / n << " %** (" << counts["success"]
     << " / " << trials.size() << ")\n\n";
  // Planning time per stage.
  std::map<std::string, std::vector<double>> stages;
  std::vector<double> total;
  for (const auto& t : trials) {
    total.push_back(t.plan_s);
    for (const auto& [k, v] : t.stage_s) stages[k].push_back(v);
  }
  md << "| planning stage | median s | p95 s | trials |\n|---|---|---|---|\n";
  for (const auto& [k, v] : stages)
    md << "| " << k << " | " << std::setprecision(4) << Quantile(v, 0.5) << " | " << Quantile(v, 0.95) << " | "
       << v.size() << " |\n";
  md << "| whole planning call | " << Quantile(total, 0.5) << " | " << Quantile(total, 0.95) << " | " << total.size()
     << " |\n\n";
  md << "| seed | objects | target | outcome | plan s | message |\n|---|---|---|---|---|---|\n";
  for (const auto& t : trials)
    md << "| " << t.seed << " | " << t.objects << " | " << t.target << " | " << t.outcome << " | " << std::setprecision(3)
       << t.plan_s << " | " << t.message << " |\n";
  return md.str();
}

}  // namespace twinpick::app
