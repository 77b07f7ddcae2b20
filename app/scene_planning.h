#pragma once
// Plan a pick-and-place for a scene with a named planner, and package the result as a plan
// log (metadata + planned trajectory) that `replay` executes. Shared by demo, plan and eval.
#include <string>
#include <vector>

#include "twin/scene.h"
#include "twin/trajectory_log.h"

namespace twinpick::app {

// Planners known to the CLI.
const std::vector<std::string>& PlannerNames();  // {"oracle", "scripted"}

// Throws twin::InputError("--planner", ...) unless name is one of PlannerNames().
void CheckPlannerName(const std::string& name);

struct ScenePlan {
  bool ok = false;
  std::string failure;        // "" when ok, else a failure class: "no grasp", "IK", "trajectory", "PRM"
  std::string message;
  twin::TrajectoryLog plan;   // meta filled (planner, version, model hash, seed, scenario, target, timings)
};

// Throws twin::InputError for an unknown planner name.
ScenePlan PlanScene(const std::string& planner, const twin::Scene& scene);

}  // namespace twinpick::app
