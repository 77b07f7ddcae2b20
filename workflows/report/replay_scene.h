#pragma once
// The data of the 3D replay (schema "twinpick.replay" v1, docs/preflight.md "3D replay"): the
// cell's, the objects' and the robot's geometry per body, the body tree with its joints, one
// frame of joint values per logged sample (<= 30 Hz), the phases and the timeline markers.
// workflows/report/viewer/src/replay_viewer.js draws it.
#include <string>
#include <vector>

#include <mujoco/mujoco.h>
#include <nlohmann/json.hpp>

#include "twin/plan_phases.h"
#include "twin/scene.h"
#include "twin/trajectory_log.h"

namespace twinpick::workflows {

struct ReplayMarker {
  double t_s = 0.0;
  std::string kind;   // "close", "open", "clearance", "violation"
  std::string label;  // one line for the operator
};

// The closest approach to highlight: two MJCF body (or world geom) names ("" = none) and a line.
struct ReplayHighlight {
  std::string body_a, body_b;
  double t_s = -1.0;
  std::string label;
};

struct ReplayContent {
  std::vector<twin::ExecutedSample> samples;  // what happened (the physics run), or the plan posed as samples
  std::vector<twin::PlanPhase> phases;
  std::vector<ReplayMarker> markers;
  ReplayHighlight closest;
  double max_rate_hz = 30.0;                  // frames kept per second (samples are thinned to it)
};

// The plan's knots as samples (no physics: objects at their scene poses, the gripper open or closed
// as commanded), for a plan that was rejected before it ran.
std::vector<twin::ExecutedSample> PlanAsSamples(const twinpick::JointTrajectory& plan, const twin::Scene& scene);

// The viewer's JSON; m is the scene's model (twin::LoadSceneModel), whose geometry it reads.
nlohmann::json BuildReplayScene(const mjModel& m, const ReplayContent& content);

// The body a name from the collision sweep refers to: an MJCF geom name ("obj_2_geom" -> obj_2;
// a geom of the world body such as "table_top" stays itself), a proxy "panda_link5:panda_link5_col"
// or "gripper" (-> gripper_base); "" when unknown. The viewer highlights bodies and geoms by name.
std::string BodyOfSweepName(const mjModel& m, const std::string& name);

}  // namespace twinpick::workflows
