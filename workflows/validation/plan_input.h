#pragma once
// Loading a plan for offline validation from either documented format, detected from the
// content: the trajectory-log JSON (schema "twinpick.log" v1, docs/log_schema.md) or the CSV
// joint trajectory (header t_s,q1_rad..q7_rad,gripper; docs/validation.md). Strict: every
// problem is a twinpick::InputError naming the file, the line/field and the allowed range.
#include <string>

#include "twin/trajectory_log.h"

namespace twinpick::workflows {

enum class PlanFormat { kLogJson, kCsv };
const char* ToString(PlanFormat format);  // "json", "csv"

struct PlanInput {
  twin::TrajectoryLog plan;  // a CSV plan has empty metadata (no model hash, target from the scene)
  PlanFormat format = PlanFormat::kLogJson;
  std::string source;        // the file name, for messages
};

inline constexpr std::size_t kMaxPlanFileBytes = 256u << 20;  // 256 MiB

// '{' as the first non-blank character (after an optional UTF-8 BOM): JSON; "t_s" at the
// start: CSV. Anything else: InputError naming source.
PlanFormat DetectPlanFormat(const std::string& text, const std::string& source);

// Parse text in the given format, then the structural checks every plan must pass before
// its limits are judged: >= 2 knots, finite values, first time >= 0, strictly increasing
// times, duration <= 600 s, gripper in [0, 1] (ValidatePlan without position limits: a
// position outside the joint range is a rejection, not bad input). Throws InputError only.
PlanInput ParsePlanText(const std::string& text, PlanFormat format, const std::string& source);
PlanInput ParsePlanText(const std::string& text, const std::string& source);  // detects the format

// Read the file (at most kMaxPlanFileBytes) and ParsePlanText it.
PlanInput LoadPlanFile(const std::string& path);

}  // namespace twinpick::workflows
