#pragma once
// The 3D replay as a block of HTML: its styles, the viewer's controls, the run's data
// (<script id="replay-data" type="application/json">) and the bundled viewer script (three.js,
// compiled into the program at build time), so a page that holds it stays one offline file.
#include <string>

#include <nlohmann/json.hpp>

namespace twinpick::workflows {

// <section id="replay3d"> ... </section> for data from BuildReplayScene.
std::string ReplayViewerHtml(const nlohmann::json& replay_data);

// Bytes of the embedded viewer script (for the report size figures).
unsigned long ReplayViewerScriptBytes();

}  // namespace twinpick::workflows
