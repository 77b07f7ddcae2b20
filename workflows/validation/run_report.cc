#include "workflows/validation/run_report.h"

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "twin/atomic_file.h"
#include "twin/data_paths.h"
#include "twin/given_scene_settle.h"
#include "twin/logged_state.h"
#include "twin/render/media_module.h"
#include "twin/render/offscreen_renderer.h"
#include "twin/render/robot_appearance.h"
#include "twin/run_dir.h"
#include "twin/trajectory_log_io.h"
#include "workflows/report/svg_plot.h"
#include "workflows/validation/preflight_report.h"
#include "workflows/validation/validation_pipeline.h"

namespace twinpick::workflows {
namespace {

namespace fs = std::filesystem;
constexpr int kThumbWidthPx = 240, kThumbHeightPx = 180;

// A keyframe scaled to a thumbnail (PNG), "" when the run has none.
std::string KeyframeThumbnail(const std::string& run_dir) {
  for (const char* name : {"1_grasp", "2_lift", "3_place", "0_start"}) {
    const std::string path = run_dir + "/keyframes/" + name + ".png";
    if (!fs::exists(path)) continue;
    const auto& media = render::MediaModule();
    const cv::Mat img = media.read_image(path, render::kImreadColor);
    if (img.empty()) continue;
    cv::Mat small;
    cv::resize(img, small, cv::Size(kThumbWidthPx, kThumbWidthPx * img.rows / std::max(1, img.cols)), 0, 0, cv::INTER_AREA);
    std::vector<unsigned char> png;
    if (media.encode(".png", small, &png)) return std::string(png.begin(), png.end());
  }
  return "";
}

// A render of the logged state at the grasp (mid-run without one), for runs without video.
std::string RenderedThumbnail(const twin::Scene& scene, const twin::TrajectoryLog& log) {
  if (log.executed.empty()) return "";
  twin::ModelPtr model = render::LoadSceneDrawingModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  render::RobotAppearance look(*model);
  render::RendererOptions ro;
  ro.decorate_color = [&look](const mjData& d, mjvScene& s) { look.Decorate(d, s); };
  render::OffscreenRenderer renderer(*model, kThumbWidthPx, kThumbHeightPx, ro);
  // The sample one second after the gripper closed, else the middle one.
  size_t pick = log.executed.size() / 2;
  for (size_t i = 1; i < log.executed.size(); ++i)
    if (log.executed[i].gripper_cmd >= 0.5 && log.executed[i - 1].gripper_cmd < 0.5) {
      const double t = log.executed[i].t_s + 1.0;
      while (i + 1 < log.executed.size() && log.executed[i].t_s < t) ++i;
      pick = i;
      break;
    }
  twin::DataPtr d = twin::MakeData(*model);
  twin::LoggedStatePoser(*model, idx).Apply(log.executed[pick], *d);
  mj_comPos(model.get(), d.get());
  mj_camlight(model.get(), d.get());
  const cv::Mat img = renderer.RenderRgb(*d, render::CameraView::Fixed(*model, "cam_overview"));
  std::vector<unsigned char> png;
  if (!render::MediaModule().encode(".png", img, &png)) return "";
  return std::string(png.begin(), png.end());
}

std::string Seconds(double t_s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.1f s", t_s);
  return buf;
}

// Run directories below folder (not folder itself), depth <= 3, sorted.
std::vector<std::string> FindRunDirs(const std::string& folder) {
  std::vector<std::string> out;
  for (auto it = fs::recursive_directory_iterator(folder, fs::directory_options::skip_permission_denied);
       it != fs::recursive_directory_iterator(); ++it) {
    if (!it->is_directory()) continue;
    if (it.depth() >= 2) it.disable_recursion_pending();
    const std::string name = it->path().filename().string();
    if (!name.empty() && name[0] == '.') { it.disable_recursion_pending(); continue; }  // .partial debris
    if (IsRunDir(it->path().string())) {
      out.push_back(it->path().string());
      it.disable_recursion_pending();
    }
  }
  std::sort(out.begin(), out.end());
  return out;
}

std::string IndexHtml(const std::string& folder, const std::vector<RunSummary>& runs) {
  int approved = 0;
  for (const auto& r : runs) approved += r.approved ? 1 : 0;
  std::string s = "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>twinpick runs: " +
                  HtmlEscape(folder) + "</title><style>body{font-family:sans-serif;margin:16px;color:#222}"
                  "table{border-collapse:collapse;font-size:13px}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left;"
                  "vertical-align:middle}th{background:#f3f3f3}.approved{color:#1e8e3e;font-weight:bold}"
                  ".rejected{color:#c5221f;font-weight:bold}img{width:" + std::to_string(kThumbWidthPx) +
                  "px;border:1px solid #ccc}</style></head><body>\n<h1>twinpick runs in " + HtmlEscape(folder) + "</h1>\n<p id=\"summary\">" +
                  std::to_string(runs.size()) + " run(s): " + std::to_string(approved) + " approved, " +
                  std::to_string(runs.size() - approved) + " rejected. Created " + twin::UtcNowIso8601() +
                  ".</p>\n<table id=\"runs\"><tr><th>run</th><th>verdict</th><th>judge</th><th>planner</th><th>scene</th>"
                  "<th>duration</th><th>thumbnail</th></tr>\n";
  const fs::path base = fs::absolute(folder);
  for (const auto& r : runs) {
    const std::string link = fs::relative(fs::absolute(r.report_html), base).generic_string();
    const std::string word = r.approved ? "approved" : "rejected";
    s += "<tr class=\"run\" data-verdict=\"" + word + "\"><td><a href=\"" + HtmlEscape(link) + "\">" + HtmlEscape(r.run_id) +
         "</a></td><td class=\"" + word + "\">" + word + "</td><td>" + (r.success ? "success" : "failed") + ": " +
         HtmlEscape(r.reason) + "</td><td>" + HtmlEscape(r.planner.empty() ? "-" : r.planner) + "</td><td>scenario " +
         std::to_string(r.scenario) + ", seed " + std::to_string(r.seed) + ", target obj_" + std::to_string(r.target_object) +
         "</td><td>" + Seconds(r.duration_s) + "</td><td>" +
         (r.thumbnail_png.empty() ? std::string("-")
                                  : "<a href=\"" + HtmlEscape(link) + "\"><img alt=\"" + HtmlEscape(r.run_id) +
                                        "\" src=\"data:image/png;base64," + Base64(r.thumbnail_png) + "\"></a>") +
         "</td></tr>\n";
  }
  return s + "</table>\n</body></html>\n";
}

}  // namespace

bool IsRunDir(const std::string& dir) {
  return fs::is_regular_file(dir + "/log.json") && fs::is_regular_file(dir + "/scene.json");
}

RunSummary WriteRunReport(const std::string& run_dir, const std::string& out_html, std::ostream& progress) {
  if (!fs::is_directory(run_dir)) throw twinpick::InputError(run_dir, "", "no such directory");
  if (!IsRunDir(run_dir))
    throw twinpick::InputError(run_dir, "log.json", "not a run directory: it needs log.json and scene.json "
                                                    "(written by replay, demo and eval --record)");
  // The run: its plan and scene; the static checks again, the physics from the recording.
  PlanInput input;
  input.plan = twin::ReadLogJson(run_dir + "/log.json");
  input.format = PlanFormat::kLogJson;
  input.source = run_dir + "/log.json";
  if (input.plan.planned.empty()) throw twinpick::InputError(input.source, "planned", "the run's log has no plan");
  const twin::Scene scene = twin::LoadSettledSceneJson(run_dir + "/scene.json", twin::MjcfDir());
  ValidationOptions options;
  options.recorded_run_dir = run_dir;
  const ValidationReport report = RunValidation(input, scene, options, progress);

  PreflightInfo info;
  info.created_utc = twin::UtcNowIso8601();
  info.title = "twinpick run " + input.plan.meta.run_id + ": scenario " + std::to_string(scene.scenario) + ", seed " +
               std::to_string(scene.seed);
  info.scene = &scene;
  twin::WriteFileAtomic(out_html, RenderPreflightHtml(report, info));

  RunSummary r;
  r.run_dir = run_dir;
  r.report_html = out_html;
  r.run_id = input.plan.meta.run_id.empty() ? fs::path(run_dir).filename().string() : input.plan.meta.run_id;
  r.approved = report.approved;
  r.success = input.plan.verdict.success;
  r.reason = input.plan.verdict.reason;
  r.planner = input.plan.meta.planner;
  r.scenario = scene.scenario;
  r.seed = scene.seed;
  r.target_object = report.target_object;
  r.duration_s = input.plan.planned.back().t_s;
  try {
    r.thumbnail_png = KeyframeThumbnail(run_dir);
    if (r.thumbnail_png.empty()) r.thumbnail_png = RenderedThumbnail(scene, input.plan);
  } catch (const std::exception& e) {
    progress << "  (no thumbnail: " << e.what() << ")\n";
  }
  return r;
}

std::vector<RunSummary> WriteRunIndex(const std::string& folder, std::ostream& progress) {
  if (!fs::is_directory(folder)) throw twinpick::InputError(folder, "", "no such directory");
  const std::vector<std::string> dirs = FindRunDirs(folder);
  if (dirs.empty())
    throw twinpick::InputError(folder, "", "holds no run directory (a folder with log.json and scene.json, "
                                           "up to 3 levels down)");
  std::vector<RunSummary> runs;
  for (size_t i = 0; i < dirs.size(); ++i) {
    progress << "twinpick report: [" << i + 1 << "/" << dirs.size() << "] " << dirs[i] << "\n";
    std::ostringstream quiet;
    runs.push_back(WriteRunReport(dirs[i], dirs[i] + "/report.html", quiet));
  }
  twin::WriteFileAtomic(folder + "/index.html", IndexHtml(folder, runs));
  return runs;
}

}  // namespace twinpick::workflows
