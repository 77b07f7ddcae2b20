#include "workflows/datagen/datagen.h"

#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "workflows/report/provenance.h"
#include "workflows/validation/perception_frame.h"
#include "planner/grasp/object_grasp_labels.h"
#include "planner/grasp/scene_grasp_labels.h"
#include "planner/perception/depth_holes.h"
#include "planner/perception/tsdf.h"
#include "twin/atomic_file.h"
#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "twin/render/depth_noise.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"
#include "twin/scene_mjcf.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;
using planner::grasp::GraspSample;

// Everything a run shares between scenes: the catalog and the label options.
struct Generator {
  explicit Generator(const DatagenOptions& o)
      : options(o), mjcf_dir(twin::MjcfDir()),
        catalog(twin::LoadObjectsArgument(o.objects)),
        objects_dir((fs::path(o.out_dir) / "objects").string()) {
    labels.num_candidates = o.candidates_per_object;
  }

  GraspSample Generate(int index, bool* computed_object) const {
    const std::uint64_t scene_seed = SceneSeed(options, index);
    const int scenario = SceneScenario(index);
    // Scene: training objects dropped and settled in the scenario's pick square.
    twin::SceneOptions scene_options;
    scene_options.object_set = options.object_set;
    const twin::Scene scene = twin::GenerateScene(scenario, scene_seed, catalog, mjcf_dir, scene_options);
    const std::vector<twin::TriangleMesh> meshes = twin::LoadSceneMeshes(scene);
    const twin::ModelPtr model = twin::LoadSceneModelWithMeshes(scene, meshes, mjcf_dir);
    twin::DataPtr data = twin::MakeData(*model);
    twin::SetReadyPose(*model, *data, twin::CellIndex::Resolve(*model));
    // Depth + mask from cam_pick, both TSDF volumes (one renderer per scene model; the EGL context is shared).
    render::OffscreenRenderer renderer(*model, model->vis.global.offwidth, model->vis.global.offheight);
    const int target = scene.target_object;
    const twin::SceneObject& target_object = scene.objects.at(target);
    render::SensorFrame frame = render::CaptureSensorFrame(renderer, *data, twin::names::kPickCamera);
    const render::DepthNoiseModel noise = render::DepthNoiseByName(options.depth_noise);
    render::ApplyDepthNoise(noise, scene_seed, frame.intrinsics.fx_px, &frame.depth_m, &frame.mask);
    const planner::perception::PerceptionInput input =
        PerceiveTarget(frame, target, noise.IsNone() ? 0 : planner::perception::kPlannerFillDepthHolesPx);
    // Labels: the target's cached simulation labels, projected into this scene.
    const planner::grasp::ObjectGraspLabels object_labels = planner::grasp::CachedObjectGraspLabels(
        target_object.descriptor, objects_dir, mjcf_dir, options.label_seed, labels, computed_object);
    planner::grasp::SceneGraspLabelOptions scene_label_options;
    scene_label_options.seed = scene_seed;
    const planner::grasp::SceneGraspLabels scene_labels =
        planner::grasp::LabelSceneGrasps(scene, meshes, target, object_labels, input.scene, scene_label_options);
    GraspSample sample;
    sample.seed = scene_seed;
    sample.scenario = scenario;
    sample.num_objects = static_cast<int>(scene.objects.size());
    sample.target_index = target;
    sample.target_name = target_object.descriptor.name;
    sample.scene = input.scene;
    sample.target = input.target;
    sample.grasps = scene_labels.grasps;
    sample.negative_points_W_m = scene_labels.negatives_W_m;
    return sample;
  }

  DatagenOptions options;
  std::string mjcf_dir;
  twin::ObjectCatalog catalog;
  std::string objects_dir;
  planner::grasp::ObjectGraspLabelOptions labels;
};

std::string Duration(double s) {
  if (!std::isfinite(s) || s < 0) return "?";
  char buf[32];
  const long t = static_cast<long>(s + 0.5);
  if (t >= 3600) std::snprintf(buf, sizeof buf, "%ldh%02ldm", t / 3600, (t / 60) % 60);
  else std::snprintf(buf, sizeof buf, "%ldm%02lds", t / 60, t % 60);
  return buf;
}

double Seconds(std::chrono::steady_clock::time_point t0) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
}

}  // namespace

void DatagenOptions::Validate() const {
  if (out_dir.empty()) throw twinpick::InputError("--out", "out", "an output folder is required");
  if (num_scenes < 1 || num_scenes > 1000000)
    throw twinpick::InputError("--scenes", "scenes", "must be in 1..1000000, got " + std::to_string(num_scenes));
  if (shard_count < 1 || shard_count > 1000 || shard_index < 0 || shard_index >= shard_count)
    throw twinpick::InputError("--shard", "shard", "must be i/N with 0 <= i < N <= 1000");
  if (object_set != "train" && object_set != "eval")
    throw twinpick::InputError("--object-set", "object_set", "must be train or eval, got '" + object_set + "'");
  if (candidates_per_object < 1 || candidates_per_object > 256)
    throw twinpick::InputError("--candidates", "candidates", "must be in 1..256");
  render::DepthNoiseByName(depth_noise);
}

nlohmann::json DatagenProvenance(const DatagenOptions& options) {
  ProvenanceInputs inputs;
  inputs.command = options.command_line;
  inputs.catalog_arg = options.objects;
  inputs.threads = 1;
  return MakeProvenance(inputs);
}

std::uint64_t SceneSeed(const DatagenOptions& options, int index) { return options.seed + static_cast<std::uint64_t>(index); }
int SceneScenario(int index) { return 1 + index % 2; }

std::string SceneSamplePath(const std::string& out_dir, std::uint64_t scene_seed) {
  char name[48];
  std::snprintf(name, sizeof name, "scene_%06llu.tpgs", static_cast<unsigned long long>(scene_seed));
  return (fs::path(out_dir) / name).string();
}

GraspSample GenerateGraspSample(const DatagenOptions& options, int index) {
  options.Validate();
  bool computed = false;
  return Generator(options).Generate(index, &computed);
}

DatagenSummary RunDatagen(const DatagenOptions& options, std::ostream& log) {
  options.Validate();
  const auto t0 = std::chrono::steady_clock::now();
  std::error_code ec;
  fs::create_directories(options.out_dir, ec);
  if (!fs::is_directory(options.out_dir)) throw twinpick::InputError("--out", "out", "cannot create folder " + options.out_dir);
  // One noise setting per folder: an earlier card with another one is refused.
  const fs::path old_card = fs::path(options.out_dir) / "card.json";
  if (fs::exists(old_card)) {
    std::string earlier = "none";
    nlohmann::json earlier_provenance;
    try {
      std::ifstream in(old_card);
      const nlohmann::json card = nlohmann::json::parse(in);
      earlier = card.value("depth_noise", std::string("none"));
      earlier_provenance = card.value("provenance", nlohmann::json());
    } catch (const std::exception&) {
      // An unreadable card is rewritten at the end; its samples are taken as they are.
    }
    if (earlier != options.depth_noise)
      throw twinpick::InputError("--depth-noise", "depth_noise",
                             "the folder's card.json records '" + earlier + "'; a folder holds one setting (use another --out)");
    // One build and one object catalogue per folder (a card without provenance predates it).
    const std::string changed =
        earlier_provenance.is_object() ? ProvenanceDifference(earlier_provenance, DatagenProvenance(options)) : "";
    if (!changed.empty())
      throw twinpick::InputError(old_card.string(), "provenance",
                                 "the folder's samples were written by another build or with other objects (" + changed +
                                     "); a folder holds one; use another --out");
  }
  const Generator generator(options);
  DatagenSummary summary;
  std::vector<int> todo;
  for (int i = options.shard_index; i < options.num_scenes; i += options.shard_count) {
    ++summary.assigned;
    if (fs::exists(SceneSamplePath(options.out_dir, SceneSeed(options, i)))) ++summary.skipped;  // resume
    else todo.push_back(i);
  }
  log << "[datagen] " << summary.assigned << " scenes in shard " << options.shard_index << "/" << options.shard_count
      << ": " << summary.skipped << " already there, " << todo.size() << " to generate -> " << options.out_dir << "\n";
  const bool tty = isatty(fileno(stderr)) && &log == &std::cerr;
  for (size_t n = 0; n < todo.size(); ++n) {
    const int i = todo[n];
    const std::uint64_t seed = SceneSeed(options, i);
    const auto ts = std::chrono::steady_clock::now();
    std::string note;
    try {
      bool computed = false;
      const GraspSample sample = generator.Generate(i, &computed);
      planner::grasp::WriteGraspSample(sample, SceneSamplePath(options.out_dir, seed));
      ++summary.written;
      if (computed) ++summary.objects_computed;
      int valid = 0;
      for (const auto& g : sample.grasps) valid += g.valid;
      note = sample.target_name + (computed ? " (labels computed)" : "") + ", " + std::to_string(valid) + "/" +
             std::to_string(sample.grasps.size()) + " valid";
    } catch (const twinpick::InputError&) {
      throw;  // bad input (catalog, data folder): stop
    } catch (const std::exception& e) {
      ++summary.failed;
      note = std::string("FAILED: ") + e.what();
    }
    // Progress: done / total, rate, ETA.
    const double elapsed = Seconds(t0);
    const double rate = (n + 1) / std::max(elapsed, 1e-9);
    char line[256];
    std::snprintf(line, sizeof line, "[datagen] %zu/%zu scene %llu (S%d) %.1f s | %.2f scenes/s, ETA %s | ", n + 1,
                  todo.size(), static_cast<unsigned long long>(seed), SceneScenario(i), Seconds(ts), rate,
                  Duration((todo.size() - n - 1) / rate).c_str());
    log << (tty ? "\r" : "") << line << note << (tty ? "\033[K" : "\n") << std::flush;
  }
  if (tty) log << "\n";
  summary.wall_s = Seconds(t0);
  WriteDatasetCard(options.out_dir, options, summary);
  log << "[datagen] wrote " << summary.written << ", skipped " << summary.skipped << ", failed " << summary.failed
      << " in " << Duration(summary.wall_s) << "; card: " << (fs::path(options.out_dir) / "card.md").string() << "\n";
  return summary;
}

void WriteDatasetCard(const std::string& out_dir, const DatagenOptions& options, const DatagenSummary& run) {
  // Statistics over every sample in the folder (all shards and runs).
  long scenes = 0, grasps = 0, valid = 0, power = 0, held_invalid = 0, negatives = 0;
  long per_scenario[4] = {0, 0, 0, 0};
  std::vector<long> bins(planner::grasp::kNumGrsBins, 0);
  std::vector<double> grs_valid;
  for (const std::string& path : planner::grasp::ListGraspSamples(out_dir)) {
    const GraspSample s = planner::grasp::ReadGraspSample(path);
    ++scenes;
    per_scenario[std::clamp(s.scenario, 1, 3)]++;
    negatives += static_cast<long>(s.negative_points_W_m.size());
    for (const auto& g : s.grasps) {
      ++grasps;
      power += g.mode == planner::grasp::GraspMode::kPower;
      if (!g.valid) {
        held_invalid += g.grs_N > 0.0;
        continue;
      }
      ++valid;
      ++bins[planner::grasp::GrsBin(g.grs_N)];
      grs_valid.push_back(g.grs_N);
    }
  }
  std::sort(grs_valid.begin(), grs_valid.end());
  auto quantile = [&](double q) { return grs_valid.empty() ? 0.0 : grs_valid[static_cast<size_t>(q * (grs_valid.size() - 1))]; };
  // Total generation time: this run plus the earlier runs recorded in the previous card.
  double total_wall_s = run.wall_s;
  const fs::path card_json = fs::path(out_dir) / "card.json";
  if (fs::exists(card_json)) {
    try {
      std::ifstream in(card_json);
      nlohmann::json old;
      in >> old;
      total_wall_s += old.value("total_wall_s", 0.0);
    } catch (const std::exception&) {
      // An unreadable old card only loses the earlier runs' time.
    }
  }
  nlohmann::json j;
  j["schema"] = "twinpick.grasp_dataset_card";
  j["version"] = 1;
  j["format"] = "TPGS v1 (docs/grasp_dataset.md)";
  j["scenes"] = scenes;
  j["scenes_per_scenario"] = {{"1", per_scenario[1]}, {"2", per_scenario[2]}, {"3", per_scenario[3]}};
  j["grasps"] = grasps;
  j["valid_grasps"] = valid;
  j["valid_fraction"] = grasps ? double(valid) / grasps : 0.0;
  j["power_fraction"] = grasps ? double(power) / grasps : 0.0;
  j["held_but_invalid"] = held_invalid;  // colliding, or weaker than the target's weight
  j["mean_grasps_per_scene"] = scenes ? double(grasps) / scenes : 0.0;
  j["mean_valid_per_scene"] = scenes ? double(valid) / scenes : 0.0;
  j["negative_points"] = negatives;
  j["grs_bin_edges_N"] = {planner::grasp::kGrsBinEdges_N[0], planner::grasp::kGrsBinEdges_N[1]};
  j["grs_bin_histogram_valid"] = bins;
  j["grs_valid_quantiles_N"] = {{"p10", quantile(0.1)}, {"p50", quantile(0.5)}, {"p90", quantile(0.9)}};
  j["object_set"] = options.object_set;
  j["objects"] = options.objects.empty() ? std::string("shipped catalog") : options.objects;
  j["seed"] = options.seed;
  j["label_seed"] = options.label_seed;
  j["candidates_per_object"] = options.candidates_per_object;
  j["depth_noise"] = options.depth_noise;
  j["last_run"] = {{"command", options.command_line}, {"shard", std::to_string(options.shard_index) + "/" + std::to_string(options.shard_count)},
                   {"assigned", run.assigned}, {"written", run.written}, {"skipped", run.skipped},
                   {"failed", run.failed}, {"objects_computed", run.objects_computed}, {"wall_s", run.wall_s}};
  j["total_wall_s"] = total_wall_s;
  const nlohmann::json provenance = DatagenProvenance(options);
  j["provenance"] = provenance;
  twin::WriteFileAtomic(card_json.string(), j.dump(2) + "\n");
  // The same as a short Markdown card.
  std::ostringstream md;
  char buf[512];
  md << "# Grasp dataset card\n\n";
  md << "Written by `twinpick datagen` (docs/datagen.md); files: `scene_<seed>.tpgs` (TPGS v1, docs/grasp_dataset.md).\n\n";
  md << "| item | value |\n|---|---|\n";
  std::snprintf(buf, sizeof buf, "| scenes | %ld (scenario 1: %ld, 2: %ld, 3: %ld) |\n", scenes, per_scenario[1], per_scenario[2], per_scenario[3]);
  md << buf;
  std::snprintf(buf, sizeof buf, "| grasps | %ld (%.1f per scene; power mode %.1f %%) |\n", grasps,
                scenes ? double(grasps) / scenes : 0.0, grasps ? 100.0 * power / grasps : 0.0);
  md << buf;
  std::snprintf(buf, sizeof buf, "| valid grasps | %ld (%.1f %%; %.1f per scene) |\n", valid, grasps ? 100.0 * valid / grasps : 0.0,
                scenes ? double(valid) / scenes : 0.0);
  md << buf;
  std::snprintf(buf, sizeof buf, "| GRS bins of valid grasps (<15 N / 15-30 N / >=30 N) | %ld / %ld / %ld |\n", bins[0], bins[1], bins[2]);
  md << buf;
  std::snprintf(buf, sizeof buf, "| GRS of valid grasps, p10 / p50 / p90 | %.1f / %.1f / %.1f N |\n", quantile(0.1), quantile(0.5), quantile(0.9));
  md << buf;
  std::snprintf(buf, sizeof buf, "| negative points | %ld |\n", negatives);
  md << buf;
  md << "| objects | " << (options.objects.empty() ? std::string("shipped catalog") : options.objects) << " |\n";
  md << "| object set | " << options.object_set << " |\n";
  md << "| depth noise | " << options.depth_noise << " |\n";
  std::snprintf(buf, sizeof buf, "| wall time | last run %.0f s, all runs %.0f s |\n", run.wall_s, total_wall_s);
  md << buf;
  md << "| last command | `" << options.command_line << "` |\n";
  md << "\n" << ProvenanceMarkdown(provenance);
  twin::WriteFileAtomic((fs::path(out_dir) / "card.md").string(), md.str());
}

}  // namespace twinpick::workflows
