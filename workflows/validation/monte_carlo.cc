#include "workflows/validation/monte_carlo.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <iomanip>
#include <mutex>
#include <sstream>

#include "common/input_error.h"
#include "planner/parallel/parallel_for.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/perturbed_execution.h"
#include "workflows/evaluation/clutter_protocol.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/validation/replay_pipeline.h"

namespace twinpick::workflows {
namespace {

std::string Fixed(double x, int digits) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(digits) << x;
  return s.str();
}

// Best split of one feature: the side (>, <) and threshold with the largest failure-rate gap,
// each side holding at least 10 % of the trials (and 2).
Influence BestSplit(const std::string& name, const std::string& unit, const std::vector<double>& x,
                    const std::vector<bool>& failed) {
  Influence best;
  best.feature = name;
  best.unit = unit;
  const int n = static_cast<int>(x.size());
  std::vector<int> order(n);
  for (int i = 0; i < n; ++i) order[i] = i;
  std::sort(order.begin(), order.end(), [&](int a, int b) { return x[a] < x[b]; });
  const int min_side = std::max(2, n / 10);
  const int total_failures = static_cast<int>(std::count(failed.begin(), failed.end(), true));
  // Threshold-free: Mann-Whitney U of the failed trials' values against the successful ones'.
  const int n_fail = total_failures, n_ok = n - total_failures;
  if (n_fail > 0 && n_ok > 0) {
    // U from the ranks (ties share their mean rank): the failures' rank sum minus its minimum.
    double failed_rank_sum = 0.0;
    for (int k = 0; k < n;) {
      int end = k;
      while (end + 1 < n && x[order[end + 1]] == x[order[k]]) ++end;
      const double rank = 0.5 * (k + end) + 1.0;
      for (int r = k; r <= end; ++r) failed_rank_sum += failed[order[r]] ? rank : 0.0;
      k = end + 1;
    }
    const double u = failed_rank_sum - 0.5 * n_fail * (n_fail + 1.0);
    best.auc = u / (static_cast<double>(n_fail) * n_ok);
    const double sd = std::sqrt(static_cast<double>(n_fail) * n_ok * (n + 1) / 12.0);
    const double z = (u - 0.5 * n_fail * n_ok) / sd;
    best.p_value = std::erfc(std::abs(z) / std::sqrt(2.0));
  }
  // The split on the side the failures lean to (AUC >= 0.5: larger values fail more).
  int failures_below = 0;
  for (int k = 1; k < n; ++k) {
    failures_below += failed[order[k - 1]];
    if (x[order[k]] == x[order[k - 1]] || k < min_side || n - k < min_side) continue;
    const double threshold = 0.5 * (x[order[k - 1]] + x[order[k]]);
    const double below = static_cast<double>(failures_below) / k;
    const double above = static_cast<double>(total_failures - failures_below) / (n - k);
    for (const bool high : {best.auc >= 0.5}) {
      const double gap = high ? above - below : below - above;
      if (gap <= best.failure_rate_gap) continue;
      best.failure_rate_gap = gap;
      best.side = high ? ">" : "<";
      best.threshold = threshold;
      best.trials_on_side = high ? n - k : k;
      best.failures_on_side = high ? total_failures - failures_below : failures_below;
      best.trials_off_side = n - best.trials_on_side;
      best.failures_off_side = total_failures - best.failures_on_side;
    }
  }
  // Point-biserial correlation of the feature with failure (0 when either is constant).
  double mean = 0.0, fail_mean = static_cast<double>(total_failures) / std::max(1, n);
  for (double v : x) mean += v / std::max(1, n);
  double sxy = 0.0, sxx = 0.0, syy = 0.0;
  for (int i = 0; i < n; ++i) {
    const double dx = x[i] - mean, dy = (failed[i] ? 1.0 : 0.0) - fail_mean;
    sxy += dx * dy;
    sxx += dx * dx;
    syy += dy * dy;
  }
  best.correlation = sxx > 0 && syy > 0 ? sxy / std::sqrt(sxx * syy) : 0.0;

  if (!best.side.empty()) {
    std::ostringstream s;
    s << "fails " << best.failures_on_side << " of " << best.trials_on_side << " times when " << name << " "
      << best.side << " " << Fixed(best.threshold, unit == "mm" || unit == "ms" || unit == "mrad" ? 1 : 2)
      << (unit.empty() ? "" : " " + unit) << " (" << best.failures_off_side << " of " << best.trials_off_side
      << " otherwise)";
    best.sentence = s.str();
  }
  return best;
}

}  // namespace

void MonteCarloOptions::Validate() const {
  if (trials < 1 || trials > 100000) throw InputError("--trials", "trials", std::to_string(trials) + " outside [1, 100000]");
  if (!(min_success >= 0.0 && min_success <= 1.0))
    throw InputError("--min-success", "min_success", std::to_string(min_success) + " outside [0, 1]");
  if (threads < 0 || threads > 64) throw InputError("--threads", "threads", "must be in [0, 64] (0 = all cores)");
  uncertainty.Validate(uncertainty_source);
}

bool ConfigureMonteCarlo(MonteCarloOptions* options, const std::string& uncertainty_path) {
  if (options->trials < 0 || options->trials > 100000) throw InputError("--trials", "trials", "must be in [0, 100000]");
  if (!uncertainty_path.empty()) {
    options->uncertainty = twin::LoadUncertaintyModel(uncertainty_path);
    options->uncertainty_source = uncertainty_path;
  }
  return options->trials > 0;
}

std::vector<Influence> AnalyseInfluences(const std::vector<MonteCarloTrial>& trials, const Eigen::Vector2d& radial_W) {
  std::vector<Influence> out;
  if (trials.empty()) return out;
  std::vector<bool> failed;
  std::vector<std::vector<twin::PerturbationFeature>> features;
  for (const auto& t : trials) {
    failed.push_back(!t.success);
    features.push_back(twin::PerturbationFeatures(t.perturbation, radial_W));
  }
  for (size_t f = 0; f < features.front().size(); ++f) {
    std::vector<double> x;
    for (const auto& row : features) x.push_back(row[f].value);
    if (*std::max_element(x.begin(), x.end()) - *std::min_element(x.begin(), x.end()) < 1e-12) continue;
    Influence inf = BestSplit(features.front()[f].name, features.front()[f].unit, x, failed);
    if (!inf.side.empty()) out.push_back(inf);
  }
  // Bonferroni over the features tested; most significant first.
  for (auto& inf : out) {
    inf.p_value = std::min(1.0, inf.p_value * static_cast<double>(out.size()));
    inf.significant = inf.p_value < 0.05;
  }
  std::stable_sort(out.begin(), out.end(), [](const Influence& a, const Influence& b) { return a.p_value < b.p_value; });
  return out;
}

MonteCarloReport RunMonteCarlo(const twin::Scene& scene, const JointTrajectory& plan, int target,
                               const MonteCarloOptions& options, std::ostream& progress) {
  options.Validate();
  const auto t0 = std::chrono::steady_clock::now();
  MonteCarloReport r;
  r.options = options;
  const int target_object = target >= 0 ? target : scene.target_object;
  // One nominal model; each trial copies it and perturbs its copy.
  const twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  const twin::JudgeTask task = JudgeTaskFor(scene, target_object);
  r.threads_used = planner::parallel::ResolveThreads(options.threads);
  r.trials.resize(static_cast<size_t>(options.trials));
  std::mutex progress_mutex;
  int done = 0;
  planner::parallel::ParallelFor(options.trials, r.threads_used, [&](int i) {
    MonteCarloTrial& t = r.trials[static_cast<size_t>(i)];
    t.index = i;
    t.perturbation = twin::SamplePerturbation(options.uncertainty, options.seed, i);
    const twin::Verdict v = twin::ExecutePerturbed(*model, idx, plan, task, t.perturbation);
    t.success = v.success;
    t.outcome = VerdictClass(v);
    t.reason = v.reason;
    t.place_error_m = v.place_error_m;
    t.tilt_deg = v.tilt_deg;
    // Progress about every 10 % (the order of the lines depends on the threads; the report does not).
    std::lock_guard<std::mutex> lock(progress_mutex);
    ++done;
    if (done == options.trials || done % std::max(1, options.trials / 10) == 0)
      progress << "  monte carlo: " << done << "/" << options.trials << " trials\n";
  });
  // The probability, the classes, the worst failure, the influences.
  for (const auto& t : r.trials) {
    r.successes += t.success;
    r.outcomes[t.outcome] += 1;
    if (!t.success && (r.worst_trial < 0 || t.place_error_m > r.trials[static_cast<size_t>(r.worst_trial)].place_error_m))
      r.worst_trial = t.index;
  }
  r.success_probability = static_cast<double>(r.successes) / options.trials;
  std::tie(r.interval_lo, r.interval_hi) = Wilson95(r.successes, options.trials);
  const twinpick::twin::SceneObject& o = scene.objects.at(static_cast<size_t>(target_object));
  r.radial_W = Eigen::Vector2d(o.p_WO_m.x(), o.p_WO_m.y());
  r.influences = AnalyseInfluences(r.trials, r.radial_W);
  r.approved = r.interval_lo >= options.min_success;
  r.wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  return r;
}

nlohmann::json ToJson(const MonteCarloReport& r) {
  nlohmann::json j = {{"trials", r.options.trials},
                      {"seed", r.options.seed},
                      {"min_success", r.options.min_success},
                      {"uncertainty", twin::ToJson(r.options.uncertainty)},
                      {"uncertainty_source", r.options.uncertainty_source},
                      {"successes", r.successes},
                      {"success_probability", r.success_probability},
                      {"success_wilson95", {r.interval_lo, r.interval_hi}},
                      {"outcomes", r.outcomes},
                      {"worst_trial", r.worst_trial},
                      {"approved", r.approved}};
  j["influences"] = nlohmann::json::array();
  for (const auto& f : r.influences)
    j["influences"].push_back({{"feature", f.feature}, {"unit", f.unit}, {"side", f.side}, {"threshold", f.threshold},
                               {"trials_on_side", f.trials_on_side}, {"failures_on_side", f.failures_on_side},
                               {"trials_off_side", f.trials_off_side}, {"failures_off_side", f.failures_off_side},
                               {"failure_rate_gap", f.failure_rate_gap}, {"correlation", f.correlation},
                               {"auc", f.auc}, {"p_value", f.p_value}, {"significant", f.significant},
                               {"sentence", f.sentence}});
  j["trial_records"] = nlohmann::json::array();
  for (const auto& t : r.trials)
    j["trial_records"].push_back({{"index", t.index}, {"success", t.success}, {"outcome", t.outcome}, {"reason", t.reason},
                                  {"place_error_m", t.place_error_m}, {"tilt_deg", t.tilt_deg},
                                  {"perturbation", twin::ToJson(t.perturbation)}});
  return j;
}

std::string MonteCarloText(const MonteCarloReport& r) {
  std::ostringstream s;
  s << "Monte Carlo: " << r.successes << " of " << r.options.trials << " perturbed executions succeeded: P(success) = "
    << Fixed(100.0 * r.success_probability, 1) << " % (95 % interval " << Fixed(100.0 * r.interval_lo, 1) << "-"
    << Fixed(100.0 * r.interval_hi, 1) << " %); needed: lower bound >= " << Fixed(100.0 * r.options.min_success, 1)
    << " % -> " << (r.approved ? "APPROVED" : "REJECTED") << "\n";
  s << "  uncertainty: " << r.options.uncertainty_source << "; seed " << r.options.seed << "; " << Fixed(r.wall_s, 1)
    << " s on " << r.threads_used << " thread(s)\n";
  for (const auto& [k, n] : r.outcomes) s << "  " << k << ": " << n << "\n";
  int shown = 0;
  for (const auto& f : r.influences) {
    if (!f.significant || shown == 3) break;
    s << "  " << f.sentence << "; p = " << std::setprecision(2) << f.p_value << "\n";
    ++shown;
  }
  if (r.successes > 0 && r.successes < r.options.trials && shown == 0)
    s << "  no single perturbation goes with the failures (p >= 0.05 for each; more trials may tell)\n";
  if (r.worst_trial >= 0)
    s << "  worst trial: #" << r.worst_trial << " (" << r.trials[static_cast<size_t>(r.worst_trial)].outcome << ": "
      << r.trials[static_cast<size_t>(r.worst_trial)].reason << ")\n";
  return s.str();
}

}  // namespace twinpick::workflows
