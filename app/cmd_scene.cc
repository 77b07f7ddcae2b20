// `twinpick scene`: generate a scene and write its JSON plus RGB, depth and mask images of the
// pick and rack cameras, with intrinsics, extrinsics and ground-truth object poses.
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "app/commands.h"
#include "twin/atomic_file.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"
#include "twin/input_error.h"
#include "twin/object_catalog.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"

namespace twinpick::app {
namespace {

namespace fs = std::filesystem;

nlohmann::json CameraJson(const render::SensorFrame& f) {
  nlohmann::json j;
  j["camera"] = f.camera_name;
  j["width_px"] = f.intrinsics.width_px;
  j["height_px"] = f.intrinsics.height_px;
  j["fx_px"] = f.intrinsics.fx_px;
  j["fy_px"] = f.intrinsics.fy_px;
  j["cx_px"] = f.intrinsics.cx_px;
  j["cy_px"] = f.intrinsics.cy_px;
  // X_WC: camera (OpenCV frame: x right, y down, z forward) in world, row-major 4x4.
  const Eigen::Matrix4d X = f.X_WC.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j["X_WC"].push_back(X(r, c));
  for (const auto& o : f.objects) {
    j["objects"].push_back({{"index", o.index}, {"body", o.body_name}, {"mask_label", o.index + 1},
                            {"p_WO_m", {o.p_WO_m.x(), o.p_WO_m.y(), o.p_WO_m.z()}},
                            {"quat_WO_wxyz", {o.q_WO.w(), o.q_WO.x(), o.q_WO.y(), o.q_WO.z()}}});
  }
  j["depth_units"] = "depth_m.tiff: float32 metres along the optical axis; depth_mm.png: uint16 millimetres; 0 = no return";
  j["mask_units"] = "uint16: 0 = not a scene object, i + 1 = object i (body obj_<i>)";
  return j;
}

// Write an image through a temporary file in the same folder (atomic).
void WriteImage(const std::string& path, const cv::Mat& image) {
  twin::AtomicOutputPath out(path);
  if (!cv::imwrite(out.temp_path(), image)) throw std::runtime_error("cannot write image " + path);
  out.Commit();
}

}  // namespace

void RegisterSceneCommand(CLI::App& app, int& exit_code) {
  auto* cmd = app.add_subcommand("scene", "Generate a settled scene and its RGB / depth / mask images");
  cmd->footer(
      "Generate a scene (deterministic from --scenario and --seed), settle it with physics, and write\n"
      "DIR/scene.json plus, for cam_pick and cam_rack: <cam>_rgb.png, <cam>_depth_m.tiff (float metres),\n"
      "<cam>_depth_mm.png (uint16 mm), <cam>_mask.png (uint16 object labels) and <cam>_camera.json\n"
      "(intrinsics, extrinsics X_WC, ground-truth object poses).");
  struct Flags {
    int scenario = 1;
    std::uint64_t seed = 0;
    std::string out;
    twin::SceneOptions options;
  };
  auto flags = std::make_shared<Flags>();
  cmd->add_option("--scenario", flags->scenario, "1 centre, 2 far pick, 3 obstacles beside the rack")->capture_default_str();
  cmd->add_option("--seed", flags->seed, "scene seed")->capture_default_str();
  cmd->add_option("--out", flags->out, "output directory (created; files in it are replaced)")->required();
  cmd->add_option("--min-objects", flags->options.min_objects, "fewest objects, 1..5")->capture_default_str();
  cmd->add_option("--max-objects", flags->options.max_objects, "most objects, 1..5")->capture_default_str();
  cmd->add_option("--object-set", flags->options.object_set, "train or eval (held-out shapes)")->capture_default_str();
  cmd->callback([flags, &exit_code]() {
    if (flags->scenario < 1 || flags->scenario > 3)
      throw twin::InputError("--scenario", "scenario", "must be 1, 2 or 3, got " + std::to_string(flags->scenario));
    // Generate and settle.
    std::cerr << "twinpick scene: scenario " << flags->scenario << ", seed " << flags->seed << "\n";
    const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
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
        std::cerr << "twinpick scene: rendering " << cam << "\n";
        const render::SensorFrame f = render::CaptureSensorFrame(renderer, *data, cam);
        cv::Mat depth_mm;
        f.depth_m.convertTo(depth_mm, CV_16UC1, 1000.0);
        WriteImage((partial / (cam + "_rgb.png")).string(), f.rgb);
        WriteImage((partial / (cam + "_depth_m.tiff")).string(), f.depth_m);
        WriteImage((partial / (cam + "_depth_mm.png")).string(), depth_mm);
        WriteImage((partial / (cam + "_mask.png")).string(), f.mask);
        twin::WriteFileAtomic((partial / (cam + "_camera.json")).string(), CameraJson(f).dump(2));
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
