#pragma once
// `twinpick report`: the pre-flight page for any recorded run directory (replay, demo, eval
// --record trial), and an index page for a folder of runs (docs/preflight.md "Reports of
// recorded runs"). The static checks (limits, collision sweep, gripper events) are run again
// on the run's plan; the physics part is the run's own recorded verdict, samples and video.
#include <ostream>
#include <string>
#include <vector>

namespace twinpick::workflows {

struct RunSummary {
  std::string run_dir;        // as found
  std::string report_html;    // the report written for it
  std::string run_id;
  bool approved = false;      // every check passed (the run's own verdict included)
  bool success = false;       // the judge's verdict of the recorded run
  std::string reason;         // the judge's reason
  std::string planner;
  int scenario = 0;
  unsigned long long seed = 0;
  int target_object = 0;
  double duration_s = 0.0;
  std::string thumbnail_png;  // PNG bytes (a keyframe, else a render of the grasp), "" when none
};

// True when dir holds a run: log.json and scene.json.
bool IsRunDir(const std::string& dir);

// Writes the report of one run directory to out_html (atomically). Throws twinpick::InputError
// when run_dir is not a run directory or its files are unreadable.
RunSummary WriteRunReport(const std::string& run_dir, const std::string& out_html, std::ostream& progress);

// Every run directory under folder (itself excluded, up to 3 levels deep, sorted) gets
// <run>/report.html; folder/index.html lists them (verdict, planner, scene, thumbnail, link).
// Throws twinpick::InputError when the folder holds no run.
std::vector<RunSummary> WriteRunIndex(const std::string& folder, std::ostream& progress);

}  // namespace twinpick::workflows
