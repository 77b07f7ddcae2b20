#pragma once
// The outcome of one offline plan check: passed or not, and every violation as an episode
// (a contiguous run of violating samples of one joint or one body pair) with where, when and
// by how much. Shared by the limit, collision and gripper checks (docs/validation.md).
#include <map>
#include <string>
#include <vector>

namespace twinpick::planner::validation {

// One violation episode: the samples of `where` that broke the limit back to back.
struct Violation {
  std::string where;      // e.g. "panda_joint2", "panda_link5_c0 vs table_top", "gripper"
  double t_start_s = 0.0; // first violating sample
  double t_end_s = 0.0;   // last violating sample
  double t_peak_s = 0.0;  // the worst sample
  double value = 0.0;     // the worst value (same unit as limit)
  double limit = 0.0;     // the limit it is compared with
  double excess = 0.0;    // how far past the limit (>= 0, same unit)
  std::string unit;       // "rad", "rad/s", "rad/s^2", "rad/s^3", "m"
  std::string message;    // one line for the operator
};

struct CheckResult {
  std::string id;          // stable key: "position", "velocity", "acceleration", "jerk", "environment", "self", "gripper", "scene", "physics"
  std::string title;       // human-readable name
  bool passed = true;
  bool skipped = false;    // not run (summary says why); a skipped check neither passes nor rejects
  std::string summary;     // one line: the worst case or "ok, peak ..."
  std::string limit_source;// where the limits come from
  std::vector<Violation> violations;  // worst first, at most kMaxViolationsKept
  int violation_count = 0; // all episodes, also those not kept
};

inline constexpr int kMaxViolationsKept = 50;

// Builds episodes from samples in time order: Add(key, t, value, limit) for each sample that
// violates (excess > 0), Gap(key) when a sample of key is inside the limit again.
class EpisodeCollector {
 public:
  EpisodeCollector(std::string unit) : unit_(std::move(unit)) {}
  void Add(const std::string& where, double t_s, double value, double limit, double excess);
  void Gap(const std::string& where);
  // Close every open episode; sort worst (largest excess) first; keep kMaxViolationsKept.
  // describe(v) writes each violation's message.
  std::vector<Violation> Finish(int* total_count, std::string (*describe)(const Violation&));

 private:
  std::string unit_;
  std::map<std::string, Violation> open_;
  std::vector<Violation> closed_;
};

// Shortest readable form of a number (up to 4 significant digits) for messages.
std::string Num(double x);

}  // namespace twinpick::planner::validation
