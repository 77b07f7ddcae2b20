#include "workflows/validation/replay_pipeline.h"

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <iomanip>
#include <optional>

#include "workflows/validation/run_recorder.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "common/input_error.h"
#include "twin/judge.h"
#include "twin/object_catalog.h"
#include "twin/plan_validation.h"
#include "twin/run_dir.h"
#include "twin/atomic_file.h"
#include "twin/given_scene_settle.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::workflows {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Keyframe times of a pick-and-place plan: start, grasp (gripper closes), lift (mid-way to the
// release), place (gripper opens) and end.
std::vector<std::pair<double, std::string>> KeyframeTimes(const twinpick::JointTrajectory& plan) {
  std::vector<std::pair<double, std::string>> keys = {{plan.front().t_s, "0_start"}};
  double t_close = -1, t_open = -1;
  for (size_t i = 1; i < plan.size(); ++i) {
    if (t_close < 0 && plan[i].gripper >= 0.5 && plan[i - 1].gripper < 0.5) t_close = plan[i].t_s;
    if (t_close >= 0 && t_open < 0 && plan[i].gripper < 0.5 && plan[i - 1].gripper >= 0.5) t_open = plan[i].t_s;
  }
  if (t_close >= 0) keys.push_back({t_close + 1.0, "1_grasp"});
  if (t_close >= 0 && t_open >= 0) keys.push_back({0.5 * (t_close + t_open), "2_lift"});
  if (t_open >= 0) keys.push_back({t_open, "3_place"});
  keys.push_back({plan.back().t_s, "4_end"});
  return keys;
}

}  // namespace

void VideoOptions::Validate() const {
  if (width_px < 16 || width_px > 3840 || width_px % 2 != 0)
    throw twinpick::InputError("--video-size", "width", "must be an even number of pixels in [16, 3840]");
  if (height_px < 16 || height_px > 2160 || height_px % 2 != 0)
    throw twinpick::InputError("--video-size", "height", "must be an even number of pixels in [16, 2160]");
  if (!(fps >= 1.0 && fps <= 120.0)) throw twinpick::InputError("--fps", "fps", "must be in [1, 120] frames per second");
  if (layout != "single" && layout != "quad")
    throw twinpick::InputError("--video-layout", "layout", "must be single or quad, got '" + layout + "'");
  if (layout == "quad" && (width_px % 4 != 0 || height_px % 4 != 0))
    throw twinpick::InputError("--video-size", "width/height", "the quad layout needs a width and height divisible by 4");
  if (msaa_samples < 0 || msaa_samples > 16) throw twinpick::InputError("--msaa", "msaa", "must be in [0, 16] samples");
}

std::string DefaultRecordingsDir() {
  namespace fs = std::filesystem;
  // In the source tree: its recordings/; an installed copy: ./recordings (the share folder is read-only).
  if (fs::exists("mjcf/cell.xml") && fs::is_directory("recordings")) return "recordings";
  if (!twin::InstalledDataDir().empty() && std::getenv("TWINPICK_DATA_DIR") == nullptr) return "recordings";
  return twin::DataDir() + "/recordings";
}

twin::Scene ResolvePlanScene(const twin::TrajectoryLog& plan, const std::string& scene_flag) {
  if (!scene_flag.empty()) return twin::LoadSettledSceneJson(scene_flag, twin::MjcfDir());
  if (!plan.meta.scene_file.empty()) return twin::LoadSettledSceneJson(plan.meta.scene_file, twin::MjcfDir());
  const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  return twin::GenerateScene(plan.meta.scenario, plan.meta.seed, catalog, twin::MjcfDir());
}

ReplayOutcome ReplayAndRecord(const ReplayRequest& request, std::ostream& progress) {
  const auto t_total = Clock::now();
  request.video.Validate();
  const std::string source = request.plan_source.empty() ? std::string("plan") : request.plan_source;
  ReplayOutcome out;

  // The scene's model, and every check on the plan before anything is written.
  twin::ModelPtr model = twin::LoadSceneModel(request.scene, twin::MjcfDir());
  const mjModel& m = *model;
  const twin::CellIndex idx = twin::CellIndex::Resolve(m);
  const std::string hash = twin::ModelHash(m);
  if (!request.plan.meta.model_hash.empty() && request.plan.meta.model_hash != hash)
    throw twinpick::InputError(source, "meta.model_hash",
                           "the plan was made for model " + request.plan.meta.model_hash +
                               " but this scene compiles to " + hash +
                               " (a different scene, object set or cell version); re-plan for this scene");
  twin::ValidatePlan(request.plan.planned, twin::ArmJointLimits(m, idx), source);
  const int n_objects = static_cast<int>(request.scene.objects.size());
  if (request.plan.meta.target_object < 0 || request.plan.meta.target_object >= n_objects)
    throw twinpick::InputError(source, "meta.target_object",
                           "must be in [0, " + std::to_string(n_objects - 1) + "] for this scene");

  // The run directory, published only when everything is written.
  twin::RunDir run(request.recordings_dir, twin::NewRunId(request.label));
  progress << "twinpick: run " << run.run_id() << ": executing " << request.plan.planned.size() << " knots, "
           << std::fixed << std::setprecision(2) << request.plan.planned.back().t_s << " s of motion"
           << (request.video.enabled ? " with video" : "")
           << (request.executor.integrator == twin::Integrator::kMuJoCoImplicit ? ", MuJoCo's implicit integrator" : "")
           << (request.executor.flat_face_contacts ? "" : ", MuJoCo's box-mesh contacts with the table")
           << "\n";

  // Execute, rendering frames and keyframes on the way when a video is asked for.
  twin::DataPtr data = twin::MakeData(m);
  mj_forward(&m, data.get());
  std::optional<RunRecorder> recorder;
  if (request.video.enabled) {
    std::filesystem::create_directories(run.File("keyframes"));
    recorder.emplace(request.scene, request.plan.planned, request.video, run.File("video.mp4"), run.File("keyframes"));
  }
  auto keys = KeyframeTimes(request.plan.planned);
  size_t next_key = 0;
  double next_progress_t = 5.0;
  const twin::FrameCallback on_frame = [&](const mjData& d) {
    if (recorder) {
      recorder->AddFrame(d);
      while (next_key < keys.size() && d.time >= keys[next_key].first) recorder->SaveKeyframe(d, keys[next_key++].second);
    }
    if (d.time >= next_progress_t) {
      progress << "  t = " << std::setprecision(1) << d.time << " s\n";
      next_progress_t += 5.0;
    }
  };
  const double frame_period = request.video.enabled ? 1.0 / request.video.fps : 0.5;
  twin::ExecutionResult exec =
      twin::ExecuteTrajectory(m, *data, idx, request.plan.planned, request.executor, on_frame, frame_period);
  if (recorder) {
    while (next_key < keys.size()) recorder->SaveKeyframe(*data, keys[next_key++].second);
  }

  // Judge.
  const twin::Verdict verdict =
      twin::JudgeOutcome(m, *data, idx, JudgeTaskFor(request.scene, request.plan.meta.target_object), exec);

  // Assemble the log.
  const auto t_write = Clock::now();
  twin::TrajectoryLog& log = out.log;
  log.meta = request.plan.meta;
  log.meta.run_id = run.run_id();
  log.meta.created_utc = twin::UtcNowIso8601();
  log.meta.model_hash = hash;
  log.meta.seed = request.scene.seed;
  log.meta.scenario = request.scene.scenario;
  log.meta.timings_s["execute_physics_wall"] = exec.physics_wall_s;
  log.meta.timings_s["execute_sim_time"] = exec.sim_time_s;
  log.planned = request.plan.planned;
  log.executed = std::move(exec.samples);
  log.contacts = std::move(exec.contacts);
  log.verdict = verdict;
  if (recorder) {
    recorder->Finish(&verdict);
    log.meta.timings_s["video_render_wall"] = recorder->render_wall_s();
    log.meta.timings_s["video_encode_wall"] = recorder->encode_wall_s();
  }

  // Files: log, CSVs, the scene; then publish the directory.
  twin::WriteLogJson(log, run.File("log.json"));
  twin::WriteFileAtomic(run.File("executed.csv"), twin::ExecutedToCsv(log));
  twin::WriteFileAtomic(run.File("planned.csv"), twin::PlannedToCsv(log.planned));
  twin::SaveSceneJson(request.scene, run.File("scene.json"));
  run.Commit();
  out.run_dir = run.final_path();
  out.wall_s["physics"] = exec.physics_wall_s;
  out.wall_s["render"] = recorder ? recorder->render_wall_s() : 0.0;
  out.wall_s["encode"] = recorder ? recorder->encode_wall_s() : 0.0;
  out.wall_s["sim_time"] = exec.sim_time_s;
  out.wall_s["write"] = Since(t_write);
  out.wall_s["total"] = Since(t_total);
  if (recorder) {
    progress << "twinpick: video " << recorder->frames() << " frames, codec " << recorder->codec() << ", GL via "
             << recorder->gl_backend() << "\n";
  }
  return out;
}

twin::JudgeTask JudgeTaskFor(const twin::Scene& scene, int target_object) {
  twin::JudgeTask task;
  task.target_object = target_object;
  task.place_target_W_m = scene.place_target_W_m;
  task.upright_axis_O = scene.objects.at(static_cast<size_t>(target_object)).descriptor.upright_axis_O;
  return task;
}

void PrintVerdict(const ReplayOutcome& outcome, std::ostream& out) {
  const twin::Verdict& v = outcome.log.verdict;
  out << (v.success ? "VERDICT: SUCCESS" : "VERDICT: FAILED") << " - " << v.reason << "\n"
      << std::setprecision(3) << "  tilt " << v.tilt_deg << " deg, place error " << v.place_error_m * 1000
      << " mm, on rack: " << (v.on_rack ? "yes" : "no") << ", touching gripper: " << (v.touching_gripper ? "yes" : "no")
      << ", dropped: " << (v.dropped ? "yes" : "no") << "\n";
  for (size_t i = 0; i < v.findings.size() && i < 20; ++i) out << "  - " << v.findings[i] << "\n";
  if (v.findings.size() > 20) out << "  ... " << v.findings.size() - 20 << " more in the log\n";
  out << "  run directory: " << outcome.run_dir << "\n"
      << "  review it: twinpick report " << outcome.run_dir << "   (an HTML page with the checks and a 3D replay)\n";
}

}  // namespace twinpick::workflows
