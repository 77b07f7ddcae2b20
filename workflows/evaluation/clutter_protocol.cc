#include "workflows/evaluation/clutter_protocol.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <sstream>

#include "workflows/evaluation/preplace_eval.h"
#include "workflows/validation/replay_pipeline.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/executor.h"
#include "twin/scene_random.h"
#include "twin/judge.h"
#include "twin/scene_settle.h"

namespace twinpick::workflows {
namespace {

using Clock = std::chrono::steady_clock;

// An object stays in the scene while its origin is on the table near the pick square: within
// this margin of the square's edge and no lower than this under the table top.
constexpr double kKeepMargin_m = 0.10;
constexpr double kKeepBelowTable_m = 0.05;

twin::PoseWxyz ToPose(const Eigen::Vector3d& p, const Eigen::Quaterniond& R) {
  twin::PoseWxyz out;
  out.p_m = {p.x(), p.y(), p.z()};
  out.quat_wxyz = {R.w(), R.x(), R.y(), R.z()};
  return out;
}

// What one execution left behind: the verdict and every object's final pose.
struct Executed {
  twin::Verdict verdict;
  std::vector<twin::PoseWxyz> X_WO;
  std::string run_dir;
  std::vector<std::pair<std::string, double>> stage_s;  // execution-side stages (pre-place refinement)
  std::string note;
  bool explained = false;                                // drop / tip explained (not after a pre-place refinement)
  DropExplanation explanation;
};

// Drops and tips get their explanation from the executed samples.
void ExplainIfDropped(const twin::Scene& scene, const twinpick::JointTrajectory& plan,
                      const std::vector<twin::ExecutedSample>& samples,
                      const std::vector<twin::ContactEvent>& contacts, Executed* out) {
  const std::string outcome = VerdictClass(out->verdict);
  if (outcome != "drop" && outcome != "tipped") return;
  out->explanation = ExplainDrop(scene, plan, samples, contacts);
  out->explained = true;
}

// Execute the plan in the twin with physics (recorded, pre-place refined or plain) and judge it.
Executed ExecuteAndJudge(const twin::Scene& scene, const ScenePlan& plan, const ClutterOptions& options,
                         const std::string& label) {
  Executed out;
  if (options.preplace_refine) {
    const PreplaceExecution r = ExecuteWithPreplaceRefinement(scene, plan, options.perception.planner, options.perception.sensors);
    out.verdict = r.verdict;
    out.X_WO = r.final_X_WO;
    for (const auto& [k, v] : r.timings_s) out.stage_s.emplace_back(k, v);
    out.note = r.note;
    return out;
  }
  if (!options.record_dir.empty()) {
    ReplayRequest request;
    request.scene = scene;
    request.plan = plan.plan;
    request.recordings_dir = options.record_dir;
    request.label = label;
    request.video.enabled = options.record_video;
    std::ostringstream quiet;
    const ReplayOutcome r = ReplayAndRecord(request, quiet);
    out.verdict = r.log.verdict;
    out.X_WO = r.log.executed.back().X_WO;
    out.run_dir = r.run_dir;
    ExplainIfDropped(scene, plan.plan.planned, r.log.executed, r.log.contacts, &out);
    return out;
  }
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  twin::DataPtr data = twin::MakeData(*model);
  mj_forward(model.get(), data.get());
  const twin::ExecutionResult exec =
      twin::ExecuteTrajectory(*model, *data, idx, plan.plan.planned, twin::ExecutorOptions{});
  out.verdict = twin::JudgeOutcome(*model, *data, idx, JudgeTaskFor(scene, scene.target_object), exec);
  out.X_WO = exec.samples.back().X_WO;
  ExplainIfDropped(scene, plan.plan.planned, exec.samples, exec.contacts, &out);
  return out;
}

// True when an object at this pose is still on the table near the pick square.
bool StillOnTable(const twin::Scene& scene, const twin::PoseWxyz& X_WO) {
  const double half = 0.5 * scene.pick_area_side_m + kKeepMargin_m;
  return std::abs(X_WO.p_m[0] - scene.pick_area_centre_W_m.x()) <= half &&
         std::abs(X_WO.p_m[1] - scene.pick_area_centre_W_m.y()) <= half && X_WO.p_m[2] > -kKeepBelowTable_m;
}

// The planner's figures of one plan: stage times, trajectory solves, trajectory IK time.
void FillPlanFigures(const ScenePlan& plan, TrialRecord* t) {
  for (const auto& [k, v] : plan.plan.meta.timings_s) t->stage_s.emplace_back(k, v);
  t->pick_trajectory_solves = plan.pick_trajectory_solves;
  t->place_trajectory_solves = plan.place_trajectory_solves;
  t->trajectory_ik_s = plan.trajectory_ik_s;
  t->grs_bin_used = plan.grs_bin_used;
  t->networks = plan.networks;
}

}  // namespace

std::uint64_t TrialSeed(std::uint64_t scene_seed, int trial, int purpose) {
  // SplitMix64 of the three, mixed in turn.
  using twin::SplitMix64;
  return SplitMix64(SplitMix64(SplitMix64(scene_seed) ^ static_cast<std::uint64_t>(trial)) ^
                    static_cast<std::uint64_t>(purpose));
}

const std::vector<std::string>& FailureClasses() {
  static const std::vector<std::string> classes = {"no candidate", "invalid grasp", "IK",          "trajectory",
                                                   "PRM",          "drop",          "tipped",      "not on rack",
                                                   "off target",   "not released",  "robot contact", "validation", "other"};
  return classes;
}

std::string PlanFailureClass(const std::string& planner_failure) {
  if (planner_failure == "no grasp") return "no candidate";
  const auto& c = FailureClasses();
  return std::find(c.begin(), c.end(), planner_failure) != c.end() ? planner_failure : std::string("other");
}

std::string VerdictClass(const twin::Verdict& v) {
  if (v.success) return "success";
  if (v.dropped) return "drop";
  if (v.tilt_deg > 15.0) return "tipped";
  if (!v.on_rack) return "not on rack";
  if (v.place_error_m > 0.05) return "off target";
  if (v.touching_gripper) return "not released";
  if (v.arm_contacts > 0) return "robot contact";
  return "other";
}

twin::Scene SceneWithObjectsLeft(const twin::Scene& generated, const std::vector<ObjectLeft>& left,
                                 double resettle_s, std::vector<int>* original_index) {
  twin::Scene scene = generated;
  scene.objects.clear();
  std::vector<int> index;
  for (const ObjectLeft& o : left) {
    twin::SceneObject so = generated.objects.at(static_cast<size_t>(o.original_index));
    so.p_WO_m = Eigen::Vector3d(o.X_WO.p_m[0], o.X_WO.p_m[1], o.X_WO.p_m[2]);
    so.R_WO = Eigen::Quaterniond(o.X_WO.quat_wxyz[0], o.X_WO.quat_wxyz[1], o.X_WO.quat_wxyz[2], o.X_WO.quat_wxyz[3])
                  .normalized();
    scene.objects.push_back(so);
    index.push_back(o.original_index);
  }
  if (original_index != nullptr) *original_index = index;
  scene.target_object = 0;
  if (scene.objects.empty()) return scene;
  // Re-settle from the poses the execution left; the target is the highest centre of mass.
  twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::SettleResult rest = twin::SettleObjects(*model, resettle_s);
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    scene.objects[i].p_WO_m = rest.p_WO_m[i];
    scene.objects[i].R_WO = rest.R_WO[i];
    if (rest.p_WCom_m[i].z() > rest.p_WCom_m[static_cast<size_t>(scene.target_object)].z())
      scene.target_object = static_cast<int>(i);
  }
  return scene;
}

std::vector<TrialRecord> RunClutterScene(const twin::Scene& generated, int scene_index, const TrialPlanner& plan,
                                         const ClutterOptions& options, const std::vector<TrialRecord>& earlier,
                                         const TrialCallback& on_trial) {
  std::vector<TrialRecord> trials = earlier;
  if (!trials.empty() && trials.back().scene_done) return trials;

  // The state to start from: the generated scene, or what the last checkpointed trial left.
  twin::Scene scene = generated;
  std::vector<int> original(generated.objects.size());
  for (size_t i = 0; i < original.size(); ++i) original[i] = static_cast<int>(i);
  int consecutive_failures = 0;
  if (!trials.empty()) {
    scene = SceneWithObjectsLeft(generated, trials.back().left_after, options.resettle_s, &original);
    consecutive_failures = trials.back().consecutive_failures;
  }

  while (!scene.objects.empty() && consecutive_failures < options.max_consecutive_failures) {
    TrialRecord t;
    t.scene_index = scene_index;
    t.scene_seed = generated.seed;
    t.trial = static_cast<int>(trials.size());
    t.scene_objects = static_cast<int>(generated.objects.size());
    t.objects_left = static_cast<int>(scene.objects.size());
    t.target_original_index = original.at(static_cast<size_t>(scene.target_object));
    t.target = scene.objects[static_cast<size_t>(scene.target_object)].descriptor.name;

    // Plan, then execute and judge in the twin.
    const auto t0 = Clock::now();
    const ScenePlan p = plan(scene, t.trial);
    t.plan_s = std::chrono::duration<double>(Clock::now() - t0).count();
    // One-time costs of the process (networks load, renderer setup) are not the trial's.
    for (const char* once : {"networks_load", "renderer_setup"}) {
      const auto it = p.plan.meta.timings_s.find(once);
      if (it != p.plan.meta.timings_s.end()) t.plan_s -= it->second;
    }
    FillPlanFigures(p, &t);
    std::vector<twin::PoseWxyz> X_WO;
    if (!p.ok) {
      t.outcome = PlanFailureClass(p.failure);
      t.message = p.message;
    } else {
      t.motion_s = p.plan.planned.back().t_s;
      t.plan_message = p.message;
      const std::string label = "eval_scene" + std::to_string(scene_index) + "_trial" + std::to_string(t.trial);
      const Executed e = ExecuteAndJudge(scene, p, options, label);
      t.outcome = VerdictClass(e.verdict);
      t.message = e.verdict.reason + (e.note.empty() ? "" : "; " + e.note);
      if (e.verdict.tracking.measured) t.tracking_max_rad = e.verdict.tracking.max_rad;
      t.explained = e.explained;
      t.explanation = e.explanation;
      if (e.explained) t.message += "; " + e.explanation.line;
      t.run_dir = e.run_dir;
      t.stage_s.insert(t.stage_s.end(), e.stage_s.begin(), e.stage_s.end());
      X_WO = e.X_WO;
    }

    // Remove the placed object and whatever left the table; the rest stays where it is.
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      const twin::PoseWxyz pose = X_WO.empty() ? ToPose(scene.objects[i].p_WO_m, scene.objects[i].R_WO) : X_WO[i];
      const bool placed = static_cast<int>(i) == scene.target_object && t.outcome == "success";
      if (!placed && StillOnTable(scene, pose)) t.left_after.push_back({original[i], pose});
    }
    consecutive_failures = t.outcome == "success" ? 0 : consecutive_failures + 1;
    t.consecutive_failures = consecutive_failures;
    t.scene_done = t.left_after.empty() || consecutive_failures >= options.max_consecutive_failures;
    trials.push_back(t);
    if (on_trial) on_trial(t);
    if (t.scene_done) break;
    scene = SceneWithObjectsLeft(generated, t.left_after, options.resettle_s, &original);
  }
  return trials;
}

}  // namespace twinpick::workflows
