#pragma once
// `twinpick datagen`: grasp-learning samples from the twin (docs/datagen.md). Per scene: generate
// and settle (twin::GenerateScene, training objects), render cam_pick, build both TSDF volumes,
// label the target's grasps (cached per-object simulation labels projected into the scene), and
// write DIR/scene_<seed>.tpgs (planner/grasp/grasp_dataset.h). Resumable, shardable, deterministic.
#include <cstdint>
#include <iosfwd>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "planner/grasp/grasp_dataset.h"

namespace twinpick::workflows {

struct DatagenOptions {
  std::string out_dir;
  int num_scenes = 0;              // scene indices 0 .. num_scenes - 1
  std::uint64_t seed = 0;          // scene i has seed + i
  std::uint64_t label_seed = 0;    // the per-object labels' sampler seed (shared by runs with other --seed)
  int shard_index = 0;             // this process takes the indices with i % shard_count == shard_index
  int shard_count = 1;
  std::string object_set = "train";
  std::string objects;             // --objects: catalog JSON or mesh folder ("" = the shipped catalog)
  int candidates_per_object = 32;  // antipodal candidates simulated per object (x 2 modes)
  // cam_pick's noise model (issue 10, docs/depth_noise.md): none (the exact render), kinect, d435.
  // With noise the frame also gets the planners' depth-hole filling, so the volumes are what a
  // perception planner would see. One folder holds one setting (the card records it).
  std::string depth_noise = "none";
  std::string command_line;        // recorded in the dataset card
  void Validate() const;           // throws twinpick::InputError naming the flag
};

// What writes the folder's samples (workflows/report/provenance.h); one per folder.
nlohmann::json DatagenProvenance(const DatagenOptions& options);

// Scene index i: its seed and its scenario (layouts 1 and 2 alternate: both pick areas).
std::uint64_t SceneSeed(const DatagenOptions& options, int index);
int SceneScenario(int index);
// DIR/scene_<seed, 6 digits>.tpgs
std::string SceneSamplePath(const std::string& out_dir, std::uint64_t scene_seed);

struct DatagenSummary {
  int assigned = 0;     // scene indices of this shard
  int written = 0;
  int skipped = 0;      // the file existed (resume)
  int failed = 0;       // generation threw; the message went to the log
  int objects_computed = 0;  // object label files computed in this run
  double wall_s = 0.0;
};

// One scene end to end (also used by the tests). Throws on failure; writes nothing then.
planner::grasp::GraspSample GenerateGraspSample(const DatagenOptions& options, int index);

// The whole run; progress lines (rate, ETA) go to `log`. Rewrites the dataset card at the end.
DatagenSummary RunDatagen(const DatagenOptions& options, std::ostream& log);

// card.json + card.md from every sample in out_dir (atomic writes).
void WriteDatasetCard(const std::string& out_dir, const DatagenOptions& options, const DatagenSummary& run);

}  // namespace twinpick::workflows
