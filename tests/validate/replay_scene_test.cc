// The 3D replay's data (issue 16): the plan's phases, the logged state posed again, and the
// viewer's JSON (bodies, joints, frames, markers) for the oracle's plan of scene A.
#include <set>

#include <gtest/gtest.h>

#include "tests/validate/validate_fixture.h"
#include "twin/executor.h"
#include "twin/logged_state.h"
#include "twin/plan_phases.h"
#include "workflows/report/replay_scene.h"
#include "workflows/validation/preflight_report.h"

namespace twinpick::testing {
namespace {

// The plan executed once in the twin (its samples stand for a recorded run).
const std::vector<twin::ExecutedSample>& ExecutedA() {
  static const std::vector<twin::ExecutedSample> samples = [] {
    ValidateWorld& w = ValidateWorld::Get();
    twin::DataPtr d = twin::MakeData(*w.model);
    mj_forward(w.model.get(), d.get());
    return twin::ExecuteTrajectory(*w.model, *d, w.idx, w.plan_a.planned, twin::ExecutorOptions{}).samples;
  }();
  return samples;
}

TEST(PlanPhases, APickAndPlaceGoesThroughTheSixPhasesInOrder) {
  ValidateWorld& w = ValidateWorld::Get();
  const auto phases = twin::PlanPhases(*w.model, w.idx, w.plan_a.planned);
  std::vector<std::string> names;
  for (const auto& p : phases) names.push_back(p.name);
  EXPECT_EQ(names, (std::vector<std::string>{"approach", "grasp", "lift", "transfer", "place", "retreat"}));
  // Consecutive, covering the plan; the close starts the grasp.
  EXPECT_DOUBLE_EQ(phases.front().t0_s, w.plan_a.planned.front().t_s);
  EXPECT_DOUBLE_EQ(phases.back().t1_s, w.plan_a.planned.back().t_s);
  for (size_t i = 1; i < phases.size(); ++i) EXPECT_DOUBLE_EQ(phases[i].t0_s, phases[i - 1].t1_s);
  double t_close = -1;
  for (size_t i = 1; i < w.plan_a.planned.size() && t_close < 0; ++i)
    if (w.plan_a.planned[i].gripper >= 0.5 && w.plan_a.planned[i - 1].gripper < 0.5) t_close = w.plan_a.planned[i].t_s;
  EXPECT_DOUBLE_EQ(phases[1].t0_s, t_close);
  EXPECT_EQ(twin::PhaseAt(phases, 0.0), "approach");
  EXPECT_EQ(twin::PhaseAt(phases, phases[3].t0_s + 1e-6), "transfer");
  // A motion without a grasp is one phase.
  twinpick::JointTrajectory no_grasp = w.plan_a.planned;
  for (auto& k : no_grasp) k.gripper = 0.0;
  const auto one = twin::PlanPhases(*w.model, w.idx, no_grasp);
  ASSERT_EQ(one.size(), 1u);
  EXPECT_EQ(one[0].name, "motion");
}

TEST(LoggedState, PosesTheArmTheFingersAndTheObjectsAsLogged) {
  ValidateWorld& w = ValidateWorld::Get();
  const twin::LoggedStatePoser poser(*w.model, w.idx);
  twin::DataPtr d = twin::MakeData(*w.model);
  // Every sample: the TCP and every object where the physics run had them; the opening within 1 mm.
  double worst_tcp_m = 0, worst_obj_m = 0, worst_opening_m = 0;
  for (const auto& s : ExecutedA()) {
    poser.Apply(s, *d);
    for (int k = 0; k < 3; ++k) worst_tcp_m = std::max(worst_tcp_m, std::abs(d->site_xpos[3 * w.idx.tcp_site + k] - s.X_WT.p_m[k]));
    for (size_t i = 0; i < s.X_WO.size(); ++i)
      for (int k = 0; k < 3; ++k)
        worst_obj_m = std::max(worst_obj_m, std::abs(d->xpos[3 * w.idx.object_bodies[i] + k] - s.X_WO[i].p_m[k]));
    worst_opening_m = std::max(worst_opening_m, std::abs(twin::GripperOpeningM(*w.model, *d, w.idx) - s.gripper_opening_m));
  }
  EXPECT_LT(worst_tcp_m, 1e-6);
  EXPECT_LT(worst_obj_m, 1e-6);
  EXPECT_LT(worst_opening_m, 1e-9) << "the logged finger joints give the logged opening exactly";
  // A log without finger joints (before issue 16): the pinch with the logged opening, within 1 mm.
  worst_opening_m = 0;
  for (auto s : ExecutedA()) {
    ASSERT_TRUE(s.has_finger_q);
    s.has_finger_q = false;
    poser.Apply(s, *d);
    if (s.gripper_opening_m > 0.002)  // a closed grasp on an object stops the pads: the pose is the pinch's
      worst_opening_m = std::max(worst_opening_m, std::abs(twin::GripperOpeningM(*w.model, *d, w.idx) - s.gripper_opening_m));
  }
  EXPECT_LT(worst_opening_m, 0.001);
}

TEST(ReplayScene, HoldsTheBodyTreeFramesAtMost30HzAndTheMarkers) {
  ValidateWorld& w = ValidateWorld::Get();
  workflows::ReplayContent content;
  content.samples = ExecutedA();
  content.phases = twin::PlanPhases(*w.model, w.idx, w.plan_a.planned);
  content.markers.push_back({1.0, "close", "gripper closes"});
  content.closest = {"panda_link7", "table", 2.0, "closest"};
  const nlohmann::json j = workflows::BuildReplayScene(*w.model, content);
  EXPECT_EQ(j["schema"], "twinpick.replay");
  EXPECT_EQ(j["bodies"].size(), static_cast<size_t>(w.model->nbody - 1));
  // Channels: 7 arm + 8 finger hinges + 7 per object.
  EXPECT_EQ(j["channels"].get<int>(), 7 + 8 + 7 * static_cast<int>(w.scene_a.objects.size()));
  const size_t frames = j["times"].get<std::string>().size() * 3 / 4 / 4;  // base64 -> bytes -> float32
  const double duration = content.samples.back().t_s - content.samples.front().t_s;
  EXPECT_LE(frames, static_cast<size_t>(duration * 30.0) + 2);
  EXPECT_GE(frames, static_cast<size_t>(duration * 30.0 * 0.9));
  // The robot drawn by its visual meshes, its collision geoms kept (hidden) for the toggle.
  std::set<std::string> roles;
  for (const auto& p : j["parts"]) roles.insert(p["role"].get<std::string>());
  EXPECT_EQ(roles, (std::set<std::string>{"cell", "object", "robot", "robot_collision"}));
  EXPECT_EQ(j["markers"].size(), 1u);
  EXPECT_EQ(j["phases"].size(), 6u);
  EXPECT_EQ(j["closest"]["body_a"], "panda_link7");
}

TEST(ReplayScene, NamesFromTheSweepResolveToBodies) {
  ValidateWorld& w = ValidateWorld::Get();
  EXPECT_EQ(workflows::BodyOfSweepName(*w.model, "table_top"), "table_top");  // a world geom
  EXPECT_EQ(workflows::BodyOfSweepName(*w.model, "panda_link5:panda_link5_col"), "panda_link5");
  EXPECT_EQ(workflows::BodyOfSweepName(*w.model, "gripper"), "gripper_base");
  EXPECT_EQ(workflows::BodyOfSweepName(*w.model, "obj_0_geom"), "obj_0");
  EXPECT_EQ(workflows::BodyOfSweepName(*w.model, "nonsense"), "");
}

}  // namespace
}  // namespace twinpick::testing
