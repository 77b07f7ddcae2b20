#pragma once
// The perceived twin (issue 14): a twin built from what the robot sees, as a real cell's twin
// would be -- the fixed cell of the scenario from the MJCF, plus one body per object label of a
// frames folder (docs/frames_format.md): its observed surface points, completed conservatively
// down to the table (the convex hull of the points and of their shadows on the table top), mass
// from the hull's volume and a nominal density, nominal friction. The target's body frame is the
// pose estimate of target.json (so the judge's upright axis is the estimate's). A plan is then
// validated in it exactly as in the ground-truth twin.
#include <string>
#include <vector>

#include "twin/render/frame_io.h"
#include "twin/render/sensor_frame.h"
#include "twin/scene.h"
#include "twin/static_cell.h"
#include "workflows/validation/plan_input.h"

namespace twinpick::workflows {

struct PerceivedTwinOptions {
  double density_kg_m3 = 400.0;    // nominal density of a household object, [50, 3000]
  double friction = 0.7;           // nominal sliding friction, (0, 2]
  double voxel_m = 0.004;          // points are thinned to one per voxel of this size, [0.001, 0.02]
  double table_band_m = 0.004;     // points within this height above the table top are table, [0, 0.02]
  int min_points = 30;             // a label with fewer surface points is left out (noted), [4, 10000]
  void Validate() const;           // InputError naming the field and its range
};

struct PerceivedTwin {
  twin::Scene scene;               // objects "perceived_<label>"; target_object = the target's index
  std::vector<int> labels;         // mask label of each scene object
  std::vector<std::string> notes;  // labels left out and why, settling shifts
  std::string mesh_dir;            // where the hull meshes were written
};

// Builds it from frames_dir (its target.json camera) for the static layout of `scenario`; the hull
// meshes go to mesh_dir (created). The objects are settled with physics (each comes to rest
// where its hull lets it). InputError naming the file for an unreadable folder, a target label
// with too few points, or a degenerate target hull.
PerceivedTwin BuildPerceivedTwin(const std::string& frames_dir, int scenario, const std::string& mesh_dir,
                                 const PerceivedTwinOptions& options = {});

// The same from a frame in memory (the noisy, labelled frame a capture holds) and the target's
// label and pose estimate, for the static cell of scene layout `cell`.
PerceivedTwin BuildPerceivedTwinFromFrame(const render::SensorFrame& frame, const render::TargetSpec& target,
                                          const twin::StaticCell& cell, const std::string& mesh_dir,
                                          const std::string& source, const PerceivedTwinOptions& options = {});

// The plan as validated in a perceived twin: its model hash cleared (the perceived twin is never
// the plan's own model: it is checked by geometry and physics) and its target the perceived
// target.
PlanInput ForPerceivedTwin(const PlanInput& input, const PerceivedTwin& twin);

}  // namespace twinpick::workflows
