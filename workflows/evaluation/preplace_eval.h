#pragma once
// The pre-place refinement variant of the evaluation (issue 5): execute the plan up to the place
// entry above the rack, render the rack camera (cam_rack) with the object in the hand, estimate
// the object's pose in the hand from its depth and mask (planner/pickplace/preplace_refinement.h),
// re-solve the place part for it, execute that, and judge the whole execution. When the estimate
// or the re-solve fails, the rest of the original plan is executed (and the note says why).
#include <map>
#include <string>

#include "workflows/evaluation/scene_planning.h"
#include <vector>

#include <mujoco/mujoco.h>

#include "twin/cell_model.h"
#include "twin/judge.h"
#include "twin/scene.h"
#include "common/trajectory.h"
#include "twin/trajectory_log.h"

namespace twinpick::workflows {

struct PreplaceExecution {
  twin::Verdict verdict;
  std::vector<twin::PoseWxyz> final_X_WO;   // every object's pose at the end
  bool refined = false;                     // the re-solved place part was executed
  std::string note;                         // what the refinement did (or why it did not)
  double in_hand_rms_m = 0.0;               // ICP residual of the in-hand estimate
  double in_hand_correction_m = 0.0;        // |p_HO(estimate) - p_HO(nominal)|
  std::map<std::string, double> timings_s;  // preplace_render, preplace_estimate, preplace_resolve
};

// Where the plan's place part begins: the index of the knot at the place entry (TCP 10 cm back
// along the hand's approach axis and 20 cm up from the place pose, found after the grasp), and
// the grasp / place knots (gripper closes / opens). False when the plan has no such structure.
struct PlanStructure {
  int close_knot = -1;
  int open_knot = -1;
  int place_entry_knot = -1;
};
bool FindPlanStructure(const mjModel& m, const twin::CellIndex& idx, const twinpick::JointTrajectory& plan,
                       PlanStructure* out);

// Execute (with physics) and judge the plan with the pre-place refinement.
// planned: the perception planner's plan with the sensors-only inputs it was made from (frames,
// pose estimate; ScenePlan); the in-hand view is registered against the object model those
// inputs give (issue 10), never against the mesh. sensors: the depth noise of the rack frame.
PreplaceExecution ExecuteWithPreplaceRefinement(const twin::Scene& scene, const ScenePlan& planned,
                                                const planner::pickplace::PlannerOptions& options,
                                                const SensorSettings& sensors);

}  // namespace twinpick::workflows
