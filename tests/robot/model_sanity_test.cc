// The robot model's basic health: clean compile, the ready keyframe, holding the pose, stable steps.
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>

#include <gtest/gtest.h>

#include "tests/robot/robot_sim.h"
#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::twin {
namespace {

bool AnyWarning(const mjData& d) {
  for (int i = 0; i < mjNWARNING; ++i)
    if (d.warning[i].number > 0) return true;
  return false;
}

TEST(RobotModel, CellCompilesWithoutWarnings) {
  // Compile mjcf/cell.xml from a VFS holding every mjcf/*.xml and read MuJoCo's message buffer.
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  for (const auto& entry : std::filesystem::directory_iterator(MjcfDir())) {
    if (entry.path().extension() != ".xml") continue;
    std::ifstream in(entry.path(), std::ios::binary);
    std::stringstream ss;
    ss << in.rdbuf();
    const std::string text = ss.str();
    const std::string name = entry.path().filename().string();
    ASSERT_EQ(mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(text.size())), 0);
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], text.data(), text.size());
  }
  char message[1000] = "";
  mjModel* m = mj_loadXML("cell.xml", vfs.get(), message, sizeof(message));
  EXPECT_NE(m, nullptr) << message;
  EXPECT_STREQ(message, "");
  if (m != nullptr) mj_deleteModel(m);
  mj_deleteVFS(vfs.get());
}

TEST(RobotModel, ReadyKeyframeMatchesSetReadyPoseAndIsContactFree) {
  // The robot-only cell with the keyframe file appended.
  const ModelPtr m = LoadCellModel(MjcfDir(), "<include file=\"panda_keyframes.xml\"/>");
  const CellIndex idx = CellIndex::Resolve(*m);
  const int key = mj_name2id(m.get(), mjOBJ_KEY, "ready");
  ASSERT_GE(key, 0);
  DataPtr d = MakeData(*m);
  mj_resetDataKeyframe(m.get(), d.get(), key);
  mj_forward(m.get(), d.get());
  EXPECT_EQ(d->ncon, 0) << "first contact: "
                        << (d->ncon > 0 ? mj_id2name(m.get(), mjOBJ_GEOM, d->contact[0].geom1) : "");
  EXPECT_NEAR(GripperOpeningM(*m, *d, idx), 0.085, 1e-3);
  // Same state as SetReadyPose.
  DataPtr d2 = MakeData(*m);
  mj_resetData(m.get(), d2.get());
  SetReadyPose(*m, *d2, idx);
  for (int i = 0; i < m->nq; ++i) EXPECT_NEAR(d->qpos[i], d2->qpos[i], 1e-12) << "qpos " << i;
  for (int i = 0; i < m->nu; ++i) EXPECT_NEAR(d->ctrl[i], d2->ctrl[i], 1e-12) << "ctrl " << i;
}

TEST(RobotModel, DefaultQpos0IsContactFree) {
  // qpos0 = arm straight up (joint 4 is 0.07 rad past its limit there, see docs/cell_model.md).
  const ModelPtr m = LoadCellModel(MjcfDir());
  DataPtr d = MakeData(*m);
  mj_forward(m.get(), d.get());
  EXPECT_EQ(d->ncon, 0);
}

TEST(RobotModel, NamesAndActuatorSetup) {
  const ModelPtr m = LoadCellModel(MjcfDir());
  const CellIndex idx = CellIndex::Resolve(*m);
  // Every gripper body is named gripper_*, and the robot's bodies hang under panda_link0.
  const int base = mj_name2id(m.get(), mjOBJ_BODY, "panda_link0");
  EXPECT_EQ(m->body_parentid[base], 0);
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_rootid[b] != base) continue;
    EXPECT_TRUE(idx.IsRobotBody(*m, b)) << mj_id2name(m.get(), mjOBJ_BODY, b);
  }
  // Arm servos: kp 4500/4500/3500/3500/2000/2000/2000, kv = kp / 10, torque limits 87 / 12 N m.
  const double kp[7] = {4500, 4500, 3500, 3500, 2000, 2000, 2000};
  for (int j = 0; j < 7; ++j) {
    const int a = idx.arm_actuator[j];
    EXPECT_EQ(m->actuator_trnid[2 * a], idx.arm_joint[j]);
    EXPECT_DOUBLE_EQ(m->actuator_gainprm[mjNGAIN * a], kp[j]);
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 1], -kp[j]);
    EXPECT_DOUBLE_EQ(m->actuator_biasprm[mjNBIAS * a + 2], -kp[j] / 10);
    EXPECT_DOUBLE_EQ(m->actuator_forcerange[2 * a + 1], j < 4 ? 87.0 : 12.0);
    EXPECT_DOUBLE_EQ(m->dof_armature[idx.arm_dof[j]], 0.1);
    EXPECT_DOUBLE_EQ(m->dof_damping[idx.arm_dof[j]], 1.0);
  }
  EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * idx.gripper_actuator], 0.0);
  EXPECT_DOUBLE_EQ(m->actuator_ctrlrange[2 * idx.gripper_actuator + 1], 1.0);
  // Pads: capsules (no box-box contact), priority over objects, condim 6 with the 2 x 4 cm
  // rubber patch's torsional (mu r_mean) and rolling (half width) friction.
  for (int g : {idx.left_pad_geom, idx.right_pad_geom}) {
    EXPECT_EQ(m->geom_type[g], mjGEOM_CAPSULE);
    EXPECT_EQ(m->geom_condim[g], 6);
    EXPECT_EQ(m->geom_priority[g], 1);
    EXPECT_NEAR(m->geom_friction[3 * g + 1], 0.9 * 0.0119, 1e-4);
    EXPECT_NEAR(m->geom_friction[3 * g + 2], 0.01, 1e-9);
  }
}

TEST(RobotModel, HoldsReadyPoseUnderGravityWithCompensation) {
  testing::RobotSim sim;
  const testing::Vec3 p0 = sim.TcpPos();
  sim.Hold(2.0);
  const testing::Vec3 p1 = sim.TcpPos();
  const double sag_m = p0[2] - p1[2];
  const double drift_m = std::hypot(p1[0] - p0[0], p1[1] - p0[1], p1[2] - p0[2]);
  RecordProperty("tcp_sag_um", std::to_string(sag_m * 1e6));
  std::printf("ready pose with gravity compensation, 2 s: TCP sag %.1f um, drift %.1f um\n", sag_m * 1e6,
              drift_m * 1e6);
  EXPECT_LT(std::abs(sag_m), 1e-3);
  EXPECT_LT(drift_m, 1e-3);
  EXPECT_FALSE(AnyWarning(*sim.data));
}

TEST(RobotModel, SagsWithoutGravityCompensation) {
  // The hold test above is only meaningful if gravity really loads the servos.
  testing::RobotSim sim;
  const testing::Vec3 p0 = sim.TcpPos();
  for (int i = 0; i < 1000; ++i) mj_step(sim.model.get(), sim.data.get());
  EXPECT_GT(p0[2] - sim.TcpPos()[2], 1e-4);
}

TEST(RobotModel, StepsStablyThroughAFastSweep) {
  // Implicit integrator at 2 ms: a fast joint sweep with gripper cycling stays finite and warning-free.
  testing::RobotSim sim;
  EXPECT_EQ(sim.model->opt.integrator, mjINT_IMPLICIT);
  EXPECT_DOUBLE_EQ(sim.model->opt.timestep, 0.002);
  for (int i = 0; i < 1500; ++i) {
    const double t = sim.data->time;
    for (int j = 0; j < 7; ++j)
      sim.data->ctrl[sim.idx.arm_actuator[j]] = kReadyPoseRad[j] + 0.4 * std::sin(2.0 * t + j);
    sim.data->ctrl[sim.idx.gripper_actuator] = 0.5 + 0.5 * std::sin(5.0 * t);
    sim.Step();
  }
  for (int i = 0; i < sim.model->nq; ++i) ASSERT_TRUE(std::isfinite(sim.data->qpos[i]));
  EXPECT_FALSE(AnyWarning(*sim.data));
  // The gripper loops stay closed: equality violation below 0.5 mm.
  mj_forward(sim.model.get(), sim.data.get());
  for (int i = 0; i < sim.data->nefc; ++i) {
    if (sim.data->efc_type[i] == mjCNSTR_EQUALITY) {
      EXPECT_LT(std::abs(sim.data->efc_pos[i]), 5e-4);
    }
  }
}

}  // namespace
}  // namespace twinpick::twin
