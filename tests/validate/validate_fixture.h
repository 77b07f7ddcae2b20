#pragma once
// Shared test world for the validation tests: scenario 1 scenes (seed 1 = scene A, seed 2 =
// scene B, made on demand), the oracle's plan for A, the model with its geometry, and a scratch directory
// holding the scenes and the plan as files. Built once per test binary.
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <memory>
#include <string>

#include <gtest/gtest.h>

#include "workflows/evaluation/scene_planning.h"
#include "planner/validation/scene_geometry.h"
#include "twin/atomic_file.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/object_catalog.h"
#include "twin/plan_validation.h"
#include "twin/scene.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::testing {

struct ValidateWorld {
  twin::Scene scene_a;
  twin::TrajectoryLog plan_a;  // the oracle's plan for scene A
  twin::ModelPtr model;        // scene A
  twin::DataPtr data;          // at rest
  twin::CellIndex idx;
  std::unique_ptr<planner::validation::SceneGeometry> geometry;
  twin::JointLimits joint_limits;
  std::string dir;             // scratch: scene_a.json, plan_a.json, plan_a.csv (scene_b.json: SceneBFile())

  // Scene B (scenario 1, seed 2) as a file, generated on first use.
  std::string SceneBFile() {
    const std::string path = dir + "/scene_b.json";
    if (!std::filesystem::exists(path))
      twin::SaveSceneJson(twin::GenerateScene(1, 2, twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json"),
                                              twin::MjcfDir()),
                          path);
    return path;
  }

  static ValidateWorld& Get() {
    static ValidateWorld* w = [] {
      auto* v = new ValidateWorld();
      const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
      v->scene_a = twin::GenerateScene(1, 1, catalog, twin::MjcfDir());
      const workflows::ScenePlan planned = workflows::PlanScene("oracle", v->scene_a);
      EXPECT_TRUE(planned.ok) << planned.message;
      v->plan_a = planned.plan;
      v->model = twin::LoadSceneModel(v->scene_a, twin::MjcfDir());
      v->idx = twin::CellIndex::Resolve(*v->model);
      v->data = twin::MakeData(*v->model);
      mj_forward(v->model.get(), v->data.get());
      v->geometry = std::make_unique<planner::validation::SceneGeometry>(*v->model, *v->data, v->idx);
      v->joint_limits = twin::ArmJointLimits(*v->model, v->idx);
      v->dir = (std::filesystem::temp_directory_path() / ("twinpick_validate_test_" + std::to_string(::getpid()))).string();
      std::filesystem::create_directories(v->dir);
      static std::string dir_to_remove = v->dir;  // removed when the test binary exits
      std::atexit([] {
        std::error_code ec;
        std::filesystem::remove_all(dir_to_remove, ec);
      });
      twin::SaveSceneJson(v->scene_a, v->dir + "/scene_a.json");
      twin::WriteLogJson(v->plan_a, v->dir + "/plan_a.json");
      twin::WriteFileAtomic(v->dir + "/plan_a.csv", twin::PlannedToCsv(v->plan_a.planned));
      return v;
    }();
    return *w;
  }
};

}  // namespace twinpick::testing
