#pragma once
// Monte Carlo validation (issue 14): a plan executed in N perturbed twins (twin/uncertainty_model.h,
// twin/perturbed_execution.h), seeded per trial so the report is the same whatever the thread
// count; the success probability with its Wilson 95 % interval, the failure classes, and the
// perturbations the failures go with ("fails when the object is > 6 mm further from the robot
// than seen"). Approved when the interval's lower bound is at least min_success.
#include <cstdint>
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "common/trajectory.h"
#include "twin/scene.h"
#include "twin/uncertainty_model.h"

namespace twinpick::workflows {

struct MonteCarloOptions {
  int trials = 100;                 // [1, 100000]
  std::uint64_t seed = 1;           // trial i draws from (seed, i) alone
  int threads = 0;                  // 0 = all cores; the report does not depend on it
  double min_success = 0.8;         // approve when the 95 % interval's lower bound >= this, [0, 1]
  twin::UncertaintyModel uncertainty;
  std::string uncertainty_source = "defaults";  // the file, for the report
  void Validate() const;            // InputError naming --trials / --min-success / --threads
};

// From a command's flags: trials (0 = no Monte Carlo; InputError("--trials") outside [0, 100000])
// and --uncertainty FILE ("" = the defaults). Returns whether to run it.
bool ConfigureMonteCarlo(MonteCarloOptions* options, const std::string& uncertainty_path);

struct MonteCarloTrial {
  int index = 0;
  twin::Perturbation perturbation;
  bool success = false;
  std::string outcome;              // "success" or the evaluation's failure class (drop, tipped, ...)
  std::string reason;               // the judge's one-line reason
  double place_error_m = 0.0, tilt_deg = 0.0;
};

// One perturbation feature against the outcome: the threshold split that best separates the
// failures (failure rate on its side minus the other side), and the correlation with failure.
struct Influence {
  std::string feature, unit;
  std::string side;                 // ">" or "<"
  double threshold = 0.0;
  int trials_on_side = 0, failures_on_side = 0, trials_off_side = 0, failures_off_side = 0;
  double failure_rate_gap = 0.0;    // rate on side - rate off side
  double correlation = 0.0;         // point-biserial correlation of the feature with failure
  double auc = 0.5;                 // P(feature of a failed trial > feature of a successful one), ties 1/2
  double p_value = 1.0;             // Mann-Whitney U, two-sided (normal approximation), times the features tested
  bool significant = false;         // p_value < 0.05: the failures go with this perturbation
  std::string sentence;             // "fails 9 of 10 times when ... > 6.0 mm (2 of 90 otherwise)"
};

struct MonteCarloReport {
  MonteCarloOptions options;
  std::vector<MonteCarloTrial> trials;  // in index order
  int successes = 0;
  double success_probability = 0.0, interval_lo = 0.0, interval_hi = 1.0;  // Wilson 95 %
  std::map<std::string, int> outcomes;  // class -> trials
  std::vector<Influence> influences;    // most significant first (only features that vary)
  Eigen::Vector2d radial_W = Eigen::Vector2d::UnitX();  // robot base -> target, for "further from the robot"
  int worst_trial = -1;                 // a failed trial farthest from success (largest place error), -1 if none
  bool approved = false;
  double wall_s = 0.0;
  int threads_used = 1;
};

// Runs the trials for the plan in the scene (target = scene.target_object unless target >= 0).
MonteCarloReport RunMonteCarlo(const twin::Scene& scene, const JointTrajectory& plan, int target,
                               const MonteCarloOptions& options, std::ostream& progress);

// The influence analysis alone (for tests): features of each trial and its failure.
std::vector<Influence> AnalyseInfluences(const std::vector<MonteCarloTrial>& trials, const Eigen::Vector2d& radial_W);

nlohmann::json ToJson(const MonteCarloReport& report);     // without wall time and threads: same for any thread count
std::string MonteCarloText(const MonteCarloReport& report);  // for the operator

}  // namespace twinpick::workflows
