// Monte Carlo validation (issue 14): the uncertainty file, the perturbed plan, the influence
// analysis, and on the real twin: a plan that holds its object by a hair is approved nominally
// and rejected under the cell's uncertainty, a robust plan passes, and the same seed gives the
// same report for any thread count.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/input_error.h"
#include "tests/validate/validate_fixture.h"
#include "twin/perturbed_execution.h"
#include "twin/uncertainty_model.h"
#include "workflows/validation/monte_carlo.h"
#include "workflows/validation/replay_pipeline.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;

std::string WriteTemp(const std::string& name, const std::string& text) {
  const fs::path p = fs::temp_directory_path() / (name + "_" + std::to_string(::getpid()) + ".json");
  std::ofstream(p) << text;
  return p.string();
}

TEST(UncertaintyModel, FileFieldsAreCheckedNamingFieldAndRange) {
  const twin::UncertaintyModel defaults = twin::LoadUncertaintyModel("");
  EXPECT_NO_THROW(defaults.Validate("defaults"));
  const twin::UncertaintyModel some = twin::LoadUncertaintyModel(WriteTemp("unc_ok", R"({"object_position_sigma_m": 0.01})"));
  EXPECT_DOUBLE_EQ(some.object_position_sigma_m, 0.01);
  EXPECT_DOUBLE_EQ(some.object_yaw_sigma_deg, defaults.object_yaw_sigma_deg);
  for (const auto& [text, field] : std::vector<std::pair<std::string, std::string>>{
           {R"({"object_position_sigma_m": 0.2})", "object_position_sigma_m"},
           {R"({"object_friction_min": 0})", "object_friction_min"},
           {R"({"pad_friction_rel_min": 1.5, "pad_friction_rel_max": 1.2})", "pad_friction_rel_min"},
           {R"({"gripper_delay": 0.1})", "gripper_delay"},
           {R"({"servo_gain_rel_sigma": "big"})", "servo_gain_rel_sigma"}}) {
    const std::string path = WriteTemp("unc_bad", text);
    try {
      twin::LoadUncertaintyModel(path);
      ADD_FAILURE() << "accepted " << text;
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
    }
  }
}

TEST(UncertaintyModel, TrialsDependOnSeedAndIndexOnly) {
  const twin::UncertaintyModel model;
  const auto a = twin::ToJson(twin::SamplePerturbation(model, 7, 3));
  EXPECT_EQ(a, twin::ToJson(twin::SamplePerturbation(model, 7, 3)));
  EXPECT_NE(a, twin::ToJson(twin::SamplePerturbation(model, 7, 4)));
  EXPECT_NE(a, twin::ToJson(twin::SamplePerturbation(model, 8, 3)));
  // A model without spread draws the nominal cell (friction from the range [0.4, 1.0] aside).
  twin::UncertaintyModel none;
  none.object_position_sigma_m = none.object_yaw_sigma_deg = none.object_tilt_sigma_deg = 0.0;
  none.camera_offset_sigma_m = none.gripper_close_delay_max_s = 0.0;
  const twin::Perturbation p = twin::SamplePerturbation(none, 1, 0);
  EXPECT_EQ(p.object_shift_W_m.norm(), 0.0);
  EXPECT_EQ(p.gripper_delay_s, 0.0);
}

TEST(PerturbPlan, OffsetsJointsAndDelaysTheGripperBetweenKnots) {
  JointTrajectory plan(4);
  for (int i = 0; i < 4; ++i) plan[i].t_s = 1.0 * i;
  plan[2].gripper = plan[3].gripper = 1.0;  // closes at t = 2
  twin::Perturbation p;
  p.gripper_delay_s = 0.3;
  p.joint_offset_rad[6] = 0.01;
  const JointTrajectory out = twin::PerturbPlan(plan, p);
  ASSERT_EQ(out.size(), 5u);  // one knot where the close now acts
  EXPECT_DOUBLE_EQ(out[2].t_s, 2.0);
  EXPECT_EQ(out[2].gripper, 0.0);  // not yet
  EXPECT_DOUBLE_EQ(out[3].t_s, 2.3);
  EXPECT_EQ(out[3].gripper, 1.0);
  EXPECT_DOUBLE_EQ(out[4].q_rad[6], 0.01);
}

TEST(MonteCarloInfluence, FindsThePerturbationTheFailuresGoWith) {
  // Synthetic: a trial fails exactly when the object is > 5 mm further from the robot.
  std::vector<workflows::MonteCarloTrial> trials;
  const twin::UncertaintyModel model;
  for (int i = 0; i < 80; ++i) {
    workflows::MonteCarloTrial t;
    t.index = i;
    t.perturbation = twin::SamplePerturbation(model, 3, i);
    t.perturbation.object_shift_W_m = Eigen::Vector2d(0.0005 * (i - 40) / 4.0, 0.0);  // -5 .. +5 mm along x
    t.perturbation.camera_shift_W_m.setZero();
    t.success = t.perturbation.object_shift_W_m.x() <= 0.003;
    trials.push_back(t);
  }
  const auto influences = workflows::AnalyseInfluences(trials, Eigen::Vector2d::UnitX());
  ASSERT_FALSE(influences.empty());
  EXPECT_EQ(influences.front().feature, "object further from the robot than seen");
  EXPECT_EQ(influences.front().side, ">");
  EXPECT_NEAR(influences.front().threshold, 3.0, 0.2);
  EXPECT_TRUE(influences.front().significant);
  // Nothing else explains it.
  for (size_t i = 1; i < influences.size(); ++i) {
    if (influences[i].feature.find("displaced") == std::string::npos) {
      EXPECT_FALSE(influences[i].significant) << influences[i].sentence;
    }
  }
}

// The oracle's plan for scene A, with the target displaced by `shift` from where the plan expects it.
twin::Verdict RunShifted(const twin::Scene& scene, const JointTrajectory& plan, const Eigen::Vector2d& shift) {
  const twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  twin::Perturbation p;
  p.object_shift_W_m = shift;
  return twin::ExecutePerturbed(*model, idx, plan, workflows::JudgeTaskFor(scene, scene.target_object), p);
}

TEST(MonteCarloValidation, APlanByAHairIsRejectedARobustOnePassesSameSeedSameReport) {
  auto& w = testing::ValidateWorld::Get();
  const JointTrajectory& plan = w.plan_a.planned;
  workflows::MonteCarloOptions options;
  options.trials = 16;
  options.seed = 5;
  options.min_success = 0.7;
  std::ostringstream log;

  // Robust: the plan as made for its scene.
  const workflows::MonteCarloReport robust = workflows::RunMonteCarlo(w.scene_a, plan, -1, options, log);
  EXPECT_TRUE(robust.approved) << workflows::MonteCarloText(robust);

  // By a hair: the target moved away from the robot to the last millimetre at which the plan
  // still works (binary search between 0 and 60 mm).
  const Eigen::Vector3d p_target = w.scene_a.objects[static_cast<size_t>(w.scene_a.target_object)].p_WO_m;
  const Eigen::Vector2d away = p_target.head<2>().normalized();
  ASSERT_FALSE(RunShifted(w.scene_a, plan, 0.060 * away).success) << "the plan survives 6 cm of displacement";
  double ok_m = 0.0, failed_m = 0.060;
  while (failed_m - ok_m > 0.001) {
    const double mid = 0.5 * (ok_m + failed_m);
    (RunShifted(w.scene_a, plan, mid * away).success ? ok_m : failed_m) = mid;
  }
  const Eigen::Vector2d edge = ok_m * away;
  twin::Scene hair = w.scene_a;
  hair.objects[static_cast<size_t>(hair.target_object)].p_WO_m.head<2>() += edge;
  ASSERT_TRUE(RunShifted(hair, plan, Eigen::Vector2d::Zero()).success) << "nominal run at the edge " << edge.transpose();
  const workflows::MonteCarloReport by_a_hair = workflows::RunMonteCarlo(hair, plan, -1, options, log);
  EXPECT_FALSE(by_a_hair.approved) << workflows::MonteCarloText(by_a_hair);
  std::cout << "robust:\n" << workflows::MonteCarloText(robust) << "by a hair (target moved " << 1e3 * ok_m << " mm away from the robot, the last millimetre that works):\n"
            << workflows::MonteCarloText(by_a_hair);
  EXPECT_LT(by_a_hair.successes, robust.successes);

  // Same seed, other thread counts: the same report.
  workflows::MonteCarloOptions few = options;
  few.trials = 6;
  few.threads = 1;
  const auto one = workflows::ToJson(workflows::RunMonteCarlo(hair, plan, -1, few, log));
  few.threads = 2;
  EXPECT_EQ(one, workflows::ToJson(workflows::RunMonteCarlo(hair, plan, -1, few, log)));
}

}  // namespace
}  // namespace twinpick
