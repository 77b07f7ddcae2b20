// The clutter protocol (placed objects removed, two failures in a row end a scene, resume from a
// trial), the SR / CR arithmetic, shard parsing and the time histogram image.
#include <gtest/gtest.h>

#include <set>

#include <unistd.h>

#include <filesystem>
#include <functional>

#include <opencv2/imgcodecs.hpp>

#include "workflows/evaluation/clutter_protocol.h"
#include "workflows/evaluation/eval_merge.h"
#include "workflows/evaluation/evaluation.h"
#include "workflows/report/histogram_image.h"
#include "workflows/evaluation/preplace_eval.h"
#include "workflows/evaluation/scene_planning.h"
#include "twin/data_paths.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "planner/pickplace/oracle_planner.h"
#include "twin/cell_model.h"

namespace twinpick {
namespace {

// The protocol's default options (one named object: GCC 12 misreports temporaries of it).
const workflows::ClutterOptions& DefaultOptions() {
  static const workflows::ClutterOptions options;
  return options;
}

namespace fs = std::filesystem;

// A scene of exactly two held-out objects, scenario 1.
twin::Scene TwoObjectScene(unsigned long long seed) {
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  twin::SceneOptions options;
  options.object_set = "eval";
  options.min_objects = 2;
  options.max_objects = 2;
  return twin::GenerateScene(1, seed, catalog, twin::MjcfDir(), options);
}

workflows::TrialPlanner Oracle() {
  return [](const twin::Scene& scene, int) { return workflows::PlanScene("oracle", scene); };
}

TEST(OraclePlanner, LowObjectsGetGraspsWithThePadOffset) {
  // A wide-set torus alone on the table (scene seed 210022): with the hand's contacts on its tube
  // the fingers would reach into the table; 10 mm toward the fingertips they do not.
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/wide/catalog.json");
  twin::SceneOptions so;
  so.object_set = "eval";
  const twin::Scene scene = twin::GenerateScene(1, 210022, catalog, twin::MjcfDir(), so);
  ASSERT_EQ(scene.objects.size(), 1u);
  ASSERT_EQ(scene.objects[0].descriptor.category, "torus");
  auto m = twin::LoadSceneModel(scene, twin::MjcfDir());
  auto d = twin::MakeData(*m);
  mj_forward(m.get(), d.get());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*m);
  planner::pickplace::OracleOptions options;
  EXPECT_DOUBLE_EQ(options.grasps.max_pad_offset_m, 0.010);
  const auto with_offset = planner::pickplace::PlanOracle(*m, *d, idx, scene, options);
  EXPECT_TRUE(with_offset.ok) << with_offset.message;
  options.grasps.max_pad_offset_m = 0.0;
  const auto without = planner::pickplace::PlanOracle(*m, *d, idx, scene, options);
  EXPECT_FALSE(without.ok);
  EXPECT_EQ(without.failure, planner::pickplace::PlanFailure::kNoGrasp) << without.message;
}

TEST(ClutterProtocol, EachTrialHasItsOwnSeeds) {
  // Deterministic, and different for another trial, purpose or scene.
  EXPECT_EQ(workflows::TrialSeed(123004, 0, 1), workflows::TrialSeed(123004, 0, 1));
  std::set<std::uint64_t> seeds;
  for (std::uint64_t scene : {123004ull, 123005ull, 0ull})
    for (int trial = 0; trial < 5; ++trial)
      for (int purpose : {1, 2}) seeds.insert(workflows::TrialSeed(scene, trial, purpose));
  EXPECT_EQ(seeds.size(), 30u);
}

TEST(ClutterProtocol, RemovesThePlacedObjectAndPlansTheNext) {
  const twin::Scene scene = TwoObjectScene(3);
  ASSERT_EQ(scene.objects.size(), 2u);
  const auto trials = workflows::RunClutterScene(scene, 0, Oracle(), DefaultOptions(), {}, nullptr);
  ASSERT_GE(trials.size(), 2u);
  // The first target is the generated scene's (highest centroid); it is placed and removed.
  EXPECT_EQ(trials[0].target_original_index, scene.target_object);
  ASSERT_EQ(trials[0].outcome, "success") << trials[0].message;
  EXPECT_EQ(trials[0].objects_left, 2);
  ASSERT_EQ(trials[0].left_after.size(), 1u);
  EXPECT_NE(trials[0].left_after[0].original_index, scene.target_object);
  // The next trial plans the other object from where the first execution left it.
  EXPECT_EQ(trials[1].objects_left, 1);
  EXPECT_EQ(trials[1].target_original_index, trials[0].left_after[0].original_index);
  EXPECT_TRUE(trials.back().scene_done);
  for (const auto& t : trials) EXPECT_GT(t.plan_s, 0.0);
  // An executed plan keeps the planner's own line beside the verdict.
  EXPECT_NE(trials[0].plan_message.find("grasp"), std::string::npos) << trials[0].plan_message;
}

TEST(ClutterProtocol, TwoConsecutiveFailuresEndTheSceneAndItResumesFromATrial) {
  // The rack's place target moved 1.6 m from the base: no plan can reach it.
  twin::Scene scene = TwoObjectScene(3);
  scene.place_target_W_m = Eigen::Vector3d(1.6, -0.4, 0.3);
  const auto trials = workflows::RunClutterScene(scene, 7, Oracle(), DefaultOptions(), {}, nullptr);
  ASSERT_EQ(trials.size(), 2u);
  for (const auto& t : trials) {
    EXPECT_NE(t.outcome, "success");
    EXPECT_EQ(t.scene_index, 7);
    EXPECT_EQ(t.objects_left, 2);  // nothing was removed
  }
  EXPECT_EQ(trials[0].consecutive_failures, 1);
  EXPECT_FALSE(trials[0].scene_done);
  EXPECT_EQ(trials[1].consecutive_failures, 2);
  EXPECT_TRUE(trials[1].scene_done);
  EXPECT_EQ(trials[1].left_after.size(), 2u);

  // Continuing from the first trial (a checkpoint) gives the same second trial.
  int calls = 0;
  const auto resumed = workflows::RunClutterScene(scene, 7, Oracle(), DefaultOptions(), {trials[0]},
                                            [&calls](const workflows::TrialRecord&) { ++calls; });
  EXPECT_EQ(calls, 1);
  ASSERT_EQ(resumed.size(), 2u);
  EXPECT_EQ(resumed[1].outcome, trials[1].outcome);
  EXPECT_EQ(resumed[1].target, trials[1].target);
  EXPECT_TRUE(resumed[1].scene_done);
  // A finished scene is not run again.
  const auto finished = workflows::RunClutterScene(scene, 7, Oracle(), DefaultOptions(), trials, nullptr);
  EXPECT_EQ(finished.size(), 2u);
}

TEST(ClutterProtocol, PreplaceRefinementReEstimatesTheObjectInTheHandAndPlaces) {
  // One object: the diffusion planner's plan (sensors only), split at the place entry, the rack
  // camera's estimate against the object model perceived in the first view, the place re-solved
  // and executed.
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  twin::SceneOptions one;
  one.min_objects = 1;
  one.max_objects = 1;
  // Seed 4: with the issue-13 planner (one noise generator per candidate) the in-hand estimate
  // converges there; of seeds 1-13 it does on 1, 4 and 6 only (the others: ICP rms 5-7 mm, above
  // the acceptance; docs/results.md, issue 12).
  const twin::Scene scene = twin::GenerateScene(1, 4, catalog, twin::MjcfDir(), one);
  const workflows::ScenePlan plan = workflows::PlanScene("diffusion", scene);
  ASSERT_TRUE(plan.ok) << plan.message;
  ASSERT_FALSE(plan.frames.empty());
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  workflows::PlanStructure ps;
  ASSERT_TRUE(workflows::FindPlanStructure(*model, idx, plan.plan.planned, &ps));
  EXPECT_LT(ps.close_knot, ps.place_entry_knot);
  EXPECT_LT(ps.place_entry_knot, ps.open_knot);
  workflows::ClutterOptions options;
  options.preplace_refine = true;
  const auto trials = workflows::RunClutterScene(scene, 0, [&plan](const twin::Scene&, int) { return plan; }, options, {}, nullptr);
  ASSERT_EQ(trials.size(), 1u);
  EXPECT_EQ(trials[0].outcome, "success") << trials[0].message;
  EXPECT_NE(trials[0].message.find("place re-solved"), std::string::npos) << trials[0].message;
  bool estimated = false;
  for (const auto& [k, v] : trials[0].stage_s) estimated = estimated || k == "preplace_estimate";
  EXPECT_TRUE(estimated);
  EXPECT_TRUE(trials[0].left_after.empty());
  EXPECT_TRUE(trials[0].scene_done);
}

TEST(ClutterProtocol, PlannerFailuresMapToTheEvaluationClasses) {
  EXPECT_EQ(workflows::PlanFailureClass("no grasp"), "no candidate");
  EXPECT_EQ(workflows::PlanFailureClass("IK"), "IK");
  EXPECT_EQ(workflows::PlanFailureClass("invalid grasp"), "invalid grasp");
  EXPECT_EQ(workflows::PlanFailureClass("PRM"), "PRM");
  EXPECT_EQ(workflows::PlanFailureClass("something new"), "other");
  twin::Verdict v;
  v.success = true;
  EXPECT_EQ(workflows::VerdictClass(v), "success");
  v.success = false;
  v.dropped = true;
  EXPECT_EQ(workflows::VerdictClass(v), "drop");
  v.dropped = false;
  v.tilt_deg = 40.0;
  EXPECT_EQ(workflows::VerdictClass(v), "tipped");
}

TEST(ClutterProtocol, ATargetEstimatedOutsideThePickRegionIsATrialWithoutAPlan) {
  // An object left 5 mm beyond the pick square grown by the planner's 10 cm margin: the sensors
  // (exact here) place it there, the planner would refuse the request; the trial gets no plan and
  // the evaluation goes on.
  twin::Scene scene = TwoObjectScene(11);
  const planner::pickplace::PlannerOptions defaults;
  twin::SceneObject& target = scene.objects.at(static_cast<size_t>(scene.target_object));
  target.p_WO_m.x() = scene.pick_area_centre_W_m.x() + 0.15 + defaults.pick_region_margin_m + 0.005;
  const workflows::ScenePlan p = workflows::PlanScene("diffusion", scene, workflows::PlanSceneOptions{});
  EXPECT_FALSE(p.ok);
  EXPECT_EQ(p.failure, "no candidate");
  EXPECT_NE(p.message.find("outside the pick region"), std::string::npos) << p.message;
  EXPECT_NE(p.message.find("target.X_WO"), std::string::npos) << p.message;
  EXPECT_TRUE(p.plan.planned.empty());
}

workflows::TrialRecord Trial(int scene, int objects, const std::string& outcome, double plan_s, int pick = 0) {
  workflows::TrialRecord t;
  t.scene_index = scene;
  t.scene_objects = objects;
  t.outcome = outcome;
  t.plan_s = plan_s;
  t.pick_trajectory_solves = pick;
  return t;
}

TEST(EvaluationSummary, SuccessAndClearRatios) {
  // Scene 0: 3 objects, two placed then two failures; scene 1: 2 objects, one placed, then
  // two failures; scene 2: 1 object, two failures.
  const std::vector<workflows::TrialRecord> trials = {
      Trial(0, 3, "success", 1.0, 2), Trial(0, 3, "success", 2.0, 4), Trial(0, 3, "drop", 3.0),
      Trial(0, 3, "drop", 4.0),       Trial(1, 2, "success", 5.0),    Trial(1, 2, "tipped", 6.0),
      Trial(1, 2, "IK", 7.0),         Trial(2, 1, "no candidate", 8.0), Trial(2, 1, "PRM", 9.0)};
  const workflows::EvaluationSummary s = workflows::Summarise(trials);
  EXPECT_EQ(s.scenes, 3);
  EXPECT_EQ(s.trials, 9);
  EXPECT_EQ(s.objects, 6);
  EXPECT_EQ(s.successes, 3);
  EXPECT_DOUBLE_EQ(s.success_ratio, 3.0 / 9.0);
  EXPECT_DOUBLE_EQ(s.clear_ratio, 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(s.time_mean_s, 5.0);
  EXPECT_DOUBLE_EQ(s.time_median_s, 5.0);
  EXPECT_DOUBLE_EQ(s.time_p95_s, 8.0 + 0.6);  // position 0.95 * 8 = 7.6 between 8 and 9
  EXPECT_DOUBLE_EQ(s.pick_solves_mean, 6.0 / 9.0);
  EXPECT_EQ(s.outcomes.at("drop"), 2);
  EXPECT_EQ(s.outcomes.at("success"), 3);
  const std::string row = workflows::SummaryTableRow("x", s);
  // SR 3/9 and CR 3/6, each with its Wilson 95 % interval (by hand: 12.1-64.6 %, 18.8-81.2 %).
  EXPECT_NE(row.find("| 33.3 | 12.1-64.6 | 50.0 | 18.8-81.2 |"), std::string::npos) << row;
  // A trial survives the JSON round trip (the checkpoint).
  workflows::TrialRecord t = trials[0];
  t.left_after.push_back({1, twin::PoseWxyz{{0.1, 0.2, 0.3}, {0.5, 0.5, 0.5, 0.5}}});
  t.stage_s.emplace_back("plan_total", 0.25);
  t.grs_bin_used = 1;
  t.plan_message = "candidate 1 of 3 survivors (bin 2)";
  const workflows::TrialRecord back = workflows::TrialFromJson(workflows::ToJson(t));
  EXPECT_EQ(workflows::ToJson(back), workflows::ToJson(t));
  EXPECT_EQ(back.grs_bin_used, 1);
  // A checkpoint line written before the field existed reads as "no bin".
  nlohmann::json old_line = workflows::ToJson(t);
  old_line.erase("grs_bin_used");
  EXPECT_EQ(workflows::TrialFromJson(old_line).grs_bin_used, -1);
  old_line.erase("plan_message");
  EXPECT_EQ(workflows::TrialFromJson(old_line).plan_message, "");
}

TEST(EvaluationConfig, ShardsAndFlagsAreChecked) {
  workflows::EvaluationConfig c;
  c.out_dir = "/tmp/unused";
  workflows::ParseShard("2/5", &c);
  EXPECT_EQ(c.shard_index, 2);
  EXPECT_EQ(c.shard_count, 5);
  EXPECT_TRUE(c.OwnsScene(7));
  EXPECT_FALSE(c.OwnsScene(8));
  for (const char* bad : {"5/5", "x/2", "1", "/2", "-1/2", "0/0", "1/2/3"})
    EXPECT_THROW(workflows::ParseShard(bad, &c), twinpick::InputError) << bad;
  c.shard_index = 0;
  c.shard_count = 1;
  EXPECT_NO_THROW(c.Validate());
  // Each bad value is refused naming its flag.
  const std::vector<std::pair<std::function<void(workflows::EvaluationConfig&)>, std::string>> bad = {
      {[](workflows::EvaluationConfig& x) { x.scenario = 4; }, "--scenario"},
      {[](workflows::EvaluationConfig& x) { x.scenes = 0; }, "--scenes"},
      {[](workflows::EvaluationConfig& x) { x.min_objects = 0; }, "--min-objects"},
      {[](workflows::EvaluationConfig& x) { x.max_objects = 6; }, "--max-objects"},
      {[](workflows::EvaluationConfig& x) { x.shard_index = 3; }, "--shard"},
      {[](workflows::EvaluationConfig& x) { x.planner = "magic"; }, "--planner"},
      {[](workflows::EvaluationConfig& x) { x.no_grs_sort = true; }, "--no-grs-sort"},  // diffusion only
      {[](workflows::EvaluationConfig& x) { x.no_valid_mask = true; }, "--no-valid-mask"},
      {[](workflows::EvaluationConfig& x) { x.no_bin_conditioning = true; }, "--no-bin-conditioning"},
      {[](workflows::EvaluationConfig& x) { x.no_hand_region_order = true; }, "--no-hand-region-order"},
      {[](workflows::EvaluationConfig& x) { x.no_pad_overlap_order = true; }, "--no-pad-overlap-order"},
      {[](workflows::EvaluationConfig& x) { x.no_hand_region_defer = true; }, "--no-hand-region-defer"},
      {[](workflows::EvaluationConfig& x) { x.weights = "/nonexistent.pt"; }, "--weights"},
      {[](workflows::EvaluationConfig& x) { x.catalog = "/nonexistent_catalog.json"; }, "--objects"},
      {[](workflows::EvaluationConfig& x) { x.ff_threshold = 0.7; }, "--ff-threshold"},  // baseline only
      {[](workflows::EvaluationConfig& x) {
         x.planner = "baseline";
         x.ff_threshold = 1.5;
       },
       "--ff-threshold"},
      {[](workflows::EvaluationConfig& x) { x.critic_threshold = 0.7; }, "--critic-threshold"},  // diffusion only
      {[](workflows::EvaluationConfig& x) {
         x.planner = "diffusion";
         x.critic_threshold = -0.5;
       },
       "--critic-threshold"},
      {[](workflows::EvaluationConfig& x) {
         x.planner = "diffusion";
         x.no_pose_critic = true;
         x.critic_threshold = 0.7;
       },
       "--critic-threshold"},
      {[](workflows::EvaluationConfig& x) { x.denoising_steps = 50; }, "--denoising-steps"},  // diffusion only
      {[](workflows::EvaluationConfig& x) {
         x.planner = "diffusion";
         x.denoising_steps = 101;
       },
       "--denoising-steps"},
      {[](workflows::EvaluationConfig& x) {
         x.planner = "diffusion";
         x.denoising_steps = -3;
       },
       "--denoising-steps"},
      {[](workflows::EvaluationConfig& x) { x.out_dir.clear(); }, "--out"}};
  // A set option is valid and shows in the command, the label and the identity (absent when at its
  // default); returns the configuration read back from that identity.
  const auto expect_recorded = [&c](const workflows::EvaluationConfig& x, const std::string& flag,
                                    const std::string& label, const std::string& key) {
    EXPECT_NO_THROW(x.Validate()) << flag;
    EXPECT_NE(x.Command().find(flag), std::string::npos) << x.Command();
    EXPECT_NE(x.Label().find(label), std::string::npos) << x.Label();
    EXPECT_FALSE(c.GroupIdentity().contains(key)) << key;
    return workflows::ConfigFromJson(x.GroupIdentity(), "test");
  };
  // A diffusion step count.
  workflows::EvaluationConfig e = c;
  e.planner = "diffusion";
  e.denoising_steps = 50;
  EXPECT_EQ(expect_recorded(e, "--denoising-steps 50", "50 denoising steps", "denoising_steps").denoising_steps, 50);
  // So is a diffusion critic threshold.
  workflows::EvaluationConfig d = c;
  d.planner = "diffusion";
  d.critic_threshold = 0.85;
  EXPECT_EQ(expect_recorded(d, "--critic-threshold 0.85", "critic threshold 0.85", "critic_threshold").critic_threshold,
            0.85);
  // The hand-region ablations likewise.
  struct Ablation {
    bool workflows::EvaluationConfig::*field;
    const char* flag;
    const char* label;
    const char* key;
  };
  const Ablation hand_region_ablations[] = {
      {&workflows::EvaluationConfig::no_hand_region_order, "--no-hand-region-order", "no hand-region order", "no_hand_region_order"},
      {&workflows::EvaluationConfig::no_pad_overlap_order, "--no-pad-overlap-order", "no pad-overlap order", "no_pad_overlap_order"},
      {&workflows::EvaluationConfig::no_hand_region_defer, "--no-hand-region-defer", "no hand-region defer", "no_hand_region_defer"}};
  for (const Ablation& a : hand_region_ablations) {
    workflows::EvaluationConfig x = c;
    x.planner = "diffusion";
    x.*a.field = true;
    EXPECT_TRUE(expect_recorded(x, a.flag, a.label, a.key).*a.field) << a.flag;
  }
  // A baseline threshold is part of the command, the identity and the label, and survives the JSON.
  workflows::EvaluationConfig b = c;
  b.planner = "baseline";
  b.ff_threshold = 0.7;
  EXPECT_EQ(b.GroupIdentity().at("ff_threshold").get<double>(), 0.7);
  // (its absence at the default keeps old checkpoints' identity)
  EXPECT_EQ(expect_recorded(b, "--ff-threshold 0.7", "FF threshold 0.7", "ff_threshold").ff_threshold, 0.7);
  for (const auto& [change, flag] : bad) {
    workflows::EvaluationConfig x = c;
    change(x);
    try {
      x.Validate();
      ADD_FAILURE() << flag << " accepted";
    } catch (const twinpick::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(flag), std::string::npos) << e.what();
    }
  }
}

TEST(HistogramImage, DrawsAxesBarsAndBothSeries) {
  workflows::HistogramSeries a{"diffusion", {0.1, 0.2, 0.2, 0.3, 0.25, 0.22}};
  workflows::HistogramSeries b{"baseline", {0.5, 0.6, 0.9, 1.2, 0.7}};
  workflows::HistogramOptions options;
  const std::vector<unsigned char> png = workflows::RenderHistogramPng({a, b}, options);
  const cv::Mat img = cv::imdecode(png, cv::IMREAD_COLOR);
  ASSERT_FALSE(img.empty());
  EXPECT_EQ(img.cols, options.width_px);
  EXPECT_EQ(img.rows, options.height_px);
  // Ink everywhere it should be: not blank, and both series' colours (blue-ish, orange-ish).
  int non_white = 0, blueish = 0, orangeish = 0;
  for (int y = 0; y < img.rows; ++y)
    for (int x = 0; x < img.cols; ++x) {
      const cv::Vec3b p = img.at<cv::Vec3b>(y, x);
      non_white += p[0] < 240 || p[1] < 240 || p[2] < 240;
      blueish += p[0] > p[2] + 60;
      orangeish += p[2] > p[0] + 60;
    }
  EXPECT_GT(non_white, img.rows * img.cols / 50);
  EXPECT_GT(blueish, 500);
  EXPECT_GT(orangeish, 500);
  // Written atomically to a file.
  const fs::path path = fs::temp_directory_path() / ("twinpick_hist_" + std::to_string(::getpid()) + ".png");
  workflows::WriteHistogramPng(path.string(), {a}, options);
  EXPECT_FALSE(cv::imread(path.string()).empty());
  fs::remove(path);
}

}  // namespace
}  // namespace twinpick

namespace twinpick {
namespace {

TEST(EvaluationStatistics, Wilson95MatchesTheTextbookValues) {
  // 8 of 10: 0.490 - 0.943; 0 of 20: 0 - 0.161; 50 of 50: 0.929 - 1.
  auto [lo, hi] = workflows::Wilson95(8, 10);
  EXPECT_NEAR(lo, 0.490, 0.001);
  EXPECT_NEAR(hi, 0.943, 0.001);
  std::tie(lo, hi) = workflows::Wilson95(0, 20);
  EXPECT_NEAR(lo, 0.0, 1e-12);
  EXPECT_NEAR(hi, 0.161, 0.001);
  std::tie(lo, hi) = workflows::Wilson95(50, 50);
  EXPECT_NEAR(lo, 0.929, 0.001);
  EXPECT_NEAR(hi, 1.0, 1e-12);
  std::tie(lo, hi) = workflows::Wilson95(0, 0);
  EXPECT_EQ(lo, 0.0);
  EXPECT_EQ(hi, 1.0);
}

TEST(EvaluationStatistics, PairedComparisonCountsFirstTrialsAndMcNemar) {
  // 10 scenes: both succeed on 3, only A on 6, only B on 0, neither on 1 -> exact p = 2 / 2^6.
  workflows::MergedEvaluation a, b;
  a.config.scenes = b.config.scenes = 10;
  b.config.planner = "baseline";
  for (int k = 0; k < 10; ++k) {
    workflows::TrialRecord t;
    t.scene_index = k;
    t.trial = 0;
    t.outcome = k < 9 ? "success" : "drop";
    a.trials.push_back(t);
    t.outcome = k < 3 ? "success" : "IK";
    b.trials.push_back(t);
    t.trial = 1;  // later trials do not count
    t.outcome = "success";
    b.trials.push_back(t);
  }
  workflows::PairedComparison c;
  ASSERT_TRUE(workflows::ComparePaired(a, b, &c));
  EXPECT_EQ(c.both, 3);
  EXPECT_EQ(c.only_a, 6);
  EXPECT_EQ(c.only_b, 0);
  EXPECT_EQ(c.neither, 1);
  EXPECT_NEAR(c.mcnemar_p, 2.0 / 64.0, 1e-12);
  // Other scenes: no comparison.
  b.config.seed = 99;
  EXPECT_FALSE(workflows::ComparePaired(a, b, &c));
}

}  // namespace
}  // namespace twinpick
