#pragma once
// The clutter protocol of the paper (FACTS §1): a scene of 1-5 held-out objects; the target of
// each trial is the object with the highest centroid among those left; the plan is executed in
// the twin with physics and judged; a placed object (and anything knocked off the table) is
// removed, the rest re-settle from where the execution left them, the robot starts again from
// the ready pose; two consecutive failures (or an empty table) end the scene.
#include <cstdint>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "workflows/evaluation/drop_explanation.h"
#include "workflows/evaluation/scene_planning.h"
#include "twin/scene.h"
#include "twin/trajectory_log.h"

namespace twinpick::workflows {

// One object still in the scene after a trial: its index in the scene as generated and its pose.
struct ObjectLeft {
  int original_index = 0;
  twin::PoseWxyz X_WO;
};

// One pick-and-place attempt of the protocol.
struct TrialRecord {
  int scene_index = 0;                 // 0 .. M-1 of the evaluation
  unsigned long long scene_seed = 0;   // seed the scene was generated from
  int trial = 0;                       // 0, 1, ... within the scene
  int scene_objects = 0;               // objects of the scene as generated
  int objects_left = 0;                // objects on the table before this trial
  std::string target;                  // object name
  int target_original_index = 0;
  std::string outcome;                 // "success" or a failure class (FailureClasses())
  std::string message;                 // the planner's failure, or the judge's verdict of the executed plan
  std::string plan_message;            // executed plans: the planner's own line (which candidate, bin, GRS, hand region)
  double plan_s = 0.0;                 // wall time of the planning call [s] (less networks load / renderer setup)
  double motion_s = 0.0;               // duration of the planned trajectory [s] (0 when no plan)
  double tracking_max_rad = -1.0;      // executed plan: max joint error against the plan [rad]; -1 = not executed
  bool explained = false;              // a drop / tip with its explanation (issue 11)
  DropExplanation explanation;
  int pick_trajectory_solves = 0;      // pick trajectories the planner solved (tried) for this plan
  int place_trajectory_solves = 0;     // place trajectories likewise
  double trajectory_ik_s = 0.0;        // wall time of the planner's trajectory IK [s]
  int grs_bin_used = -1;               // diffusion: the GRS bin whose candidate became the plan (-1: none / other planners)
  std::vector<std::pair<std::string, double>> stage_s;  // planning time per stage [s]
  int consecutive_failures = 0;        // after this trial
  bool scene_done = false;             // the protocol ended the scene after this trial
  std::vector<ObjectLeft> left_after;  // objects left on the table after this trial (removal applied)
  std::string run_dir;                 // recording of the trial ("" unless recorded)
  std::string networks;                // the planner's networks ("weights <path>", "untrained (seed N)", "")
};

// The failure classes, in report order: planning ("no candidate", "invalid grasp", "IK",
// "trajectory", "PRM") then execution ("drop", "tipped", "not on rack", "off target",
// "not released", "robot contact", "other"). docs/results.md says what each means.
const std::vector<std::string>& FailureClasses();

// The evaluation's class for a planner's failure string (oracle "no grasp" -> "no candidate"; a
// class already in FailureClasses() stays; anything else -> "other").
std::string PlanFailureClass(const std::string& planner_failure);

// The evaluation's class for an executed plan's verdict ("success" when it succeeded).
std::string VerdictClass(const twin::Verdict& verdict);

// A trial's own seed for one purpose (1 the planner's draws, 2 the camera's noise): splitmix64 of
// the scene's seed, the trial's index within the scene and the purpose. Depends on nothing else.
std::uint64_t TrialSeed(std::uint64_t scene_seed, int trial, int purpose);

// Plans the scene's target (scene.target_object) with the evaluation's planner; trial is the
// trial's index within the scene (0, 1, ...), for the trial's own seeds.
using TrialPlanner = std::function<ScenePlan(const twin::Scene& scene, int trial)>;

struct ClutterOptions {
  int max_consecutive_failures = 2;   // the scene ends after this many failures in a row
  double resettle_s = 0.5;            // physics settle of the objects left before the next plan [s]
  std::string record_dir;             // "" = no recording; else one run directory (log + video) per trial
  bool record_video = true;           // with record_dir: also a video per trial
  bool preplace_refine = false;       // re-estimate the in-hand pose at the rack camera before placing
  PlanSceneOptions perception;        // the perception planners' options and sensors (pre-place refinement)
};

// Called after every trial (checkpointing, progress).
using TrialCallback = std::function<void(const TrialRecord&)>;

// The scene after a trial: the generated scene with only the objects left (poses as given),
// re-settled for resettle_s, target = highest centre of mass. Also returns, per object of the
// new scene, its index in the generated scene.
twin::Scene SceneWithObjectsLeft(const twin::Scene& generated, const std::vector<ObjectLeft>& left,
                                 double resettle_s, std::vector<int>* original_index);

// Runs (or continues) the protocol on one generated scene. `earlier` holds the scene's trials
// from a checkpoint (in order); the scene continues from the last one's state. Returns every
// trial of the scene (earlier ones included). on_trial is called for each new trial.
std::vector<TrialRecord> RunClutterScene(const twin::Scene& generated, int scene_index, const TrialPlanner& plan,
                                         const ClutterOptions& options, const std::vector<TrialRecord>& earlier,
                                         const TrialCallback& on_trial);

}  // namespace twinpick::workflows
