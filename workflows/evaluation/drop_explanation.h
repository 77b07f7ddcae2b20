#pragma once
// The evaluation's explanation of a drop or tip (issue 11): the in-hand motion from the executed
// samples (twin/in_hand_motion.h) and the floating-hand grasp simulation of the same grasp at
// the executor's full grip force, so a failure says whether the grasp was too weak for the load
// it met or should have held it.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "twin/in_hand_motion.h"
#include "twin/scene.h"

namespace twinpick::workflows {

struct DropExplanation {
  twin::InHandMotion motion;
  double predicted_rejection_N = -1.0;  // weakest of the 6 floating-hand rejection forces (-1: not simulated)
  std::string struck;                   // a body the held object hit before it moved in the hand ("" none)
  double struck_t_s = -1.0;
  std::string cause;                    // "carried object struck ...", "grasp too weak for the load", ...
  std::string line;                     // one line for the results table
};

// scene: the trial's scene (its target was planned); plan, samples, contacts: what was executed.
DropExplanation ExplainDrop(const twin::Scene& scene, const twinpick::JointTrajectory& plan,
                            const std::vector<twin::ExecutedSample>& samples,
                            const std::vector<twin::ContactEvent>& contacts);

nlohmann::json ToJson(const DropExplanation& e);
DropExplanation DropExplanationFromJson(const nlohmann::json& j);

}  // namespace twinpick::workflows
