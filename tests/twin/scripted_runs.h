#pragma once
// Test helper: the scripted pick-and-place of a 3-object scene (scenario 1, seed 1, shipped
// objects) executed once with each of two executor options, to compare two ways of stepping.
#include <array>

#include <Eigen/Core>

#include "planner/scripted/scripted_pick_place.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "twin/judge.h"
#include "twin/object_catalog.h"
#include "twin/scene.h"

namespace twinpick::testing {

struct TwoScriptedRuns {
  bool planned = false;                   // the scripted planner found a plan
  std::array<bool, 2> success{};          // the judge's verdict of each run
  std::array<Eigen::Vector3d, 2> p_final_m;  // where the target ended, world frame
};

inline TwoScriptedRuns RunScriptedPickPlaceTwice(const twin::ExecutorOptions& first, const twin::ExecutorOptions& second) {
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  twin::SceneOptions so;
  so.min_objects = so.max_objects = 3;
  const twin::Scene scene = twin::GenerateScene(1, 1, catalog, twin::MjcfDir(), so);
  auto m = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*m);
  auto d0 = twin::MakeData(*m);
  mj_forward(m.get(), d0.get());
  const auto plan = planner::PlanScriptedPickPlace(*m, *d0, idx, scene.target_object, scene.place_target_W_m);
  TwoScriptedRuns out;
  out.planned = plan.ok;
  if (!plan.ok) return out;
  twin::JudgeTask task;
  task.target_object = scene.target_object;
  task.place_target_W_m = scene.place_target_W_m;
  for (int k = 0; k < 2; ++k) {
    auto d = twin::MakeData(*m);
    mj_forward(m.get(), d.get());
    const twin::ExecutionResult r = twin::ExecuteTrajectory(*m, *d, idx, plan.plan, k == 0 ? first : second);
    out.success[k] = !r.diverged && twin::JudgeOutcome(*m, *d, idx, task, r).success;
    out.p_final_m[k] = Eigen::Map<const Eigen::Vector3d>(d->xpos + 3 * idx.object_bodies[scene.target_object]);
  }
  return out;
}

}  // namespace twinpick::testing
