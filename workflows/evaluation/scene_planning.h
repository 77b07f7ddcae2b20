#pragma once
// Plan a pick-and-place for a scene with a named planner, and package the result as a plan
// log (metadata + planned trajectory) that `replay` executes. Shared by demo, plan and eval.
// "oracle" and "scripted" plan from ground truth (the twin's meshes and poses; every table says
// so); "diffusion" and "baseline" plan from the sensors alone (issue 10): PlanScene has the twin
// capture cam_pick with the depth-noise model, the target's mask and a pose estimate
// (app/sensor_capture.h), and hands the planner only that plus the static cell; the networks are
// loaded once per process (cache).
#include <cstdint>
#include <ostream>
#include <string>
#include <vector>

#include "planner/diffik/diffik.h"
#include "workflows/validation/monte_carlo.h"
#include "workflows/validation/sensor_capture.h"
#include "planner/pickplace/pick_place_planner.h"
#include "twin/scene.h"
#include "twin/trajectory_log.h"

namespace twinpick::workflows {

// Planners known to the CLI.
const std::vector<std::string>& PlannerNames();  // {"oracle", "scripted", "diffusion", "baseline"}

// Throws twinpick::InputError("--planner", ...) unless name is one of PlannerNames().
void CheckPlannerName(const std::string& name);

struct ScenePlan {
  bool ok = false;
  // "" when ok, else a failure class: oracle/scripted "no grasp", "IK", "trajectory", "PRM";
  // diffusion/baseline "no candidate", "invalid grasp", "IK", "trajectory", "PRM".
  std::string failure;
  std::string message;
  twin::TrajectoryLog plan;   // meta filled (planner, version, model hash, seed, scenario, target, timings)
  // diffusion/baseline only (0 otherwise): the planner's counts.
  int candidates = 0;
  int survivors = 0;
  int pick_trajectory_solves = 0;
  int place_trajectory_solves = 0;
  double trajectory_ik_s = 0.0;
  int grs_bin_used = -1;
  std::string networks;       // "weights <path>" or "untrained (seed N)"; "" for oracle/scripted
  planner::diffik::PickPlaceConfigurations configs;  // the chosen six configurations (for pre-place refinement)
  // diffusion/baseline: what the sensors gave the planner (the request's frames and pose
  // estimate; for the pre-place refinement). Their settings are in plan.meta.world.
  std::vector<planner::perception::DepthImage> frames;
  planner::pickplace::TargetPoseEstimate target;
};

// Validate before returning (issue 14, `plan --validate`): each complete candidate plan is run
// in the perceived twin of the frames (workflows/validation/perceived_twin.h) under the cell's
// uncertainty; the first whose success probability's 95 % lower bound reaches min_success is
// returned, the others make way for the next survivor.
struct PlanValidationOptions {
  bool enabled = false;
  MonteCarloOptions monte_carlo = [] {
    MonteCarloOptions o;
    o.trials = 10;        // 10/10 -> lower bound 72.2 %
    o.min_success = 0.6;  // 9/10 passes, 8/10 does not
    return o;
  }();
  int max_candidates = 4;  // complete plans validated at most, [1, 64]
  void Validate() const;   // InputError naming --validate-trials / --min-success / --max-validations
};

// Options of the perception planners (the ground-truth planners ignore them).
struct PlanSceneOptions {
  planner::pickplace::PlannerOptions planner;  // place target, ablations, batch, ...
  // Weights file; "" = planner::learning::DefaultWeightsPath(). A missing or mismatched file is
  // a twinpick::InputError naming it (never a silent fallback).
  std::string weights_path;
  // Tests only: freshly initialised networks (CreateUntrained(untrained_seed)) instead of a file,
  // named so in ScenePlan::networks.
  bool untrained = false;
  std::uint64_t untrained_seed = 1;
  int render_width_px = 640;   // cam_pick render size (640 x 480 gives the VGN f = 540 px)
  int render_height_px = 480;
  SensorSettings sensors;      // depth noise and pose error (default: none, the exact render)
  // Validate before returning (eval --validate-trials): candidates run in the perceived twin of
  // the captured frame; the returned plan's meta.validation says how.
  PlanValidationOptions validation;
};

// The sensors-only request for a captured frame set (frames, target label 1, pose estimate) in
// the static cell with the networks; the request points at cell and networks.
planner::pickplace::PickPlaceRequest MakeSensorRequest(const std::vector<planner::perception::DepthImage>& frames,
                                                       const planner::pickplace::TargetPoseEstimate& target,
                                                       const twin::StaticCell& cell,
                                                       const planner::learning::GraspNetworks* networks,
                                                       const planner::pickplace::PlannerOptions& options);

// The planner's result into out: ok, failure class, message, plan, counts, configurations and
// the stage timings as plan.meta.timings_s["plan_<stage>"].
void FillFromPlannerResult(const planner::pickplace::PickPlaceResult& result, ScenePlan* out);

// Networks for the options (cached per process; see PlanSceneOptions::weights_path); load_s: the
// time this call spent loading (0 when cached); label: "weights <path>" or "untrained (seed N)".
std::shared_ptr<const planner::learning::GraspNetworks> LoadPlannerNetworks(const PlanSceneOptions& options,
                                                                            double* load_s, std::string* label);

// Throws twinpick::InputError for an unknown planner name (or a weights file that cannot be loaded).
// Timings in plan.meta.timings_s: "plan_<stage>" from the planner; for diffusion/baseline also
// "perception" (render + TSDF), "networks_load" (0 when cached), "renderer_setup" and
// "pipeline_total" = perception + plan_total (renderer setup and networks load excluded);
// "perception" is the twin's capture (render + noise: the camera's work, not the planner's), the
// planner's own perception (TSDF, collision world) is inside plan_total.
ScenePlan PlanScene(const std::string& planner, const twin::Scene& scene);
ScenePlan PlanScene(const std::string& planner, const twin::Scene& scene, const PlanSceneOptions& options);


// The --denoising-steps flag of `plan` and `eval` (0: the planner's default): InputError naming the
// flag unless the planner is diffusion and the count is in [1, K].
void CheckDenoisingStepsFlag(const std::string& planner_name, int denoising_steps);

// Plans from a frames folder alone (docs/frames_format.md: depth, camera, target mask and pose
// estimate) in the given scenario's static cell, with a perception planner ("diffusion" or
// "baseline"); no scene, no ground truth. InputError naming the file / flag for bad input.
// planner_options: the planner's (threads, denoising steps; its place target and perception
// region come from the cell). With validation.enabled the plan's meta.validation says how it was
// validated.
ScenePlan PlanFromFrames(const std::string& planner_name, int scenario, const std::string& frames_dir,
                         const planner::pickplace::PlannerOptions& planner_options,
                         const PlanValidationOptions& validation = {}, std::ostream* progress = nullptr);

}  // namespace twinpick::workflows
