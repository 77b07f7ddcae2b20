#pragma once
// Reading and writing the trajectory log (schema "twinpick.log", version 1; docs/log_schema.md):
// JSON for the whole log, CSV for the executed and planned parts.
#include <string>

#include <nlohmann/json.hpp>

#include "twin/trajectory_log.h"

namespace twinpick::twin {

// The log as JSON. Doubles are written in nlohmann's shortest round-trip form, so reading the
// text back gives bit-identical values. Throws std::runtime_error naming the field (e.g.
// "executed[4].qd_rad_s[2]") when a double is NaN or infinite: JSON cannot hold them and a
// valid log never contains them.
nlohmann::json LogToJson(const TrajectoryLog& log);

// Strict reading; source names the file in errors. Throws InputError(source, field, ...) when:
// "schema" is not "twinpick.log"; "version" is not 1; a required field is missing or has the
// wrong type; an unknown field is present; an array has the wrong length (q_rad: 7, p_m: 3,
// quat_wxyz: 4); a number is not finite or out of its integer range; a count is negative; or
// executed samples disagree on the number of object poses. Required: schema, version, meta,
// planned, and every field inside each object; "executed", "contacts" and "verdict" may be
// omitted (a plan file), meaning empty / not evaluated. The plan's semantics (time order,
// joint limits) are checked separately by ValidatePlan (twin/plan_validation.h).
TrajectoryLog LogFromJson(const nlohmann::json& j, const std::string& source);

// Write the log as indented JSON to path atomically (twin/atomic_file.h). Throws
// std::runtime_error naming path (and the field) on NaN/Inf or an I/O failure.
void WriteLogJson(const TrajectoryLog& log, const std::string& path);

// Read and check a log file. Throws InputError(path, ...) when the file cannot be read, is not
// JSON, or fails LogFromJson's checks.
TrajectoryLog ReadLogJson(const std::string& path);

// The executed samples as CSV, one row per sample, header:
//   t_s,q1_rad..q7_rad,qd1_rad_s..qd7_rad_s,gripper_cmd,gripper_opening_m,
//   tcp_x_m,tcp_y_m,tcp_z_m,tcp_qw,tcp_qx,tcp_qy,tcp_qz,
//   then per object i (0-based): obj<i>_x_m,obj<i>_y_m,obj<i>_z_m,obj<i>_qw,obj<i>_qx,obj<i>_qy,obj<i>_qz
// Numbers in shortest round-trip form, '\n' line ends. Throws std::runtime_error when the
// samples disagree on the number of objects.
std::string ExecutedToCsv(const TrajectoryLog& log);

// The planned trajectory as CSV, header t_s,q1_rad..q7_rad,gripper.
std::string PlannedToCsv(const JointTrajectory& plan);

// Strict parse of PlannedToCsv's format: the header must match exactly; every row has exactly
// 9 finite numbers (surrounding spaces allowed, CRLF accepted); a final empty line is allowed,
// other empty lines are not. Throws InputError(source, "line <n>, column <c> (<name>)", ...).
// Time order and limits are ValidatePlan's job.
JointTrajectory PlannedFromCsv(const std::string& text, const std::string& source);

}  // namespace twinpick::twin
