#pragma once
// Shared set-up of the differential-IK tests: the cell model (table, rack, robot), its
// kinematics and collision model built once per process, the ready pose, random configurations.
#include <memory>
#include <random>

#include "planner/diffik/diffik.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::planner::diffik::testing {

struct CellKinematics {
  twin::ModelPtr model;
  twin::CellIndex idx;
  std::unique_ptr<kinematics::ArmKinematics> kin;
  std::unique_ptr<kinematics::CollisionModel> collision;
};

// The plain cell (no scene objects), or the cell plus extra MJCF (e.g. a box obstacle).
inline CellKinematics MakeCell(const std::string& extra_xml = "") {
  CellKinematics c;
  c.model = twin::LoadCellModel(twin::MjcfDir(), extra_xml);
  c.idx = twin::CellIndex::Resolve(*c.model);
  c.kin = std::make_unique<kinematics::ArmKinematics>(*c.model, c.idx);
  c.collision = std::make_unique<kinematics::CollisionModel>(*c.model, c.idx, *c.kin);
  return c;
}

inline const CellKinematics& Cell() {
  static const CellKinematics cell = MakeCell();
  return cell;
}

inline Vector7d ReadyQ() {
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = twin::kReadyPoseRad[j];
  return q;
}

// A configuration near ready: each joint moved by up to +-spread_rad, kept 0.05 rad inside its range.
inline Vector7d RandomNearReady(const kinematics::ArmKinematics& kin, std::mt19937& rng, double spread_rad) {
  std::uniform_real_distribution<double> u(-spread_rad, spread_rad);
  Vector7d q = ReadyQ();
  for (int j = 0; j < 7; ++j)
    q[j] = std::clamp(q[j] + u(rng), kin.q_min_rad()[j] + 0.05, kin.q_max_rad()[j] - 0.05);
  return q;
}

}  // namespace twinpick::planner::diffik::testing
