#pragma once
// Shared set-up of the differential-IK tests: the cell model (table, rack, robot), its
// kinematics and collision model built once per process, the ready pose, random configurations.
#include <memory>
#include <random>

#include "planner/diffik/diffik.h"
#include "tests/planner_cell.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::planner::diffik::testing {

using CellKinematics = ::twinpick::planner::testing::PlannerCell;

// The plain cell (no scene objects), or the cell plus extra MJCF (e.g. a box obstacle).
inline CellKinematics MakeCell(const std::string& extra_xml = "") { return ::twinpick::planner::testing::MakePlannerCell(extra_xml); }

inline const CellKinematics& Cell() {
  static const CellKinematics cell = MakeCell();
  return cell;
}

using ::twinpick::planner::testing::ReadyQ;

// A configuration near ready: each joint moved by up to +-spread_rad, kept 0.05 rad inside its range.
inline Vector7d RandomNearReady(const kinematics::ArmKinematics& kin, std::mt19937& rng, double spread_rad) {
  std::uniform_real_distribution<double> u(-spread_rad, spread_rad);
  Vector7d q = ReadyQ();
  for (int j = 0; j < 7; ++j)
    q[j] = std::clamp(q[j] + u(rng), kin.q_min_rad()[j] + 0.05, kin.q_max_rad()[j] - 0.05);
  return q;
}

}  // namespace twinpick::planner::diffik::testing
