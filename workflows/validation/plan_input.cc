#include "workflows/validation/plan_input.h"

#include <array>
#include <fstream>
#include <limits>
#include <sstream>

#include <nlohmann/json.hpp>

#include "common/input_error.h"
#include "twin/plan_validation.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::workflows {

const char* ToString(PlanFormat format) { return format == PlanFormat::kCsv ? "csv" : "json"; }

PlanFormat DetectPlanFormat(const std::string& text, const std::string& source) {
  size_t i = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
  while (i < text.size() && (text[i] == ' ' || text[i] == '\t' || text[i] == '\r' || text[i] == '\n')) ++i;
  if (i < text.size() && text[i] == '{') return PlanFormat::kLogJson;
  if (text.compare(i, 3, "t_s") == 0) return PlanFormat::kCsv;
  if (i == text.size()) throw twinpick::InputError(source, "", "the plan file is empty");
  throw twinpick::InputError(source, "",
                         "unrecognised plan format: expected trajectory-log JSON (starting with '{', "
                         "docs/log_schema.md) or a CSV joint trajectory with the header "
                         "t_s,q1_rad,...,q7_rad,gripper (docs/validation.md)");
}

PlanInput ParsePlanText(const std::string& text, PlanFormat format, const std::string& source) {
  PlanInput in;
  in.format = format;
  in.source = source;
  if (format == PlanFormat::kLogJson) {
    nlohmann::json j;
    try {
      j = nlohmann::json::parse(text);
    } catch (const nlohmann::json::exception& e) {
      throw twinpick::InputError(source, "", std::string("not valid JSON: ") + e.what());
    }
    try {
      in.plan = twin::LogFromJson(j, source);
    } catch (const nlohmann::json::exception& e) {
      // The reader reports its own errors as InputError; anything else from the JSON library is bad input too.
      throw twinpick::InputError(source, "", std::string("malformed trajectory log: ") + e.what());
    }
  } else {
    const size_t bom = text.compare(0, 3, "\xEF\xBB\xBF") == 0 ? 3 : 0;
    in.plan.planned = twin::PlannedFromCsv(text.substr(bom), source);
  }
  // Structure only: limits at +-infinity never fire, so positions are judged by the checks.
  constexpr double kInf = std::numeric_limits<double>::infinity();
  std::array<double, 7> lo, hi;
  lo.fill(-kInf);
  hi.fill(kInf);
  twin::ValidatePlan(in.plan.planned, lo, hi, source);
  return in;
}

PlanInput ParsePlanText(const std::string& text, const std::string& source) {
  return ParsePlanText(text, DetectPlanFormat(text, source), source);
}

PlanInput LoadPlanFile(const std::string& path) {
  std::ifstream f(path, std::ios::binary);
  if (!f) throw twinpick::InputError(path, "", "cannot open the plan file");
  f.seekg(0, std::ios::end);
  const std::streamoff size = f.tellg();
  if (size < 0) throw twinpick::InputError(path, "", "cannot read the plan file (not a regular file?)");
  if (static_cast<unsigned long long>(size) > kMaxPlanFileBytes)
    throw twinpick::InputError(path, "", "plan file of " + std::to_string(size) + " bytes is larger than the 256 MiB allowed");
  f.seekg(0);
  std::ostringstream ss;
  ss << f.rdbuf();
  if (!f && !f.eof()) throw twinpick::InputError(path, "", "cannot read the plan file");
  return ParsePlanText(ss.str(), path);
}

}  // namespace twinpick::workflows
