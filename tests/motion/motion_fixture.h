#pragma once
// Shared set-up of the motion tests: a cell model (plus extra MJCF) with its kinematics and
// collision model, the ready pose, dense validity sampling of joint paths.
#include <memory>
#include <string>
#include <vector>

#include "planner/motion/pick_place_motion.h"
#include "tests/planner_cell.h"
#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/gripper_state.h"

namespace twinpick::planner::motion::testing {

using Cell = ::twinpick::planner::testing::PlannerCell;

// The plain cell (no scene objects), or the cell plus extra MJCF (e.g. a box obstacle).
inline Cell MakeCell(const std::string& extra_xml = "") { return ::twinpick::planner::testing::MakePlannerCell(extra_xml); }

using ::twinpick::planner::testing::ReadyQ;

inline bool InCollision(const Cell& c, const Vector7d& q, double margin_m) {
  kinematics::ArmKinematics::Frames f;
  c.kin->ComputeFrames(q, &f);
  return c.collision->InCollision(f, margin_m);
}

// Index of the first state (sampled at <= step_rad per joint along the polyline) that is in
// collision at margin_m or outside the joint limits; -1 when every state is valid.
inline int FirstInvalidState(const Cell& c, const std::vector<Vector7d>& path, double step_rad, double margin_m) {
  int index = 0;
  for (size_t i = 0; i + 1 < path.size(); ++i) {
    const double span = (path[i + 1] - path[i]).cwiseAbs().maxCoeff();
    const int n = std::max(1, static_cast<int>(std::ceil(span / step_rad)));
    for (int k = 0; k <= n; ++k, ++index) {
      const Vector7d q = path[i] + (path[i + 1] - path[i]) * (static_cast<double>(k) / n);
      const bool in_limits = (q.array() >= c.kin->q_min_rad().array() - 1e-9).all() &&
                             (q.array() <= c.kin->q_max_rad().array() + 1e-9).all();
      if (!in_limits || InCollision(c, q, margin_m)) return index;
    }
  }
  return -1;
}

}  // namespace twinpick::planner::motion::testing
