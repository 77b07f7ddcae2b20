#include "app/scene_planning.h"

#include <algorithm>

#include "planner/pickplace/oracle_planner.h"
#include "planner/scripted/scripted_pick_place.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "twin/input_error.h"

namespace twinpick::app {

const std::vector<std::string>& PlannerNames() {
  static const std::vector<std::string> names = {"oracle", "scripted"};
  return names;
}

void CheckPlannerName(const std::string& name) {
  const auto& names = PlannerNames();
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw twin::InputError("--planner", "planner", "unknown planner '" + name + "'; use oracle or scripted");
}

ScenePlan PlanScene(const std::string& planner, const twin::Scene& scene) {
  CheckPlannerName(planner);
  // The scene's model in its rest state, the arm at ready.
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  twin::DataPtr data = twin::MakeData(*model);
  twin::SetReadyPose(*model, *data, idx);

  ScenePlan out;
  twin::LogMetadata& meta = out.plan.meta;
  meta.planner = planner;
  meta.planner_version = TWINPICK_VERSION;
  meta.model_hash = twin::ModelHash(*model);
  meta.seed = scene.seed;
  meta.scenario = scene.scenario;
  meta.target_object = scene.target_object;
  if (planner == "oracle") {
    const auto r = planner::pickplace::PlanOracle(*model, *data, idx, scene);
    out.ok = r.ok;
    out.failure = r.ok ? "" : planner::pickplace::ToString(r.failure);
    out.message = r.message;
    out.plan.planned = r.plan;
    for (const auto& [k, v] : r.timings_s) meta.timings_s["plan_" + k] = v;
  } else {
    const auto r = planner::PlanScriptedPickPlace(*model, *data, idx, scene.target_object, scene.place_target_W_m);
    out.ok = r.ok;
    out.failure = r.ok ? "" : (r.grasp_width_m > 0.08 ? "no grasp" : "IK");
    out.message = r.message;
    out.plan.planned = r.plan;
    for (const auto& [k, v] : r.timings_s) meta.timings_s["plan_" + k] = v;
  }
  return out;
}

}  // namespace twinpick::app
