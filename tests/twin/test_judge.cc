// The judge: an object set upright on the rack passes; tipped, dropped, off target or left on
// the table fails, each with its own reason.
#include <gtest/gtest.h>

#include "planner/scripted/scripted_pick_place.h"
#include "tests/twin/cell_fixture.h"
#include "twin/executor.h"
#include "common/input_error.h"
#include "twin/judge.h"

namespace twinpick::twin {
namespace {

// The cell with the object(s) of scene_xml, the arm held at ready, the outcome judged.
Verdict JudgeStillXml(const std::string& scene_xml, double gripper = 0.0) {
  auto m = testing::CellWith(scene_xml);
  auto d = MakeData(*m);
  const CellIndex idx = CellIndex::Resolve(*m);
  mj_forward(m.get(), d.get());
  TrajectoryPoint p;
  p.q_rad = planner::ReadyConfiguration();
  p.gripper = gripper;
  JointTrajectory hold = {p, p};
  hold[1].t_s = 0.5;
  ExecutorOptions options;
  options.hold_after_s = 1.0;
  const ExecutionResult run = ExecuteTrajectory(*m, *d, idx, hold, options);
  JudgeTask task;
  task.target_object = 0;
  const int site = idx.rack_place_site;
  task.place_target_W_m = Eigen::Vector3d(d->site_xpos[3 * site], d->site_xpos[3 * site + 1], d->site_xpos[3 * site + 2]);
  return JudgeOutcome(*m, *d, idx, task, run);
}

// Put a 6 cm x 10 cm cylinder where pos/quat say, hold the arm at ready, judge the outcome.
Verdict JudgeStill(const std::string& pos, const std::string& quat, double gripper = 0.0) {
  return JudgeStillXml(testing::CylinderObjectXml(0, 0.03, 0.10, 0.4, pos, quat), gripper);
}

TEST(Judge, UprightOnRackPasses) {
  const Verdict v = JudgeStill("0.40 -0.40 0.0605", "1 0 0 0");
  EXPECT_TRUE(v.success) << v.reason;
  EXPECT_TRUE(v.on_rack);
  EXPECT_LT(v.tilt_deg, 1.0);
  EXPECT_LT(v.place_error_m, 0.002);
  EXPECT_EQ(v.arm_contacts, 0);
}

TEST(Judge, TippedFails) {
  // Lying on its side on the rack (rotated 90 deg about x), resting on its curved face.
  const Verdict v = JudgeStill("0.40 -0.35 0.0905", "0.7071068 0.7071068 0 0");
  EXPECT_FALSE(v.success);
  EXPECT_GT(v.tilt_deg, 80.0);
  EXPECT_NE(v.reason.find("tipped"), std::string::npos) << v.reason;
}

TEST(Judge, SixCentimetresOffFails) {
  // Upright on the rack but 6 cm from the target point.
  const Verdict v = JudgeStill("0.46 -0.40 0.0605", "1 0 0 0");
  EXPECT_FALSE(v.success);
  EXPECT_NEAR(v.place_error_m, 0.06, 0.005);
  EXPECT_NE(v.reason.find("off target"), std::string::npos) << v.reason;
}

TEST(Judge, MeasuresThePlaceAtTheCentreOfMassNotTheFrameOrigin) {
  // A body whose origin lies 6 cm beside its cylinder (as a scanned mesh's may): the cylinder
  // stands on the target, the origin 6 cm off it. The object is placed.
  const std::string xml =
      "<worldbody><body name=\"obj_0\" pos=\"0.34 -0.40 0.0605\"><freejoint/>"
      "<geom name=\"obj_0_geom\" type=\"cylinder\" size=\"0.03 0.05\" pos=\"0.06 0 0.05\" mass=\"0.4\" "
      "condim=\"4\" friction=\"0.8 0.005 0.0001\"/></body></worldbody>";
  const Verdict v = JudgeStillXml(xml);
  EXPECT_TRUE(v.success) << v.reason;
  EXPECT_LT(v.place_error_m, 0.002);
}

TEST(Judge, DroppedOnTheFloorFails) {
  const Verdict v = JudgeStill("1.3 0.0 -0.7495", "1 0 0 0");
  EXPECT_FALSE(v.success);
  EXPECT_TRUE(v.dropped);
  EXPECT_FALSE(v.on_rack);
}

TEST(Judge, LeftOnTheTableFails) {
  const Verdict v = JudgeStill("0.55 0.15 0.0005", "1 0 0 0");
  EXPECT_FALSE(v.success);
  EXPECT_FALSE(v.on_rack);
  EXPECT_NE(v.reason.find("not resting on the rack"), std::string::npos) << v.reason;
}

TEST(Judge, SaysWhetherTheGripperClosedAndTheObjectWasLifted) {
  const Verdict open = JudgeStill("0.55 0.15 0.0005", "1 0 0 0");
  EXPECT_NE(open.reason.find("the gripper never closed"), std::string::npos) << open.reason;
  const Verdict closed = JudgeStill("0.55 0.15 0.0005", "1 0 0 0", 1.0);
  EXPECT_NE(closed.reason.find("not resting on the rack: it was never lifted (the gripper closed at t = 0 s"),
            std::string::npos)
      << closed.reason;
  EXPECT_FALSE(closed.on_rack);
}

TEST(Judge, TiltMeasuresTheUprightAxis) {
  auto m = testing::CellWith(testing::CylinderObjectXml(0, 0.03, 0.10, 0.4, "0.5 0 0.2", "0.9238795 0.3826834 0 0"));
  auto d = MakeData(*m);
  mj_forward(m.get(), d.get());
  const CellIndex idx = CellIndex::Resolve(*m);
  EXPECT_NEAR(TiltDeg(*d, idx.object_bodies[0], Eigen::Vector3d::UnitZ()), 45.0, 1e-4);
  EXPECT_NEAR(TiltDeg(*d, idx.object_bodies[0], Eigen::Vector3d::UnitY()), 45.0, 1e-4);
}

TEST(Judge, RejectsOutOfRangeOptions) {
  JudgeOptions o;
  o.max_tilt_deg = 120.0;
  EXPECT_THROW(o.Validate(), InputError);
}

}  // namespace
}  // namespace twinpick::twin
