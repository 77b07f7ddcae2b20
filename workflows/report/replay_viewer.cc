#include "workflows/report/replay_viewer.h"

#include "workflows/report/svg_plot.h"

namespace twinpick::workflows {

// Generated at build time from report/viewer (workflows/CMakeLists.txt).
extern const char kReplayViewerJs[];
extern const unsigned long kReplayViewerJsSize;

namespace {

const char* kViewerStyle = R"(
#replay3d{margin:8px 0 16px 0;max-width:960px}
#replay3d .replay-view{width:960px;height:540px;background:#e8ecf0;border:1px solid #ccc}
#replay3d .replay-controls{display:flex;gap:8px;align-items:center;margin-top:6px;font-size:13px}
#replay3d #replay-slider{flex:1}
#replay3d #replay-phase{display:inline-block;min-width:70px;font-weight:bold}
#replay-markers{position:relative;height:34px;margin-top:4px;background:#f5f5f5;border:1px solid #ddd}
#replay-markers .phase-band{position:absolute;top:0;height:14px;font-size:10px;overflow:hidden;color:#333;
 border-right:1px solid #fff;text-align:center;line-height:14px}
.phase-approach{background:#cfe2f3}.phase-grasp{background:#f9cb9c}.phase-lift{background:#ffe599}
.phase-transfer{background:#d9ead3}.phase-place{background:#b4a7d6}.phase-retreat{background:#d0e0e3}.phase-motion{background:#ddd}
#replay-markers .marker{position:absolute;top:16px;width:12px;height:16px;margin-left:-6px;padding:0;border:1px solid #333;
 border-radius:3px;cursor:pointer}
.marker-close{background:#1f77b4}.marker-open{background:#17becf}.marker-clearance{background:#ff7f0e}
.marker-violation{background:#d62728}
#replay-state{font-size:12px;color:#555}
)";

// The JSON as the content of a <script> element: "</" may not appear in it.
std::string ScriptSafe(std::string s) {
  for (size_t p = s.find("</"); p != std::string::npos; p = s.find("</", p + 3)) s.replace(p, 2, "<\\/");
  return s;
}

}  // namespace

unsigned long ReplayViewerScriptBytes() { return kReplayViewerJsSize; }

std::string ReplayViewerHtml(const nlohmann::json& replay_data) {
  std::string s = "<style>" + std::string(kViewerStyle) + "</style>\n";
  s += "<h2>3D replay</h2>\n<section id=\"replay3d\" data-ready=\"no\">\n"
       "<div class=\"replay-view\"></div>\n"
       "<div class=\"replay-controls\"><button id=\"replay-play\" type=\"button\">Play</button>"
       "<label>speed <select id=\"replay-speed\"><option value=\"0.25\">0.25x</option><option value=\"0.5\">0.5x</option>"
       "<option value=\"1\" selected>1x</option><option value=\"2\">2x</option><option value=\"4\">4x</option></select></label>"
       "<input id=\"replay-slider\" type=\"range\" min=\"0\" max=\"1\" step=\"0.01\" value=\"0\">"
       "<span id=\"replay-clock\"></span><span id=\"replay-phase\"></span>"
       "<label><input id=\"replay-collision\" type=\"checkbox\"> collision shapes</label></div>\n"
       "<div id=\"replay-markers\"></div>\n"
       "<p><small>Drag to orbit, right-drag to pan, wheel to zoom; with the viewer focused, space plays/pauses and the arrow keys step a frame (shift: a second). Markers: <span style=\"color:#1f77b4\">&#9632;</span> "
       "gripper closes, <span style=\"color:#17becf\">&#9632;</span> opens, <span style=\"color:#ff7f0e\">&#9632;</span> "
       "closest clearance, <span style=\"color:#d62728\">&#9632;</span> failed check; click one to jump there. "
       "The closest pair is tinted orange.";
  if (replay_data.contains("closest") && !replay_data["closest"].is_null())
    s += " Closest: " + HtmlEscape(replay_data["closest"]["label"].get<std::string>()) + ".";
  s += "</small></p>\n<output id=\"replay-state\"></output>\n"
       "<script id=\"replay-data\" type=\"application/json\">" + ScriptSafe(replay_data.dump()) + "</script>\n"
       "<script>" + std::string(kReplayViewerJs, kReplayViewerJsSize) + "</script>\n</section>\n";
  return s;
}

}  // namespace twinpick::workflows
