// The twist-driven denoising QP's joint step bound: a step of a shorter reverse schedule may move
// the joints as far as the K-step schedule's steps it stands for (StepTwist's joint_step_scale).
#include "planner/pickplace/denoising_step.h"

#include <gtest/gtest.h>

#include "pickplace_fixture.h"
#include "planner/pickplace/place_targets.h"
#include "planner/pickplace/planning_world.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

// The largest joint motion of the pick configuration after one StepTwist of V with the scale.
double LargestPickJointStep(const PlanningWorld& world, const Vector6d& V, double scale) {
  diffik::PickPlaceSpec spec;
  spec.X_WO_pick = world.X_WO_pick;
  spec.X_WO_place = UprightPlacePose(world.X_WO_pick, world.upright_axis_O, world.place_target_W_m, 0.005);
  const diffik::DiffIkOptions options;
  DenoisingProblem p(*world.kin, nullptr, spec, world.q_ready_rad, world.q_ready_rad, options);
  const Vector7d q0 = p.q_rad()[0];
  EXPECT_EQ(p.StepTwist(V, scale), qp::QpStatus::kOptimal);
  return (p.q_rad()[0] - q0).cwiseAbs().maxCoeff();
}

TEST(DenoisingProblem, TheJointStepBoundScalesWithTheStepsAStepStandsFor) {
  const auto fixture = testing::MakeSceneFixture(1, 3);
  const PlanningWorld world = BuildPlanningWorld(testing::SceneRequest(*fixture));
  // A twist far larger than one step may follow: 40 cm sideways and a 0.8 rad turn.
  Vector6d V;
  V << 0.0, 0.0, 0.8, 0.0, 0.4, 0.0;
  const double max_step_rad = diffik::DiffIkOptions{}.max_joint_step_rad;
  const double one = LargestPickJointStep(world, V, 1.0);
  const double three = LargestPickJointStep(world, V, 3.0);
  EXPECT_LE(one, max_step_rad + 1e-9);
  EXPECT_NEAR(one, max_step_rad, 1e-6);  // the bound holds the step back
  EXPECT_LE(three, 3.0 * max_step_rad + 1e-9);
  EXPECT_GT(three, 2.0 * max_step_rad);
  // Scale 1 is the unscaled step.
  diffik::PickPlaceSpec spec;
  spec.X_WO_pick = world.X_WO_pick;
  spec.X_WO_place = UprightPlacePose(world.X_WO_pick, world.upright_axis_O, world.place_target_W_m, 0.005);
  DenoisingProblem a(*world.kin, nullptr, spec, world.q_ready_rad, world.q_ready_rad, diffik::DiffIkOptions{});
  DenoisingProblem b(*world.kin, nullptr, spec, world.q_ready_rad, world.q_ready_rad, diffik::DiffIkOptions{});
  a.StepTwist(V);
  b.StepTwist(V, 1.0);
  EXPECT_EQ(a.q_rad()[0], b.q_rad()[0]);
  EXPECT_THROW(a.StepTwist(V, 0.0), twinpick::InputError);
  EXPECT_THROW(a.StepTwist(V, -1.0), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::pickplace
