// `twinpick plan`: plan a pick-and-place for a scene and write the plan file.
#include <iomanip>
#include <iostream>

#include "app/commands.h"
#include "app/scene_planning.h"
#include "twin/data_paths.h"
#include "twin/input_error.h"
#include "twin/object_catalog.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::app {

void RegisterPlanCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("plan", "Plan a pick-and-place for a scene and write the plan file");
  cmd->footer(
      "The scene is --scene SCENE.json, or generated from --scenario and --seed. The plan file is a\n"
      "trajectory log without its executed part (docs/log_schema.md), with per-stage planning times;\n"
      "run it with `twinpick replay PLAN.json`. Exit 0: plan found, 1: no plan (reason printed), 2: bad input.");
  struct Flags {
    std::string planner = "oracle", scene, out;
    int scenario = 1;
    std::uint64_t seed = 0;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("--planner", flags->planner, "oracle, scripted, diffusion or baseline")->capture_default_str();
  cmd->add_option("--scenario", flags->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "scene seed")->capture_default_str();
  cmd->add_option("--scene", flags->scene, "scene JSON instead of --scenario/--seed");
  cmd->add_option("--out", flags->out, "plan file to write")->required();
  cmd->callback([flags, &exit_code]() {
    twin::Scene scene;
    if (!flags->scene.empty()) {
      scene = twin::LoadSceneJson(flags->scene);
    } else {
      if (flags->scenario < 1 || flags->scenario > 3)
        throw twin::InputError("--scenario", "scenario", "must be 1, 2 or 3, got " + std::to_string(flags->scenario));
      const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
      scene = twin::GenerateScene(flags->scenario, flags->seed, catalog, twin::MjcfDir());
    }
    std::cerr << "twinpick plan: planner " << flags->planner << ", " << scene.objects.size() << " object(s), target obj_"
              << scene.target_object << "\n";
    ScenePlan plan = PlanScene(flags->planner, scene);
    plan.plan.meta.scene_file = flags->scene;
    for (const auto& [stage, s] : plan.plan.meta.timings_s)
      std::cerr << "  " << std::left << std::setw(28) << stage << std::fixed << std::setprecision(4) << s << " s\n";
    if (!plan.ok) {
      std::cout << "NO PLAN (" << plan.failure << "): " << plan.message << "\n";
      exit_code = kExitTaskFailed;
      return;
    }
    twin::WriteLogJson(plan.plan, flags->out);
    std::cout << "plan written to " << flags->out << ": " << plan.plan.planned.size() << " knots, "
              << plan.plan.planned.back().t_s << " s; " << plan.message << "\n";
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
