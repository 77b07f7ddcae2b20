#pragma once
// The validation report as text for the operator and as JSON (schema "twinpick.validation" v1,
// docs/validation.md).
#include <ostream>
#include <string>

#include <nlohmann/json.hpp>

#include "workflows/validation/validation_pipeline.h"

namespace twinpick::workflows {

inline constexpr const char* kValidationSchemaName = "twinpick.validation";
inline constexpr int kValidationSchemaVersion = 1;

// One line per check ([PASS]/[FAIL]/[SKIP] title: summary), up to max_violations violations
// under each failed one, then "VERDICT: APPROVED" or "VERDICT: REJECTED" with the reasons.
void PrintValidationReport(const ValidationReport& report, std::ostream& out, int max_violations = 5);

// Checks, verdict, physics outcome and timings (no plot series, no video).
nlohmann::json ValidationReportToJson(const ValidationReport& report);

// Atomic write of ValidationReportToJson (twin/atomic_file.h); std::runtime_error on I/O failure.
void WriteValidationReportJson(const ValidationReport& report, const std::string& path);

// "approved" or "rejected".
const char* VerdictWord(const ValidationReport& report);

}  // namespace twinpick::workflows
