#include "workflows/validation/preflight_report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "twin/cell_model.h"
#include "twin/data_paths.h"
#include "twin/uncertainty_model.h"
#include "workflows/report/replay_viewer.h"
#include "workflows/report/svg_plot.h"
#include "workflows/validation/validation_report.h"

namespace twinpick::workflows {
namespace {

namespace val = planner::validation;
const char* kJointColors[7] = {"#1f77b4", "#ff7f0e", "#2ca02c", "#d62728", "#9467bd", "#8c564b", "#e377c2"};

std::string Fmt(double x, const char* f = "%.4g") {
  char buf[48];
  std::snprintf(buf, sizeof buf, f, x);
  return buf;
}

const char* kStyle = R"(
body{font-family:sans-serif;margin:16px;color:#222;max-width:1200px}
.verdict{padding:14px 18px;font-size:26px;font-weight:bold;color:#fff;border-radius:6px;margin-bottom:10px}
.verdict.approved{background:#1e8e3e}.verdict.rejected{background:#c5221f}
.reasons li{margin:2px 0}
table{border-collapse:collapse;margin:8px 0;font-size:13px}td,th{border:1px solid #ccc;padding:4px 8px;text-align:left;vertical-align:top}
th{background:#f3f3f3}.PASS{color:#1e8e3e;font-weight:bold}.FAIL{color:#c5221f;font-weight:bold}.SKIP{color:#777;font-weight:bold}
.plots svg{margin:4px;border:1px solid #ddd}.keyframes figure{display:inline-block;margin:4px}
.keyframes img{width:300px;border:1px solid #ccc}small{color:#666}
)";

std::string Head(const PreflightInfo& info) {
  return "<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\"><title>" + HtmlEscape(info.title) +
         "</title><style>" + kStyle + "</style></head><body>\n";
}

std::string Banner(bool approved, const std::string& subtitle, const std::vector<std::string>& reasons) {
  const std::string word = approved ? "approved" : "rejected";
  std::string s = "<div id=\"verdict\" class=\"verdict " + word + "\" data-verdict=\"" + word + "\">" +
                  (approved ? "APPROVED" : "REJECTED") + " <small style=\"color:#fff\">" + HtmlEscape(subtitle) +
                  "</small></div>\n";
  if (!reasons.empty()) {
    s += "<ul class=\"reasons\">";
    for (const auto& r : reasons) s += "<li>" + HtmlEscape(r) + "</li>";
    s += "</ul>\n";
  }
  return s;
}

std::string StatsTable(const ValidationReport* rep, const PreflightInfo& info) {
  std::string s = "<h2>Planner statistics</h2><table><tr><th>item</th><th>value</th></tr>";
  const auto row = [&](const std::string& k, const std::string& v) {
    s += "<tr><td>" + HtmlEscape(k) + "</td><td>" + HtmlEscape(v) + "</td></tr>";
  };
  row("planner", !info.planner.empty() ? info.planner : rep && !rep->plan_meta.planner.empty() ? rep->plan_meta.planner : "(from file)");
  if (!info.planner_message.empty()) row("planner result", info.planner_message);
  // What the plan was made from: ground truth (oracle) or the sensors with their settings.
  const std::string world = !info.world.empty() ? info.world : (rep ? rep->plan_meta.world : std::string());
  row("planned against", world.empty() ? "(not recorded)" : world);
  if (rep) {
    if (!rep->plan_meta.planner_version.empty()) row("planner version", rep->plan_meta.planner_version);
    row("plan", rep->plan_source + " (" + ToString(rep->format) + ")");
    row("knots / duration", std::to_string(rep->plan.size()) + " / " + Fmt(rep->plan.back().t_s) + " s");
    for (const auto& [k, v] : rep->plan_meta.timings_s) row("plan timing " + k, Fmt(v) + " s");
  }
  for (const auto& [k, v] : info.planner_timings_s) row("planner timing " + k, Fmt(v) + " s");
  if (rep)
    for (const auto& [k, v] : rep->timings_s)
      row("validation " + k, k == "collision_samples" ? Fmt(v, "%.0f") : Fmt(v) + " s");
  s += "</table>\n";
  return s;
}

std::vector<SvgLine> Events(const ValidationReport& rep) {
  std::vector<SvgLine> v;
  if (rep.t_close_s >= 0) v.push_back({rep.t_close_s, "close", "#555555"});
  if (rep.t_open_s >= 0) v.push_back({rep.t_open_s, "open", "#555555"});
  return v;
}

std::string Plots(const ValidationReport& rep) {
  std::string s = "<h2>Joint trajectories against their limits</h2><div class=\"plots\">";
  std::vector<double> t;
  for (const auto& p : rep.plan) t.push_back(p.t_s);
  // Position of each joint with its range.
  for (int j = 0; j < 7; ++j) {
    SvgPlot p;
    p.title = "panda_joint" + std::to_string(j + 1) + " position";
    p.x_label = "t [s]";
    p.y_label = "q [rad]";
    p.width_px = 380;
    p.height_px = 170;
    SvgSeries ser{"q" + std::to_string(j + 1), kJointColors[j], t, {}};
    for (const auto& k : rep.plan) ser.y.push_back(k.q_rad[j]);
    p.series.push_back(ser);
    p.hlines = {{rep.limits.q_min_rad[j], "min", "#d62728"}, {rep.limits.q_max_rad[j], "max", "#d62728"}};
    p.vlines = Events(rep);
    s += RenderSvg(p);
  }
  // Velocity, acceleration, jerk as a fraction of each joint's limit.
  const auto ratio_plot = [&](const std::string& name, const std::vector<double>& tt,
                              const std::vector<std::array<double, 7>>& x, const std::array<double, 7>& lim) {
    SvgPlot p;
    p.title = "|" + name + "| / limit, all joints";
    p.x_label = "t [s]";
    p.y_label = "% of limit";
    p.width_px = 580;
    p.height_px = 200;
    for (int j = 0; j < 7; ++j) {
      SvgSeries ser{"j" + std::to_string(j + 1), kJointColors[j], tt, {}};
      for (const auto& r : x) ser.y.push_back(100.0 * std::abs(r[j]) / lim[j]);
      p.series.push_back(ser);
    }
    p.hlines = {{100.0, "limit", "#d62728"}};
    p.vlines = Events(rep);
    s += RenderSvg(p);
  };
  ratio_plot("velocity", rep.derivatives.t_v_s, rep.derivatives.v_rad_s, rep.limits.v_max_rad_s);
  ratio_plot("acceleration", rep.derivatives.t_a_s, rep.derivatives.a_rad_s2, rep.limits.a_max_rad_s2);
  ratio_plot("jerk", rep.derivatives.t_j_s, rep.derivatives.j_rad_s3, rep.limits.j_max_rad_s3);
  s += "</div>\n<h2>Clearance over time</h2><div class=\"plots\">";
  SvgPlot c;
  c.title = "smallest clearance per knot interval (clipped at 10 cm)";
  c.x_label = "t [s]";
  c.y_label = "distance [mm]";
  c.width_px = 1170;
  c.height_px = 240;
  SvgSeries env{"environment", "#1f77b4", {}, {}}, self{"self", "#ff7f0e", {}, {}};
  for (const auto& k : rep.clearance) {
    env.x.push_back(k.t_s);
    env.y.push_back(1000.0 * k.environment_m);
    self.x.push_back(k.t_s);
    self.y.push_back(1000.0 * k.self_m);
  }
  c.series = {env, self};
  c.hlines = {{0.0, "contact", "#000000"}};
  if (!rep.clearance.empty()) {
    c.hlines.push_back({1000.0 * rep.clearance_margin_m, "margin " + Fmt(1000.0 * rep.clearance_margin_m) + " mm", "#d62728"});
  }
  c.vlines = Events(rep);
  s += RenderSvg(c) + "</div>\n";
  return s;
}

std::string ChecksTable(const ValidationReport& rep) {
  std::string s = "<h2>Checks</h2><table id=\"checks\"><tr><th>check</th><th>result</th><th>summary</th><th>limits from</th></tr>";
  for (const auto& c : rep.checks) {
    const std::string st = c.skipped ? "SKIP" : c.passed ? "PASS" : "FAIL";
    s += "<tr data-check=\"" + HtmlEscape(c.id) + "\" data-status=\"" + st + "\"><td>" + HtmlEscape(c.title) +
         "</td><td class=\"" + st + "\">" + st + "</td><td>" + HtmlEscape(c.summary);
    if (!c.skipped && !c.passed && !c.violations.empty()) {
      s += "<ul>";
      for (size_t i = 0; i < c.violations.size() && i < 10; ++i) s += "<li>" + HtmlEscape(c.violations[i].message) + "</li>";
      if (c.violation_count > 10) s += "<li>... " + std::to_string(c.violation_count - 10) + " more</li>";
      s += "</ul>";
    }
    s += "</td><td><small>" + HtmlEscape(c.limit_source) + "</small></td></tr>";
  }
  s += "</table>\n";
  return s;
}

std::string Media(const ValidationReport& rep) {
  std::string s = "<h2>Keyframes</h2><div class=\"keyframes\">";
  if (rep.keyframes_png.empty()) s += "<p>No keyframes (the physics execution did not run or had no video).</p>";
  for (const auto& [name, png] : rep.keyframes_png)
    s += "<figure><img alt=\"" + HtmlEscape(name) + "\" src=\"data:image/png;base64," + Base64(png) +
         "\"><figcaption>" + HtmlEscape(name) + "</figcaption></figure>";
  s += "</div>\n<h2>Physics execution</h2>";
  if (rep.physics_ran) {
    s += "<p>Judge: " + std::string(rep.verdict.success ? "success" : "failed") + " &mdash; " +
         HtmlEscape(rep.verdict.reason) + "; tilt " + Fmt(rep.verdict.tilt_deg) + " deg, place error " +
         Fmt(rep.verdict.place_error_m * 1000.0) + " mm.</p>";
    if (rep.verdict.tracking.measured)
      s += "<p id=\"tracking\">Joint tracking against the plan: max " + Fmt(rep.verdict.tracking.max_rad * 1000.0) +
           " mrad (joint " + std::to_string(rep.verdict.tracking.worst_joint) + ", t = " +
           Fmt(rep.verdict.tracking.t_at_max_s) + " s), median " + Fmt(rep.verdict.tracking.median_rad * 1000.0) +
           " mrad, p95 " + Fmt(rep.verdict.tracking.p95_rad * 1000.0) + " mrad (limit 5 mrad).</p>";
  } else {
    s += "<p>Not run.</p>";
  }
  if (!rep.video_mp4.empty())
    s += "<video id=\"video\" controls muted preload=\"metadata\" width=\"640\" src=\"data:video/mp4;base64," +
         Base64(rep.video_mp4) + "\"></video>\n";
  return s;
}

// Outcome against one perturbation: each trial a dot at its value, successes above, failures below.
std::string OutcomeStrip(const MonteCarloReport& mc, size_t feature, const Eigen::Vector2d& radial_W) {
  std::vector<double> x;
  std::string name, unit;
  for (const auto& t : mc.trials) {
    const auto f = twin::PerturbationFeatures(t.perturbation, radial_W)[feature];
    x.push_back(f.value);
    name = f.name;
    unit = f.unit;
  }
  const double lo = *std::min_element(x.begin(), x.end()), hi = *std::max_element(x.begin(), x.end());
  const double w = 560, h = 90, left = 70, span = hi > lo ? hi - lo : 1.0;
  std::string s = "<svg class=\"strip\" width=\"" + Fmt(left + w + 20) + "\" height=\"" + Fmt(h + 40) +
                  "\" xmlns=\"http://www.w3.org/2000/svg\"><text x=\"4\" y=\"14\" font-size=\"12\">" + HtmlEscape(name) +
                  (unit.empty() ? "" : " [" + HtmlEscape(unit) + "]") + "</text>" +
                  "<text x=\"4\" y=\"38\" font-size=\"11\" fill=\"#2ca02c\">success</text>" +
                  "<text x=\"4\" y=\"78\" font-size=\"11\" fill=\"#d62728\">failure</text>";
  for (size_t i = 0; i < x.size(); ++i) {
    const bool ok = mc.trials[i].success;
    const double cx = left + w * (x[i] - lo) / span, cy = (ok ? 34.0 : 74.0) + 6.0 * ((i * 7) % 3) - 6.0;
    s += "<circle cx=\"" + Fmt(cx) + "\" cy=\"" + Fmt(cy) + "\" r=\"3\" fill=\"" + (ok ? "#2ca02c" : "#d62728") +
         "\" fill-opacity=\"0.7\"><title>trial " + std::to_string(i) + ": " + HtmlEscape(mc.trials[i].outcome) + "</title></circle>";
  }
  s += "<text x=\"" + Fmt(left) + "\" y=\"" + Fmt(h + 20) + "\" font-size=\"11\">" + Fmt(lo) + "</text><text x=\"" +
       Fmt(left + w - 40) + "\" y=\"" + Fmt(h + 20) + "\" font-size=\"11\">" + Fmt(hi) + "</text></svg>";
  return s;
}

// The Monte Carlo section: probability, classes, what the failures go with, the worst trial.
std::string Robustness(const ValidationReport& rep, const Eigen::Vector2d& radial_W) {
  if (!rep.monte_carlo_ran) return "";
  const MonteCarloReport& mc = rep.monte_carlo;
  std::string s = "<h2>Robustness under the cell's uncertainty</h2><p id=\"robustness\" data-approved=\"" +
                  std::string(mc.approved ? "true" : "false") + "\">P(success) = <b>" + Fmt(100.0 * mc.success_probability) +
                  " %</b> (95 % interval " + Fmt(100.0 * mc.interval_lo) + "&ndash;" + Fmt(100.0 * mc.interval_hi) + " %) over " +
                  std::to_string(mc.options.trials) + " perturbed executions (uncertainty: " + HtmlEscape(mc.options.uncertainty_source) +
                  ", seed " + std::to_string(mc.options.seed) + "); needed: lower bound &ge; " + Fmt(100.0 * mc.options.min_success) +
                  " % &rarr; <b>" + (mc.approved ? "APPROVED" : "REJECTED") + "</b>.</p><table id=\"mc-outcomes\"><tr><th>outcome</th><th>trials</th></tr>";
  for (const auto& [k, n] : mc.outcomes) s += "<tr><td>" + HtmlEscape(k) + "</td><td>" + std::to_string(n) + "</td></tr>";
  s += "</table><table id=\"mc-influences\"><tr><th>perturbation</th><th>AUC</th><th>p (Bonferroni)</th><th>finding</th></tr>";
  for (size_t i = 0; i < mc.influences.size() && i < 6; ++i) {
    const auto& f = mc.influences[i];
    s += "<tr data-significant=\"" + std::string(f.significant ? "true" : "false") + "\"><td>" + HtmlEscape(f.feature) + "</td><td>" +
         Fmt(f.auc) + "</td><td>" + Fmt(f.p_value) + "</td><td>" + (f.significant ? "<b>" : "") + HtmlEscape(f.sentence) +
         (f.significant ? "</b>" : "") + "</td></tr>";
  }
  s += "</table><div class=\"plots\">";
  // The two most influential perturbations (by feature order of the analysis).
  const auto names = twin::PerturbationFeatures(mc.trials.front().perturbation, radial_W);
  for (size_t i = 0; i < mc.influences.size() && i < 2; ++i)
    for (size_t f = 0; f < names.size(); ++f)
      if (names[f].name == mc.influences[i].feature) s += OutcomeStrip(mc, f, radial_W);
  s += "</div>";
  if (mc.worst_trial >= 0) {
    const auto& w = mc.trials[static_cast<size_t>(mc.worst_trial)];
    s += "<p>Worst trial #" + std::to_string(w.index) + ": " + HtmlEscape(w.outcome) + " &mdash; " + HtmlEscape(w.reason) + ".</p>";
    if (!rep.monte_carlo_worst_mp4.empty())
      s += "<video id=\"worst-video\" controls muted preload=\"metadata\" width=\"640\" src=\"data:video/mp4;base64," +
           Base64(rep.monte_carlo_worst_mp4) + "\"></video>\n";
  }
  return s;
}

}  // namespace

std::string Base64(const std::string& bytes) {
  static const char* k = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::string out;
  out.reserve((bytes.size() + 2) / 3 * 4);
  size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    const unsigned v = (static_cast<unsigned char>(bytes[i]) << 16) | (static_cast<unsigned char>(bytes[i + 1]) << 8) |
                       static_cast<unsigned char>(bytes[i + 2]);
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += k[(v >> 6) & 63];
    out += k[v & 63];
  }
  if (i < bytes.size()) {
    unsigned v = static_cast<unsigned char>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<unsigned char>(bytes[i + 1]) << 8;
    out += k[v >> 18];
    out += k[(v >> 12) & 63];
    out += i + 1 < bytes.size() ? k[(v >> 6) & 63] : '=';
    out += '=';
  }
  return out;
}

ReplayContent ReplayContentFor(const ValidationReport& rep, const twin::Scene& scene, const mjModel& m) {
  ReplayContent c;
  const twin::CellIndex idx = twin::CellIndex::Resolve(m);
  // What happened: the physics run, else the plan itself.
  c.samples = rep.executed.empty() ? PlanAsSamples(rep.plan, scene) : rep.executed;
  c.phases = twin::PlanPhases(m, idx, rep.plan);
  // Gripper events, the closest clearances (environment highlighted), failed checks with a time.
  if (rep.t_close_s >= 0) c.markers.push_back({rep.t_close_s, "close", "gripper closes"});
  if (rep.t_open_s >= 0) c.markers.push_back({rep.t_open_s, "open", "gripper opens"});
  const auto closest = [&](const planner::validation::ClosestApproach& a, const std::string& what) {
    if (a.t_s < 0) return;
    c.markers.push_back({a.t_s, "clearance", "closest " + what + " clearance " + Fmt(a.distance_m * 1000.0, "%.1f") +
                                                 " mm: " + a.where});
  };
  closest(rep.closest_environment, "environment");
  closest(rep.closest_self, "self");
  if (rep.closest_environment.t_s >= 0) {
    const auto& a = rep.closest_environment;
    c.closest = {BodyOfSweepName(m, a.geom_a.empty() ? a.where.substr(0, a.where.find(" vs ")) : a.geom_a),
                 BodyOfSweepName(m, a.geom_b), a.t_s,
                 a.where + ", " + Fmt(a.distance_m * 1000.0, "%.1f") + " mm at t = " + Fmt(a.t_s, "%.2f") + " s"};
  }
  const double t_end = c.samples.empty() ? 0.0 : c.samples.back().t_s;
  for (const auto& check : rep.checks) {
    if (check.skipped || check.passed) continue;
    bool end_marker_placed = false;  // one marker at the end stands for all of a check's untimed violations
    for (const auto& v : check.violations) {
      // Violations without a time of their own (the judge's findings) sit at the end of the run.
      const bool has_time = v.t_peak_s > 0 || v.t_start_s > 0 || v.t_end_s > 0;
      if (!has_time && end_marker_placed) continue;
      c.markers.push_back({has_time ? v.t_peak_s : t_end, "violation", check.title + ": " + v.message});
      end_marker_placed = end_marker_placed || !has_time;
      if (c.markers.size() > 60) break;
    }
    if (check.violations.empty()) c.markers.push_back({t_end, "violation", check.title + ": " + check.summary});
  }
  return c;
}

std::string RenderPreflightHtml(const ValidationReport& rep, const PreflightInfo& info) {
  std::string s = Head(info);
  s += "<h1>" + HtmlEscape(info.title) + "</h1>\n";
  s += Banner(rep.approved, rep.scene_label + ", target obj_" + std::to_string(rep.target_object), rep.reasons);
  s += "<p>Plan <code>" + HtmlEscape(rep.plan_source) + "</code> (" + ToString(rep.format) + ", " +
       std::to_string(rep.plan.size()) + " knots, " + Fmt(rep.plan.back().t_s) + " s) for " + HtmlEscape(rep.scene_label) +
       ", scene model " + HtmlEscape(rep.scene_model_hash) + ". Created " + HtmlEscape(info.created_utc) + ".</p>\n";
  // The 3D replay first: what happened, where the arm came closest, where a check failed.
  if (info.scene) {
    const twin::ModelPtr model = twin::LoadSceneModel(*info.scene, twin::MjcfDir());
    s += ReplayViewerHtml(BuildReplayScene(*model, ReplayContentFor(rep, *info.scene, *model)));
  }
  s += ChecksTable(rep);
  s += Plots(rep);
  s += Media(rep);
  s += Robustness(rep, rep.monte_carlo.radial_W);
  s += StatsTable(&rep, info);
  s += "</body></html>\n";
  return s;
}

std::string RenderNoPlanHtml(const std::string& scene_label, const PreflightInfo& info, const std::string& reason) {
  std::string s = Head(info);
  s += "<h1>" + HtmlEscape(info.title) + "</h1>\n";
  s += Banner(false, scene_label, {"no plan: " + reason});
  s += "<p>The planner found no plan for " + HtmlEscape(scene_label) + "; nothing was validated. Created " +
       HtmlEscape(info.created_utc) + ".</p>\n";
  s += StatsTable(nullptr, info);
  s += "</body></html>\n";
  return s;
}

}  // namespace twinpick::workflows
