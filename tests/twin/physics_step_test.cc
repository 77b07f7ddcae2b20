// The twin's implicit-fast step against MuJoCo 2.2.2's implicit step: the same update where the
// bias-force derivative vanishes (at rest), the same pick-and-place outcome on a moving arm, the
// robot's tree as the only implicit block, and plain MuJoCo for other integrators.
#include <gtest/gtest.h>

#include "planner/scripted/scripted_pick_place.h"
#include "planner/scripted/tcp_ik.h"
#include "tests/twin/cell_fixture.h"
#include "tests/twin/scripted_runs.h"
#include "twin/executor.h"
#include "twin/judge.h"
#include "twin/object_catalog.h"
#include "twin/physics_step.h"
#include "twin/scene.h"

namespace twinpick::twin {
namespace {

// The cell with one cylinder on the table, the arm at the ready pose, servos aiming elsewhere.
struct PushedCell {
  ModelPtr m = testing::CellWith(testing::CylinderObjectXml(0, 0.03, 0.10, 0.4, "0.45 0.10 0.0"));
  DataPtr d = MakeData(*m);
  CellIndex idx = CellIndex::Resolve(*m);
  PushedCell() {
    const auto q = planner::ReadyConfiguration();
    for (int j = 0; j < 7; ++j) {
      d->qpos[idx.arm_qpos[j]] = q[j];
      d->ctrl[idx.arm_actuator[j]] = q[j] + 0.05;  // the servos push: their kv acts from the first step
    }
    d->ctrl[idx.gripper_actuator] = 1.0;
    mj_forward(m.get(), d.get());
  }
};

TEST(PhysicsStep, ImplicitBlockIsTheRobotTreeOnly) {
  PushedCell cell;
  PhysicsStepper stepper(*cell.m);
  // 7 arm joints + 8 gripper joints; the cylinder's free joint (6 dofs) is not in it.
  EXPECT_EQ(stepper.implicit_dofs().size(), 15u);
  EXPECT_EQ(cell.m->nv, 21);
  for (int dof : stepper.implicit_dofs()) EXPECT_NE(cell.m->dof_bodyid[dof], cell.idx.object_bodies[0]);
}

TEST(PhysicsStep, EqualsMuJoCoImplicitWhereTheBiasDerivativeVanishes) {
  // From rest the Coriolis / centrifugal derivative is zero: both updates must agree to rounding.
  PushedCell fast, reference;
  PhysicsStepper fast_stepper(*fast.m, Integrator::kImplicitFast);
  PhysicsStepper reference_stepper(*reference.m, Integrator::kMuJoCoImplicit);
  fast_stepper.Step(*fast.m, *fast.d);
  reference_stepper.Step(*reference.m, *reference.d);
  for (int i = 0; i < fast.m->nv; ++i) EXPECT_NEAR(fast.d->qvel[i], reference.d->qvel[i], 1e-9) << "dof " << i;
  for (int i = 0; i < fast.m->nq; ++i) EXPECT_NEAR(fast.d->qpos[i], reference.d->qpos[i], 1e-12) << "qpos " << i;
  for (int i = 0; i < fast.m->na; ++i) EXPECT_NEAR(fast.d->act[i], reference.d->act[i], 1e-12);
  EXPECT_DOUBLE_EQ(fast.d->time, reference.d->time);
  EXPECT_EQ(fast_stepper.fallback_steps(), 0);
  // The servo really moved the arm in that step (the comparison is not of two resting states).
  EXPECT_GT(std::abs(fast.d->qvel[fast.idx.arm_dof[0]]), 1e-3);
}

TEST(PhysicsStep, StaysStableWithTheStiffServosAndTracksMuJoCoImplicitWhileMoving) {
  // 1 s of the pushed servos (the explicit update would blow up in a few steps): within 1e-6 rad of
  // MuJoCo's implicit step (measured 2e-8 rad; a whole pick-and-place below: 18 um).
  PushedCell fast, reference;
  PhysicsStepper fast_stepper(*fast.m, Integrator::kImplicitFast);
  PhysicsStepper reference_stepper(*reference.m, Integrator::kMuJoCoImplicit);
  for (int s = 0; s < 500; ++s) {
    fast_stepper.Step(*fast.m, *fast.d);
    reference_stepper.Step(*reference.m, *reference.d);
  }
  EXPECT_EQ(fast.d->warning[mjWARN_BADQACC].number, 0);
  for (int j = 0; j < 7; ++j) {
    const int q = fast.idx.arm_qpos[j];
    EXPECT_NEAR(fast.d->qpos[q], reference.d->qpos[q], 1e-6) << "joint " << j + 1;
    EXPECT_NEAR(fast.d->qpos[q], fast.d->ctrl[fast.idx.arm_actuator[j]], 0.01) << "joint " << j + 1 << " reached its target";
  }
}

TEST(PhysicsStep, ScriptedPickAndPlaceEndsTheSameWithBothUpdates) {
  // A whole grasp, lift, transfer and place in a 3-object scene: the same verdict, the object
  // within half a millimetre of where MuJoCo's own implicit step leaves it.
  ExecutorOptions fast, reference;
  reference.integrator = Integrator::kMuJoCoImplicit;
  const testing::TwoScriptedRuns r = testing::RunScriptedPickPlaceTwice(fast, reference);
  ASSERT_TRUE(r.planned);
  EXPECT_TRUE(r.success[0]);
  EXPECT_EQ(r.success[0], r.success[1]);
  EXPECT_LT((r.p_final_m[0] - r.p_final_m[1]).norm(), 5e-4) << r.p_final_m[0].transpose() << " vs " << r.p_final_m[1].transpose();
}

TEST(PhysicsStep, OtherIntegratorsArePlainMuJoCo) {
  PushedCell a, b;
  a.m->opt.integrator = b.m->opt.integrator = mjINT_EULER;
  PhysicsStepper stepper(*a.m);
  EXPECT_TRUE(stepper.implicit_dofs().empty());
  for (int s = 0; s < 3; ++s) {
    stepper.Step(*a.m, *a.d);
    mj_step(b.m.get(), b.d.get());
  }
  for (int i = 0; i < a.m->nv; ++i) EXPECT_EQ(a.d->qvel[i], b.d->qvel[i]) << "dof " << i;
}

}  // namespace
}  // namespace twinpick::twin
