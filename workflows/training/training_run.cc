#include "workflows/training/training_run.h"

#include <filesystem>
#include <fstream>
#include <ostream>
#include <set>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "planner/grasp/grasp_dataset.h"
#include "planner/learning/grasp_networks.h"
#include "planner/learning/validation.h"
#include "twin/atomic_file.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;
namespace learning = planner::learning;

// The dataset's id: the folder name, with the datagen card's seed and object set (DIR/card.json,
// docs/datagen.md) when present, and the number of scenes used.
std::string DatasetId(const std::string& dir, size_t scenes) {
  std::string id = fs::path(dir).lexically_normal().filename().string();
  const fs::path card = fs::path(dir) / "card.json";
  if (fs::exists(card)) {
    try {
      std::ifstream in(card);
      const nlohmann::json j = nlohmann::json::parse(in);
      if (j.contains("seed")) id += " seed " + j["seed"].dump();
      if (j.contains("object_set") && j["object_set"].is_string()) id += " objects " + j["object_set"].get<std::string>();
    } catch (const std::exception&) {
    }
  }
  return id + " (" + std::to_string(scenes) + " scenes)";
}

// One loss breakdown as a JSON object (the report's history).
std::string TermsJson(const learning::LossTerms& t) {
  std::ostringstream s;
  s << "{\"validness\": " << t.validness << ", \"grs\": " << t.grs << ", \"rotation\": " << t.rotation
    << ", \"width\": " << t.width << ", \"critic\": " << t.critic << ", \"diffusion\": " << t.diffusion
    << ", \"total\": " << t.total << "}";
  return s.str();
}

}  // namespace

TrainStatus RunTraining(TrainingRun& f, std::ostream& log, const std::atomic<bool>* stop) {
  learning::TrainOptions& opt = f.opt;
  opt.epochs = f.epochs;
  opt.joint = !f.diffusion_only;
  opt.bin_conditioning = !f.no_bin_conditioning;
  opt.out_path = f.out;
  opt.checkpoint_path = f.checkpoint;
  opt.Validate();
  if (f.max_scenes < 0) throw twinpick::InputError("--max-scenes", "", "must be >= 0 (0: all)");
  if (!opt.init_weights.empty() && !fs::is_regular_file(opt.init_weights))
    throw twinpick::InputError("--init", "", "weights file '" + opt.init_weights + "' not found");
  const fs::path out_dir = fs::path(f.out).parent_path();
  if (!out_dir.empty() && !fs::is_directory(out_dir))
    throw twinpick::InputError("--out", "", "folder '" + out_dir.string() + "' does not exist");

  // The scene files: the checkpoint's when resuming, else the folder's (first --max-scenes).
  std::vector<std::string> files = planner::grasp::ListGraspSamples(f.data);
  const std::vector<std::string> ckpt_names = opt.resume ? learning::CheckpointSceneNames(opt.CheckpointPath())
                                                         : std::vector<std::string>{};
  if (!ckpt_names.empty()) {
    const std::set<std::string> wanted(ckpt_names.begin(), ckpt_names.end());
    std::vector<std::string> kept;
    for (const auto& file : files)
      if (wanted.count(fs::path(file).filename().string())) kept.push_back(file);
    files = kept;
  } else if (f.max_scenes > 0 && static_cast<int>(files.size()) > f.max_scenes) {
    files.resize(f.max_scenes);
  }
  if (files.size() < 2) throw twinpick::InputError(f.data, "", "needs at least 2 scene samples (*.tpgs), found " +
                                                              std::to_string(files.size()));
  std::vector<learning::TrainingScene> scenes;
  scenes.reserve(files.size());
  for (size_t i = 0; i < files.size(); ++i) {
    scenes.push_back(learning::MakeTrainingScene(planner::grasp::ReadGraspSample(files[i]),
                                                 fs::path(files[i]).filename().string()));
    if ((i + 1) % 200 == 0 || i + 1 == files.size())
      log << "loaded " << i + 1 << "/" << files.size() << " samples" << std::endl;
  }
  opt.dataset_id = DatasetId(f.data, scenes.size());

  // Train; Ctrl-C stops at the next batch boundary with a checkpoint.
  const learning::TrainResult result = learning::Train(scenes, opt, log, stop);
  if (result.status == learning::TrainStatus::kInterrupted) return TrainStatus::kInterrupted;

  // Validation figures with the written file (also checks that it loads).
  const auto nets = learning::GraspNetworks::Load(f.out);
  std::vector<const learning::TrainingScene*> val;
  std::set<std::string> val_names(result.val_scenes.begin(), result.val_scenes.end());
  for (const auto& s : scenes)
    if (val_names.count(s.name)) val.push_back(&s);
  const learning::ValidationFigures fig =
      learning::ComputeValidationFigures(*nets, val, f.val_samples, f.val_sample_scenes, opt.seed + 7);
  std::ostringstream report;
  report << "{\n  \"weights\": \"" << f.out << "\",\n  \"dataset\": \"" << opt.dataset_id
         << "\",\n  \"joint_training\": " << (opt.joint ? "true" : "false")
         << ",\n  \"bin_conditioning\": " << (opt.bin_conditioning ? "true" : "false")
         << ",\n  \"init_weights\": \"" << opt.init_weights << "\",\n  \"epochs\": "
         << opt.epochs << ",\n  \"train_scenes\": " << result.train_scenes.size() << ",\n  \"val_scenes\": "
         << result.val_scenes.size() << ",\n  \"train_poses\": " << result.train_poses
         << ",\n  \"wall_s_this_run\": " << result.wall_s << ",\n  \"history\": [";
  double wall_total = 0;
  for (size_t i = 0; i < result.history.size(); ++i) {
    const auto& h = result.history[i];
    wall_total += h.wall_s;
    report << (i ? "," : "") << "\n    {\"epoch\": " << h.epoch << ", \"wall_s\": " << h.wall_s
           << ", \"train\": " << TermsJson(h.train) << ", \"val\": " << TermsJson(h.val) << "}";
  }
  report << "\n  ],\n  \"wall_s_all_epochs\": " << wall_total << ",\n  \"validation\": "
         << learning::ValidationFiguresJson(fig);
  // --val-data: the same figures and losses on scenes of other (held-out) shapes.
  if (!f.val_data.empty()) {
    std::vector<learning::TrainingScene> held;
    for (const std::string& file : planner::grasp::ListGraspSamples(f.val_data))
      held.push_back(learning::MakeTrainingScene(planner::grasp::ReadGraspSample(file), fs::path(file).filename().string()));
    if (held.empty()) throw twinpick::InputError(f.val_data, "--val-data", "holds no scene samples (*.tpgs)");
    std::vector<const learning::TrainingScene*> held_ptr;
    for (const auto& s : held) held_ptr.push_back(&s);
    const learning::ValidationFigures held_fig =
        learning::ComputeValidationFigures(*nets, held_ptr, f.val_samples, f.val_sample_scenes, opt.seed + 7);
    const learning::LossTerms held_loss = learning::EvaluateLosses(*nets, held, opt.joint, opt.bin_conditioning, opt.seed);
    report << ",\n  \"val_data\": \"" << f.val_data << "\",\n  \"val_data_scenes\": " << held.size()
           << ",\n  \"val_data_loss\": " << TermsJson(held_loss)
           << ",\n  \"val_data_validation\": " << learning::ValidationFiguresJson(held_fig);
    log << "held-out shapes (" << held.size() << " scenes): loss " << TermsJson(held_loss) << "\n"
              << learning::ValidationFiguresJson(held_fig) << "\n";
  }
  report << "\n}\n";
  const std::string report_path = f.report.empty() ? f.out + ".report.json" : f.report;
  twin::WriteFileAtomic(report_path, report.str());
  log << "validation: " << learning::ValidationFiguresJson(fig) << "\nreport " << report_path << std::endl;
  return TrainStatus::kDone;
}


}  // namespace twinpick::workflows
