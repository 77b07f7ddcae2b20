#include "planner/validation/check_result.h"

#include <algorithm>
#include <cstdio>

namespace twinpick::planner::validation {

void EpisodeCollector::Add(const std::string& where, double t_s, double value, double limit, double excess) {
  auto it = open_.find(where);
  if (it == open_.end()) {
    Violation v;
    v.where = where;
    v.t_start_s = v.t_end_s = v.t_peak_s = t_s;
    v.value = value;
    v.limit = limit;
    v.excess = excess;
    v.unit = unit_;
    open_.emplace(where, v);
    return;
  }
  Violation& v = it->second;
  v.t_end_s = t_s;
  if (excess > v.excess) {
    v.excess = excess;
    v.value = value;
    v.limit = limit;
    v.t_peak_s = t_s;
  }
}

void EpisodeCollector::Gap(const std::string& where) {
  auto it = open_.find(where);
  if (it == open_.end()) return;
  closed_.push_back(it->second);
  open_.erase(it);
}

std::vector<Violation> EpisodeCollector::Finish(int* total_count, std::string (*describe)(const Violation&)) {
  for (auto& [k, v] : open_) closed_.push_back(v);
  open_.clear();
  std::stable_sort(closed_.begin(), closed_.end(), [](const Violation& a, const Violation& b) { return a.excess > b.excess; });
  if (total_count) *total_count = static_cast<int>(closed_.size());
  if (closed_.size() > static_cast<size_t>(kMaxViolationsKept)) closed_.resize(kMaxViolationsKept);
  for (auto& v : closed_) v.message = describe(v);
  std::vector<Violation> out;
  out.swap(closed_);
  return out;
}

std::string Num(double x) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.4g", x);
  return buf;
}

}  // namespace twinpick::planner::validation
