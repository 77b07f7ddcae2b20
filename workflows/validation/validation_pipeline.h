#pragma once
// Offline validation of one plan against one scene: the scene identity, the kinematic limits,
// the dense collision sweep, the gripper events, then the physics execution in the twin and
// the judge's verdict. Shared by `twinpick validate` and `twinpick preflight`.
#include <map>
#include <ostream>
#include <string>
#include <vector>

#include "workflows/validation/monte_carlo.h"
#include "workflows/validation/plan_input.h"
#include "workflows/validation/replay_pipeline.h"
#include "planner/validation/check_result.h"
#include "planner/validation/collision_sweep.h"
#include "planner/validation/gripper_events.h"
#include "planner/validation/kinematic_limits.h"
#include "twin/scene.h"

namespace twinpick::workflows {

struct ValidationOptions {
  planner::validation::SweepOptions sweep;
  planner::validation::GripperCheckOptions gripper;
  VideoOptions video;              // video.enabled: record video + keyframes of the physics run
  std::string recordings_dir;      // where the physics run directory goes; "" = a temporary directory, deleted
  // "" = execute the plan in the twin; else a run directory recorded earlier (log.json, video.mp4,
  // keyframes/): its verdict and samples stand for the physics run (`twinpick report`).
  std::string recorded_run_dir;
  // Monte Carlo (issue 14): trials > 0 also runs the plan in that many perturbed twins after the
  // nominal run; the plan is approved only when the nominal checks pass and the success
  // probability's 95 % lower bound is >= monte_carlo.min_success.
  MonteCarloOptions monte_carlo;
  bool run_monte_carlo = false;
  void Validate() const;           // throws twinpick::InputError("--margin" / "--self-margin" / video flags, ...)
};

struct ValidationReport {
  // What was validated.
  std::string plan_source;
  PlanFormat format = PlanFormat::kLogJson;
  twin::LogMetadata plan_meta;
  twinpick::JointTrajectory plan;
  std::string scene_label;          // "scenario 1, seed 1, 3 objects"
  std::string scene_model_hash;
  int target_object = 0;
  // The checks in order: scene, position, velocity, acceleration, jerk, environment, self, gripper, physics.
  std::vector<planner::validation::CheckResult> checks;
  bool approved = false;
  std::vector<std::string> reasons;  // one per failed check (its summary)
  // Data for the plots.
  planner::validation::KinematicLimits limits;
  planner::validation::JointDerivatives derivatives;
  std::vector<planner::validation::ClearanceSample> clearance;
  double clearance_margin_m = 0.0, self_margin_m = 0.0;
  double t_close_s = -1.0, t_open_s = -1.0;
  planner::validation::ClosestApproach closest_environment, closest_self;  // for the 3D replay
  // The physics run (when it ran).
  bool physics_ran = false;
  twin::Verdict verdict;
  std::string run_dir;               // "" when the run went to a temporary directory now deleted
  std::vector<twin::ExecutedSample> executed;  // the physics run's samples (the 3D replay draws them)
  std::string video_mp4;             // bytes of the video (video.enabled)
  std::vector<std::pair<std::string, std::string>> keyframes_png;  // (name, PNG bytes)
  std::map<std::string, double> timings_s;  // validation stages
  // Monte Carlo (when it ran: the nominal physics ran and options.run_monte_carlo).
  bool monte_carlo_ran = false;
  MonteCarloReport monte_carlo;
  std::string monte_carlo_worst_mp4;  // video of the worst trial (video.enabled and a trial failed)
};

// Throws twinpick::InputError only for bad options; a plan that fails is a report with approved = false.
ValidationReport RunValidation(const PlanInput& input, const twin::Scene& scene, const ValidationOptions& options,
                               std::ostream& progress);

// The scene of a plan: --scene (file) when given, else the plan's own (ResolvePlanScene). A CSV
// plan has no scene of its own: InputError("--scene", ...) when scene_flag is empty.
twin::Scene SceneForPlan(const PlanInput& input, const std::string& scene_flag);

}  // namespace twinpick::workflows
