// Perception on a real twin render (cam_pick of a generated scene) and `twinpick grasp-eval`:
// bad flags, a missing weights file, and one-scene runs of both detectors with untrained networks.
#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <string>

#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include "workflows/evaluation/diffusion_grasp_choice.h"
#include "workflows/evaluation/grasp_evaluation.h"
#include "workflows/validation/perception_frame.h"
#include "tests/app/run_twinpick.h"
#include "tests/render/skip_without_egl.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;
using planner::perception::PerceptionInput;
using planner::perception::TsdfGrid;

fs::path TempDir(const std::string& name) {
  const fs::path p = fs::temp_directory_path() / ("twinpick_" + name + "_" + std::to_string(::getpid()));
  fs::remove_all(p);
  fs::create_directories(p);
  return p;
}

// Share of points for which pred holds (0 for none).
template <typename Pred>
double Share(const std::vector<Eigen::Vector3d>& points, Pred pred) {
  if (points.empty()) return 0.0;
  return static_cast<double>(std::count_if(points.begin(), points.end(), pred)) / points.size();
}

bool InCube(const TsdfGrid& g, const Eigen::Vector3d& p) {
  int i, j, k;
  return g.VoxelOf(p, &i, &j, &k);
}

// World points of object i's pixels that lie in a flat patch facing the camera: every pixel
// within 5 pixels has the same label and a depth within 5 mm.
std::vector<Eigen::Vector3d> FlatPatchPoints(const render::SensorFrame& f, int object_index) {
  const auto label = static_cast<std::uint16_t>(object_index + 1);
  const auto& K = f.intrinsics;
  std::vector<Eigen::Vector3d> points;
  for (int v = 5; v < f.mask.rows - 5; ++v) {
    for (int u = 5; u < f.mask.cols - 5; ++u) {
      if (f.mask.at<std::uint16_t>(v, u) != label) continue;
      float lo = 1e9f, hi = 0.0f;
      bool same = true;
      for (int dv = -5; dv <= 5 && same; ++dv) {
        for (int du = -5; du <= 5 && same; ++du) {
          same = f.mask.at<std::uint16_t>(v + dv, u + du) == label;
          lo = std::min(lo, f.depth_m.at<float>(v + dv, u + du));
          hi = std::max(hi, f.depth_m.at<float>(v + dv, u + du));
        }
      }
      if (!same || hi - lo > 0.005f) continue;
      const double d = f.depth_m.at<float>(v, u);
      points.push_back(f.X_WC * Eigen::Vector3d((u - K.cx_px) * d / K.fx_px, (v - K.cy_px) * d / K.fy_px, d));
    }
  }
  return points;
}

// cam_pick of a generated 3-object scene: the target's observed surface is near zero in both
// volumes, just behind it negative, in front of it free; the other objects are free space in the
// target volume but surfaces in the scene volume; the column through the target pose crosses it.
TEST(PerceptionOnTwinRender, TargetSurfaceAndInteriorInBothVolumes) {
  SKIP_WITHOUT_EGL();
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  twin::SceneOptions options;
  options.min_objects = 3;
  options.max_objects = 3;
  const twin::Scene scene = twin::GenerateScene(1, 4, catalog, twin::MjcfDir(), options);
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  twin::DataPtr data = twin::MakeData(*model);
  twin::SetReadyPose(*model, *data, twin::CellIndex::Resolve(*model));
  render::OffscreenRenderer renderer(*model, 640, 480);
  const render::SensorFrame frame = render::CaptureSensorFrame(renderer, *data, "cam_pick");

  // The conversion is an exact copy.
  const auto image = workflows::ToDepthImage(frame);
  ASSERT_EQ(image.width_px, 640);
  ASSERT_EQ(image.height_px, 480);
  EXPECT_DOUBLE_EQ(image.fx_px, frame.intrinsics.fx_px);
  EXPECT_DOUBLE_EQ(image.cy_px, frame.intrinsics.cy_px);
  EXPECT_TRUE(image.X_WC.isApprox(frame.X_WC));
  for (const auto& [u, v] : {std::pair{0, 0}, std::pair{320, 240}, std::pair{639, 479}, std::pair{100, 400}}) {
    EXPECT_EQ(image.depth_m[v * 640 + u], frame.depth_m.at<float>(v, u));
    EXPECT_EQ(image.mask[v * 640 + u], frame.mask.at<std::uint16_t>(v, u));
  }

  const int target = scene.target_object;
  const PerceptionInput input = workflows::PerceiveTarget(renderer, *model, *data, target);
  const Eigen::Vector3d p_target = frame.objects.at(target).p_WO_m;
  EXPECT_TRUE(input.p_target_W_m.isApprox(p_target));
  EXPECT_TRUE(input.scene.origin_W_m.isApprox(planner::perception::CubeOriginForTarget(p_target, 0.0)));
  EXPECT_EQ(static_cast<int>(input.target_cloud_W_m.size()), static_cast<int>(frame.ObjectPointsWorld(target).size()));
  ASSERT_GT(input.target_cloud_W_m.size(), 500u);

  // Target surface, 2 voxels behind it and 6 voxels in front of it along the camera ray, at
  // pixels inside a flat patch of the object (11 x 11 pixels of the same label within 5 mm of
  // depth: trilinear sampling reads voxel centres up to a voxel, 5-7 pixels, away).
  const Eigen::Vector3d camera_W = frame.X_WC.translation();
  std::vector<Eigen::Vector3d> surface, behind, in_front;
  for (const auto& p : FlatPatchPoints(frame, target)) {
    const Eigen::Vector3d ray = (p - camera_W).normalized();
    if (!InCube(input.scene, p) || !InCube(input.scene, p + 2 * 0.0075 * ray) || !InCube(input.scene, p - 6 * 0.0075 * ray)) continue;
    surface.push_back(p);
    behind.push_back(p + 2 * 0.0075 * ray);
    in_front.push_back(p - 6 * 0.0075 * ray);
  }
  ASSERT_GT(surface.size(), 50u);
  for (const TsdfGrid* g : {&input.scene, &input.target}) {
    EXPECT_GT(Share(surface, [&](const auto& p) { return std::abs(g->Sample(p)) < 0.3f; }), 0.95);
    EXPECT_GT(Share(behind, [&](const auto& p) { return g->Sample(p) < 0.0f; }), 0.95);
    EXPECT_GT(Share(in_front, [&](const auto& p) { return g->Sample(p) > 0.95f; }), 0.95);
  }

  // The other objects: surfaces in the scene volume, free space in the target volume.
  std::vector<Eigen::Vector3d> others;
  for (int i = 0; i < static_cast<int>(scene.objects.size()); ++i) {
    if (i == target) continue;
    for (const auto& p : FlatPatchPoints(frame, i)) {
      if (InCube(input.scene, p)) others.push_back(p);
    }
  }
  std::cout << "flat-patch points: target " << surface.size() << ", other objects in the cube " << others.size() << "\n";
  if (!others.empty()) {
    EXPECT_GT(Share(others, [&](const auto& p) { return std::abs(input.scene.Sample(p)) < 0.3f; }), 0.95);
    EXPECT_GT(Share(others, [&](const auto& p) { return input.target.Sample(p) > 0.95f; }), 0.95);
  }

  // The voxel column through the target's pose position crosses the target (a value <= 0).
  int i, j, k;
  ASSERT_TRUE(input.target.VoxelOf(Eigen::Vector3d(p_target.x(), p_target.y(), 0.001), &i, &j, &k));
  float column_min = 1.0f;
  for (int kk = 0; kk < input.target.side; ++kk) column_min = std::min(column_min, input.target.At(i, j, kk));
  EXPECT_LE(column_min, 0.0f);
  // Far above every object the cube is free.
  EXPECT_EQ(input.scene.At(i, j, 39), 1.0f);

  // Unknown target index.
  EXPECT_THROW(workflows::PerceiveTarget(renderer, *model, *data, 7), twinpick::InputError);
}

TEST(GraspEvalCommand, BadFlagsExitTwo) {
  const std::string out = "--out " + TempDir("grasp_eval_bad").string();
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"grasp-eval --detector vgn --scenes 1 --untrained-seed 1 " + out, "--detector"},
      {"grasp-eval --detector ff --scenes 0 --untrained-seed 1 " + out, "--scenes"},
      {"grasp-eval --detector diffusion --scenes 1 --samples 0 --untrained-seed 1 " + out, "--samples"},
      {"grasp-eval --scenes 1 " + out, "--detector"},
      {"grasp-eval --detector diffusion --scenes 1 --mask-stats 65 --untrained-seed 1 " + out, "--mask-stats"},
      {"grasp-eval --detector diffusion --scenes 1 --selection best --untrained-seed 1 " + out, "--selection"},
      {"grasp-eval --detector ff --scenes 1 --quality-threshold 1.5 --untrained-seed 1 " + out, "--quality-threshold"},
      {"grasp-eval --detector ff --scenes 1 --objects /nonexistent/objects --untrained-seed 1 " + out, "/nonexistent/objects"}};
  for (const auto& [args, flag] : cases) {
    const auto r = testing::RunTwinpick(args);
    EXPECT_EQ(r.exit_code, 2) << args << "\n" << r.output;
    EXPECT_NE(r.output.find(flag), std::string::npos) << "names " << flag << ": " << r.output;
  }
}

TEST(GraspEvalCommand, MissingWeightsFileExitsTwoNamingThePath) {
  const fs::path dir = TempDir("grasp_eval_weights");
  const std::string missing = (dir / "no_such_weights.pt").string();
  const auto r = testing::RunTwinpick("grasp-eval --detector ff --scenes 1 --weights " + missing + " --out " + (dir / "out").string());
  EXPECT_EQ(r.exit_code, 2) << r.output;
  EXPECT_NE(r.output.find(missing), std::string::npos) << r.output;
  EXPECT_FALSE(fs::exists(dir / "out" / "results.json"));
}

// Reads OUT/results.json and checks that its counts agree with each other and with the trials.
nlohmann::json CheckResults(const fs::path& out, int scenes) {
  std::ifstream in(out / "results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  EXPECT_EQ(j["schema"], "twinpick.grasp_eval");
  EXPECT_TRUE(j["complete"].get<bool>());
  EXPECT_TRUE(j["networks"]["untrained"].get<bool>());
  const auto& s = j["summary"];
  EXPECT_EQ(s["trials"], scenes);
  EXPECT_EQ(j["trials"].size(), static_cast<std::size_t>(scenes));
  int outcome_sum = 0, successes = 0, executed = 0;
  for (const auto& [name, n] : s["outcomes"].items()) outcome_sum += n.get<int>();
  for (const auto& t : j["trials"]) {
    successes += t["outcome"] == "success";
    executed += t["has_grasp"].get<bool>();
    EXPECT_EQ(t["has_grasp"].get<bool>(), t["outcome"] != "no_detection") << t.dump();
    EXPECT_GE(t["objects"].get<int>(), 1);
    EXPECT_LE(t["objects"].get<int>(), 5);
    EXPECT_EQ(t["target_name"].get<std::string>().rfind("eval_", 0), 0u) << "held-out objects only";
  }
  EXPECT_EQ(outcome_sum, scenes);
  EXPECT_EQ(s["successes"], successes);
  EXPECT_EQ(s["executed"], executed);
  EXPECT_DOUBLE_EQ(s["success_rate"].get<double>(), static_cast<double>(successes) / scenes);
  std::ifstream md_in(out / "results.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("UNTRAINED NETWORKS"), std::string::npos) << md;
  return j;
}

TEST(GraspEvalCommand, OneSceneWithUntrainedNetworksBothDetectorsAndResume) {
  SKIP_WITHOUT_EGL();
  const fs::path dir = TempDir("grasp_eval_run");
  // FF: the best grasp by quality (untrained heads may pass no threshold: no_detection is a valid outcome).
  const std::string ff = "grasp-eval --detector ff --scenes 1 --seed 5 --untrained-seed 1 --out " + (dir / "ff").string();
  const auto r_ff = testing::RunTwinpick(ff);
  ASSERT_EQ(r_ff.exit_code, 0) << r_ff.output;
  EXPECT_NE(r_ff.output.find("UNTRAINED"), std::string::npos) << r_ff.output;
  EXPECT_NE(r_ff.output.find("scene 1/1"), std::string::npos) << r_ff.output;
  CheckResults(dir / "ff", 1);

  // Diffusion: samples drawn per bin, the mask keeps a subset.
  const std::string diff = "grasp-eval --detector diffusion --scenes 1 --seed 5 --samples 8 --untrained-seed 1 --out " +
                           (dir / "diff").string();
  const auto r_diff = testing::RunTwinpick(diff);
  ASSERT_EQ(r_diff.exit_code, 0) << r_diff.output;
  const nlohmann::json j = CheckResults(dir / "diff", 1);
  const auto& t = j["trials"][0];
  const int drawn = t["samples_drawn"].get<int>();
  EXPECT_GE(drawn, 8);
  EXPECT_LE(drawn, 24);
  EXPECT_EQ(drawn % 8, 0);
  EXPECT_LE(t["samples_in_mask"].get<int>(), drawn);
  EXPECT_EQ(t["samples_in_mask"].get<int>() > 0, t["has_grasp"].get<bool>());
  EXPECT_EQ(j["summary"]["samples_drawn"], drawn);

  // The same command resumes from the checkpoint (nothing re-run, same results); another
  // configuration in the same folder is refused.
  const auto again = testing::RunTwinpick(diff);
  ASSERT_EQ(again.exit_code, 0) << again.output;
  EXPECT_NE(again.output.find("resuming, 1 scene(s)"), std::string::npos) << again.output;
  std::ifstream in(dir / "diff" / "results.json");
  nlohmann::json resumed = nlohmann::json::parse(in)["trials"], first = j["trials"];
  ASSERT_EQ(resumed.size(), 1u);
  // The pose goes through a text round trip: compare it to 1e-9, the rest exactly.
  const auto& q1 = resumed[0]["X_WH"]["q_wxyz"];
  const auto& q0 = first[0]["X_WH"]["q_wxyz"];
  for (int c = 0; c < 4; ++c) EXPECT_NEAR(q1[c].get<double>(), q0[c].get<double>(), 1e-9);
  resumed[0].erase("X_WH");
  first[0].erase("X_WH");
  EXPECT_EQ(resumed, first);
  const auto other = testing::RunTwinpick("grasp-eval --detector diffusion --scenes 1 --seed 6 --samples 8 --untrained-seed 1 --out " +
                                          (dir / "diff").string());
  EXPECT_EQ(other.exit_code, 2) << other.output;
  EXPECT_NE(other.output.find("seed"), std::string::npos) << other.output;
}

TEST(GraspEvalCommand, OwnObjectsAndMaskStatistics) {
  SKIP_WITHOUT_EGL();
  // The wide set's held-out shapes; 3 unmasked samples tried in the floating hand per scene.
  const fs::path dir = TempDir("grasp_eval_masks");
  const std::string objects = twin::AssetsDir() + "/objects/wide/catalog.json";
  const auto r = testing::RunTwinpick("grasp-eval --detector diffusion --scenes 1 --seed 5 --samples 8 --mask-stats 3 "
                                      "--untrained-seed 1 --objects " + objects + " --out " + (dir / "diff").string());
  ASSERT_EQ(r.exit_code, 0) << r.output;
  std::ifstream in(dir / "diff" / "results.json");
  const nlohmann::json j = nlohmann::json::parse(in);
  const auto& t = j["trials"][0];
  EXPECT_EQ(t["target_name"].get<std::string>().rfind("w_eval_", 0), 0u) << t["target_name"];
  ASSERT_EQ(t["mask_samples"].size(), 3u);
  int lifted = 0, passed = 0;
  for (const auto& m : t["mask_samples"]) {
    EXPECT_EQ(m["critic"].get<double>(), -1.0);  // untrained networks hold no critic
    // What the checks said about each tried sample, and the trial's outcome.
    EXPECT_GE(m["hand_rank"].get<int>(), 0);
    EXPECT_LE(m["hand_rank"].get<int>(), 4);
    EXPECT_GE(m["region_points"].get<int>(), 0);
    EXPECT_GE(m["sweep_points"].get<int>(), 0);
    EXPECT_GE(m["scene_sweep_points"].get<int>(), 0);
    EXPECT_EQ(m["success"].get<bool>(), m["outcome"] == "success") << m.dump();
    lifted += m["success"].get<bool>();
    passed += m["validness_pass"].get<bool>();
  }
  const auto& stats = j["summary"]["mask_stats"];
  EXPECT_EQ(stats["tried"], 3);
  EXPECT_EQ(stats["successes"], lifted);
  EXPECT_EQ(stats["validness_pass"], passed);
  EXPECT_EQ(stats["critic_pass"], 0);
  std::ifstream md_in(dir / "diff" / "results.md");
  const std::string md((std::istreambuf_iterator<char>(md_in)), std::istreambuf_iterator<char>());
  EXPECT_NE(md.find("| pose critic |"), std::string::npos) << md;
  // The default selection ran the hand-region check on the chosen pose.
  if (t["has_grasp"].get<bool>()) {
    EXPECT_GE(t["hand_rank"].get<int>(), 0) << t.dump();
  }
}

TEST(GraspEvalSelection, RankThenClearApproachThenCriticOrGrs) {
  auto survivor = [](int rank, bool clear, double critic, double grs_N) {
    workflows::DiffusionChoice c;
    c.found = true;
    c.hand_rank = rank;
    c.approach_clear = clear;
    c.critic = critic;
    c.grs_N = grs_N;
    return c;
  };
  // The hand-region rank decides first, whatever the rest says.
  EXPECT_TRUE(workflows::DiffusionSurvivorFirst(survivor(4, false, 0.1, 1.0), survivor(3, true, 0.9, 50.0), true));
  EXPECT_FALSE(workflows::DiffusionSurvivorFirst(survivor(3, true, 0.9, 50.0), survivor(4, false, 0.1, 1.0), true));
  // Same rank: a clear approach first.
  EXPECT_TRUE(workflows::DiffusionSurvivorFirst(survivor(4, true, 0.1, 1.0), survivor(4, false, 0.9, 50.0), true));
  // Same rank and clearance: the critic, or GRS without one.
  EXPECT_TRUE(workflows::DiffusionSurvivorFirst(survivor(4, true, 0.9, 1.0), survivor(4, true, 0.5, 50.0), true));
  EXPECT_FALSE(workflows::DiffusionSurvivorFirst(survivor(4, true, 0.9, 1.0), survivor(4, true, 0.5, 50.0), false));
  // The GRS order (rank -1, never clear): GRS alone; a tie goes to neither.
  EXPECT_TRUE(workflows::DiffusionSurvivorFirst(survivor(-1, false, -1, 40.0), survivor(-1, false, -1, 30.0), false));
  EXPECT_FALSE(workflows::DiffusionSurvivorFirst(survivor(-1, false, -1, 30.0), survivor(-1, false, -1, 30.0), false));
  EXPECT_EQ(workflows::DiffusionOrderByName("checked"), workflows::DiffusionOrder::kChecked);
  EXPECT_EQ(workflows::DiffusionOrderByName("planner"), workflows::DiffusionOrder::kPlanner);
  EXPECT_EQ(workflows::DiffusionOrderByName("grs"), workflows::DiffusionOrder::kGrs);
  EXPECT_THROW(workflows::DiffusionOrderByName("best"), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick
