#include "workflows/validation/validation_report.h"

#include <cmath>

#include "twin/atomic_file.h"

namespace twinpick::workflows {
namespace {

const char* Status(const planner::validation::CheckResult& c) { return c.skipped ? "SKIP" : c.passed ? "PASS" : "FAIL"; }

// JSON cannot hold NaN/Inf: such a value (never expected) becomes null.
nlohmann::json Number(double x) { return std::isfinite(x) ? nlohmann::json(x) : nlohmann::json(nullptr); }

}  // namespace

const char* VerdictWord(const ValidationReport& report) { return report.approved ? "approved" : "rejected"; }

void PrintValidationReport(const ValidationReport& report, std::ostream& out, int max_violations) {
  out << "Plan " << report.plan_source << " (" << ToString(report.format) << ", " << report.plan.size() << " knots, "
      << report.plan.back().t_s << " s) for " << report.scene_label << ", target obj_" << report.target_object << "\n";
  for (const auto& c : report.checks) {
    out << "  [" << Status(c) << "] " << c.title << ": " << c.summary << "\n";
    if (c.skipped || c.passed) continue;
    for (int i = 0; i < static_cast<int>(c.violations.size()) && i < max_violations; ++i)
      out << "         - " << c.violations[i].message << "\n";
    if (c.violation_count > max_violations)
      out << "         ... " << c.violation_count - max_violations << " more\n";
  }
  out << (report.approved ? "VERDICT: APPROVED" : "VERDICT: REJECTED") << "\n";
  for (const auto& r : report.reasons) out << "  reason: " << r << "\n";
  if (!report.run_dir.empty()) out << "  physics run directory: " << report.run_dir << "\n";
  if (report.monte_carlo_ran) out << MonteCarloText(report.monte_carlo);
}

nlohmann::json ValidationReportToJson(const ValidationReport& report) {
  nlohmann::json j;
  j["schema"] = kValidationSchemaName;
  j["version"] = kValidationSchemaVersion;
  j["plan"] = {{"source", report.plan_source},
               {"format", ToString(report.format)},
               {"knots", report.plan.size()},
               {"duration_s", report.plan.back().t_s},
               {"planner", report.plan_meta.planner},
               {"world", report.plan_meta.world},
               {"model_hash", report.plan_meta.model_hash}};
  j["scene"] = {{"label", report.scene_label}, {"model_hash", report.scene_model_hash},
                {"target_object", report.target_object}};
  j["verdict"] = VerdictWord(report);
  j["reasons"] = report.reasons;
  nlohmann::json checks = nlohmann::json::array();
  for (const auto& c : report.checks) {
    nlohmann::json cj = {{"id", c.id},           {"title", c.title},
                         {"status", Status(c)},  {"summary", c.summary},
                         {"limit_source", c.limit_source}, {"violation_count", c.violation_count}};
    nlohmann::json vs = nlohmann::json::array();
    for (const auto& v : c.violations)
      vs.push_back({{"where", v.where},
                    {"t_start_s", Number(v.t_start_s)},
                    {"t_end_s", Number(v.t_end_s)},
                    {"t_peak_s", Number(v.t_peak_s)},
                    {"value", Number(v.value)},
                    {"limit", Number(v.limit)},
                    {"excess", Number(v.excess)},
                    {"unit", v.unit},
                    {"message", v.message}});
    cj["violations"] = vs;
    checks.push_back(cj);
  }
  j["checks"] = checks;
  if (report.physics_ran)
    j["physics"] = {{"success", report.verdict.success},
                    {"reason", report.verdict.reason},
                    {"tilt_deg", Number(report.verdict.tilt_deg)},
                    {"place_error_m", Number(report.verdict.place_error_m)},
                    {"findings", report.verdict.findings},
                    {"run_dir", report.run_dir}};
  if (report.physics_ran && report.verdict.tracking.measured)
    j["physics"]["tracking"] = {{"max_rad", Number(report.verdict.tracking.max_rad)},
                                {"median_rad", Number(report.verdict.tracking.median_rad)},
                                {"p95_rad", Number(report.verdict.tracking.p95_rad)},
                                {"worst_joint", report.verdict.tracking.worst_joint},
                                {"t_at_max_s", Number(report.verdict.tracking.t_at_max_s)}};
  if (report.monte_carlo_ran) j["monte_carlo"] = ToJson(report.monte_carlo);
  nlohmann::json t = nlohmann::json::object();
  for (const auto& [k, v] : report.timings_s) t[k] = Number(v);
  j["timings_s"] = t;
  return j;
}

void WriteValidationReportJson(const ValidationReport& report, const std::string& path) {
  twin::WriteFileAtomic(path, ValidationReportToJson(report).dump(2) + "\n");
}

}  // namespace twinpick::workflows
