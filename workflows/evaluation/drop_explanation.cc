#include "workflows/evaluation/drop_explanation.h"

#include <algorithm>
#include <exception>

#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/grasp_simulation.h"
#include "twin/object_catalog.h"

namespace twinpick::workflows {

DropExplanation ExplainDrop(const twin::Scene& scene, const twinpick::JointTrajectory& plan,
                            const std::vector<twin::ExecutedSample>& samples,
                            const std::vector<twin::ContactEvent>& contacts) {
  DropExplanation out;
  const twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  out.motion = twin::AnalyseInHandMotion(*model, idx, scene.target_object, plan, samples);
  // The same grasp in the floating hand at the executor's grip force: what it should reject.
  if (out.motion.gripped && out.motion.lifted) {
    try {
      twin::GraspSimulationOptions options;
      options.grip_force_scale = 1.0;
      const twin::SceneObject& target = scene.objects.at(static_cast<size_t>(scene.target_object));
      twin::ObjectGraspSimulator simulator(target.descriptor, twin::LoadObjectMesh(target.descriptor), twin::MjcfDir(),
                                           options);
      const twin::GraspSimulationResult r = simulator.Simulate(out.motion.X_OT_grasp);
      out.predicted_rejection_N =
          r.status == twin::GraspSimStatus::kHeld ? *std::min_element(r.rejection_force_N.begin(), r.rejection_force_N.end()) : 0.0;
    } catch (const std::exception&) {
      out.predicted_rejection_N = -1.0;  // the object's mesh could not be simulated: left unexplained
    }
  }
  // Did the held object hit something (table, rack, obstacle, another object) before it moved?
  const std::string target_name = twin::names::kObjectBodyPrefix + std::to_string(scene.target_object);
  const double until_s = out.motion.onset_t_s >= 0.0 ? out.motion.onset_t_s + 0.05 : out.motion.release_t_s;
  for (const twin::ContactEvent& c : contacts) {
    if (!c.begin || c.t_s < out.motion.grasp_t_s || c.t_s > until_s || !out.motion.lifted) continue;
    const std::string other = c.body_a == target_name ? c.body_b : c.body_b == target_name ? c.body_a : "";
    if (other.empty() || other.rfind("gripper_", 0) == 0 || other.rfind("panda_", 0) == 0) continue;
    out.struck = other;
    out.struck_t_s = c.t_s;
    break;
  }
  // Who is at fault: a collision of the carried object, the grasp (weaker than the load it met)
  // or the twin's grip (held in the floating-hand simulation).
  if (!out.motion.gripped) out.cause = "no grasp in the plan";
  else if (!out.struck.empty())
    out.cause = "the carried object struck " + out.struck + " at t=" + std::to_string(out.struck_t_s).substr(0, 5) + " s";
  else if (!out.motion.lifted) out.cause = "closed on the object without lifting it";
  else if (out.motion.onset_t_s < 0.0) out.cause = "held until release: lost at placing";
  else if (out.predicted_rejection_N < 0.0) out.cause = "in-hand motion (no grasp simulation)";
  else if (out.predicted_rejection_N < out.motion.load_peak_N) out.cause = "grasp too weak for the load";
  else out.cause = "grasp should have held (floating-hand rejection above the load)";
  out.line = twin::Describe(out.motion, out.predicted_rejection_N) + "; " + out.cause;
  return out;
}

nlohmann::json ToJson(const DropExplanation& e) {
  const twin::InHandMotion& m = e.motion;
  return {{"mode", m.mode},
          {"cause", e.cause},
          {"struck", e.struck},
          {"struck_t_s", e.struck_t_s},
          {"lifted", m.lifted},
          {"grasp_com_offset_m", m.grasp_com_offset_m},
          {"max_slide_m", m.max_slide_m},
          {"max_turn_deg", m.max_turn_deg},
          {"onset_t_s", m.onset_t_s},
          {"onset_phase", m.onset_phase},
          {"onset_tcp_accel_m_s2", m.onset_tcp_accel_m_s2},
          {"load_peak_N", m.load_peak_N},
          {"predicted_rejection_N", e.predicted_rejection_N},
          {"line", e.line}};
}

DropExplanation DropExplanationFromJson(const nlohmann::json& j) {
  DropExplanation e;
  e.motion.analysed = true;
  e.motion.mode = j.at("mode").get<std::string>();
  e.cause = j.at("cause").get<std::string>();
  e.struck = j.value("struck", std::string());
  e.struck_t_s = j.value("struck_t_s", -1.0);
  e.motion.lifted = j.at("lifted").get<bool>();
  e.motion.grasp_com_offset_m = j.at("grasp_com_offset_m").get<double>();
  e.motion.max_slide_m = j.at("max_slide_m").get<double>();
  e.motion.max_turn_deg = j.at("max_turn_deg").get<double>();
  e.motion.onset_t_s = j.at("onset_t_s").get<double>();
  e.motion.onset_phase = j.at("onset_phase").get<std::string>();
  e.motion.onset_tcp_accel_m_s2 = j.at("onset_tcp_accel_m_s2").get<double>();
  e.motion.load_peak_N = j.at("load_peak_N").get<double>();
  e.predicted_rejection_N = j.at("predicted_rejection_N").get<double>();
  e.line = j.at("line").get<std::string>();
  return e;
}

}  // namespace twinpick::workflows
