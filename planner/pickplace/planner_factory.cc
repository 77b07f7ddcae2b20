// The planner factory (its own file: linking it pulls in every planner).
#include "planner/pickplace/baseline_planner.h"
#include "planner/pickplace/diffusion_planner.h"
#include "planner/pickplace/pick_place_planner.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {

std::unique_ptr<PickPlacePlanner> MakePickPlacePlanner(const std::string& name) {
  if (name == "diffusion") return std::make_unique<DiffusionPlanner>();
  if (name == "baseline") return std::make_unique<BaselinePlanner>();
  throw twinpick::InputError("--planner", "planner", "unknown pick-place planner '" + name + "'; use diffusion or baseline");
}

}  // namespace twinpick::planner::pickplace
