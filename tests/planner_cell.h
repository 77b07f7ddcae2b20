#pragma once
// Test helper shared by the planner test folders: the cell model (plus extra MJCF such as a box
// obstacle) with its planner kinematics and collision model, and the ready configuration.
#include <memory>
#include <string>

#include "planner/kinematics/arm_kinematics.h"
#include "planner/kinematics/collision_model.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::planner::testing {

struct PlannerCell {
  twin::ModelPtr model;
  twin::CellIndex idx;
  std::unique_ptr<kinematics::ArmKinematics> kin;
  std::unique_ptr<kinematics::CollisionModel> collision;
};

inline PlannerCell MakePlannerCell(const std::string& extra_xml = "") {
  PlannerCell c;
  c.model = twin::LoadCellModel(twin::MjcfDir(), extra_xml);
  c.idx = twin::CellIndex::Resolve(*c.model);
  c.kin = std::make_unique<kinematics::ArmKinematics>(*c.model, c.idx);
  c.collision = std::make_unique<kinematics::CollisionModel>(*c.model, c.idx, *c.kin);
  return c;
}

inline kinematics::Vector7d ReadyQ() {
  kinematics::Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

}  // namespace twinpick::planner::testing
