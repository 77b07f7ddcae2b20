// `twinpick scene`: generate a scene and write its JSON plus RGB, depth and mask images of the
// pick and rack cameras, with intrinsics, extrinsics and ground-truth object poses.
#include <filesystem>
#include <iostream>

#include "app/commands.h"
#include "twin/atomic_file.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"
#include "twin/object_catalog.h"
#include "twin/pose_estimate.h"
#include "twin/render/depth_noise.h"
#include "twin/render/frame_io.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"

namespace twinpick::app {
namespace {
namespace fs = std::filesystem;
}  // namespace

void RegisterSceneCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("scene", "Generate a settled scene and its RGB / depth / mask images");
  cmd->footer(
      "Generate a scene (deterministic from --scenario and --seed), settle it with physics, and write\n"
      "DIR/scene.json plus, for cam_pick and cam_rack: <cam>_rgb.png, <cam>_depth_m.tiff (float metres),\n"
      "<cam>_depth_mm.png (uint16 mm), <cam>_mask.png (uint16 object labels) and <cam>_camera.json\n"
      "(intrinsics, extrinsics X_WC, ground-truth object poses for reference), and target.json (the target's\n"
      "mask label and a pose estimate) so that `twinpick plan --frames DIR` can plan from the folder alone\n"
      "(docs/frames_format.md).");
  struct Flags {
    int scenario = 1;
    std::uint64_t seed = 0;
    std::string out;
    twin::SceneOptions options;
    std::string depth_noise = "none", pose_error = "none";
    std::string objects;  // catalog JSON or mesh folder ("" = the shipped catalog)
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("--scenario", flags->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "scene seed")->capture_default_str();
  cmd->add_option("--out", flags->out, "output directory (created; files in it are replaced)")->required();
  cmd->add_option("--min-objects", flags->options.min_objects, "fewest objects, 1..5")->capture_default_str();
  cmd->add_option("--max-objects", flags->options.max_objects, "most objects, 1..5")->capture_default_str();
  cmd->add_option("--object-set", flags->options.object_set, "train or eval (held-out shapes)")->capture_default_str();
  cmd->add_option("--objects", flags->objects,
                  "object catalog JSON or a folder of meshes with <stem>.json descriptors (default: the shipped catalog), "
                  "e.g. assets/objects/wide/catalog.json");
  cmd->add_option("--depth-noise", flags->depth_noise, "noise model of the depth images: none, kinect or d435")
      ->capture_default_str();
  cmd->add_option("--pose-error", flags->pose_error, "error of target.json's pose estimate: none, default or MM,DEG,DEG")
      ->capture_default_str();
  cmd->callback([flags, &exit_code]() {
    if (flags->scenario < 1 || flags->scenario > 3)
      throw twinpick::InputError("--scenario", "scenario", "must be 1, 2 or 3, got " + std::to_string(flags->scenario));
    const render::DepthNoiseModel noise = render::DepthNoiseByName(flags->depth_noise);
    const twin::PoseErrorModel pose_error = twin::ParsePoseErrorModel(flags->pose_error);
    // Generate and settle.
    std::cerr << "twinpick scene: scenario " << flags->scenario << ", seed " << flags->seed << "\n";
    const auto catalog = twin::LoadObjectsArgument(flags->objects);
    const twin::Scene scene = twin::GenerateScene(flags->scenario, flags->seed, catalog, twin::MjcfDir(), flags->options);
    twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
    twin::DataPtr data = twin::MakeData(*model);
    twin::SetReadyPose(*model, *data, twin::CellIndex::Resolve(*model));  // arm out of the cameras' way

    // Everything goes into a partial folder first, then moves into --out.
    const fs::path out_dir(flags->out);
    const fs::path partial = out_dir.parent_path() / ("." + out_dir.filename().string() + ".partial");
    fs::remove_all(partial);
    fs::create_directories(partial);
    try {
      twin::SaveSceneJson(scene, (partial / "scene.json").string());
      render::OffscreenRenderer renderer(*model, 640, 480);
      for (const std::string cam : {"cam_pick", "cam_rack"}) {
        std::cerr << "twinpick scene: rendering " << cam << (noise.IsNone() ? "" : ", depth noise " + noise.name) << "\n";
        render::SensorFrame f = render::CaptureSensorFrame(renderer, *data, cam);
        render::ApplyDepthNoise(noise, flags->seed, f.intrinsics.fx_px, &f.depth_m, &f.mask);
        render::WriteSensorFrameFiles(f, partial.string());
        if (cam == "cam_pick") {
          // The target for `twinpick plan --frames`: its mask label and the pose estimate.
          for (const render::ObjectPose& o : f.objects) {
            if (o.index != scene.target_object) continue;
            render::TargetSpec target;
            target.camera = cam;
            target.mask_label = static_cast<std::uint16_t>(o.index + 1);
            target.X_WO = twin::EstimatePose(o.X_WO(), pose_error, flags->seed);
            target.upright_axis_O = scene.objects[static_cast<size_t>(o.index)].descriptor.upright_axis_O;
            render::WriteTargetSpec(target, partial.string());
          }
        }
      }
      fs::create_directories(out_dir);
      for (const auto& e : fs::directory_iterator(partial)) fs::rename(e.path(), out_dir / e.path().filename());
      fs::remove_all(partial);
    } catch (...) {
      fs::remove_all(partial);
      throw;
    }
    std::cout << "twinpick scene: " << scene.objects.size() << " object(s), target obj_" << scene.target_object
              << "; wrote " << out_dir.string() << "\n";
    exit_code = kExitOk;
  });
}

}  // namespace twinpick::app
