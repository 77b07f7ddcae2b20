#pragma once
// The operator's pre-flight report: one self-contained HTML page that opens offline (no
// external resources): a verdict banner (the element id="verdict" with
// data-verdict="approved|rejected"), the table of checks, joint trajectories against their
// limits and clearance over time as inline SVG, the keyframes as base64 PNG data URIs, the
// physics video as a base64 MP4 data URI, with --trials the robustness section (id="robustness":
// P(success) with its interval, outcome classes, what the failures go with, outcome strips of the
// two most influential perturbations, the worst trial's video), the 3D replay (id="replay3d"; the
// page's one script: three.js and the viewer, bundled at build time) and planner statistics
// (docs/preflight.md).
#include <map>
#include <string>

#include "workflows/report/replay_scene.h"
#include "workflows/validation/validation_pipeline.h"

namespace twinpick::workflows {

struct PreflightInfo {
  std::string title = "twinpick pre-flight";
  std::string planner;                         // "" when the plan came from a file
  std::string planner_message;                 // the planner's own one-line result
  std::string world;                           // "ground truth (oracle)" or "sensors: ..." ("" = the plan's meta.world)
  std::map<std::string, double> planner_timings_s;
  std::string created_utc;
  // The scene the plan was validated in: when set, the page gets the 3D replay (id="replay3d").
  const twin::Scene* scene = nullptr;
};

// The 3D replay's content for a report: the physics run's samples (else the plan's knots),
// phases, gripper events, the closest clearances and every failed check with a time. m is the
// scene's model (twin::LoadSceneModel).
ReplayContent ReplayContentFor(const ValidationReport& report, const twin::Scene& scene, const mjModel& m);

// The page. report.video_mp4 / keyframes_png are embedded when present.
std::string RenderPreflightHtml(const ValidationReport& report, const PreflightInfo& info);

// The page for a scene the planner found no plan for: a rejected banner with the reason.
std::string RenderNoPlanHtml(const std::string& scene_label, const PreflightInfo& info, const std::string& reason);

// RFC 4648 base64 of bytes.
std::string Base64(const std::string& bytes);

}  // namespace twinpick::workflows
