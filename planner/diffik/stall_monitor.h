#pragma once
// Whether an iterative solve still makes progress: stalled when its merit (position error +
// 0.1 m/rad x rotation error) has not dropped by 1 % within `window` iterations (a joint or
// collision limit holds it). Shared by SolvePoseIk, SolvePickPlace and the denoising polish.
#include <limits>

namespace twinpick::planner::diffik {

class StallMonitor {
 public:
  // Without a start: the first Stalled call records it.
  explicit StallMonitor(int window) : window_(window) {}
  StallMonitor(int window, double position_m, double rotation_rad)
      : window_(window), best_(Merit(position_m, rotation_rad)) {}
  // Records the errors after iteration `iteration`; true when the run has stalled.
  bool Stalled(int iteration, double position_m, double rotation_rad) {
    const double merit = Merit(position_m, rotation_rad);
    if (merit < 0.99 * best_) {
      best_ = merit;
      best_iteration_ = iteration;
      return false;
    }
    return iteration - best_iteration_ >= window_;
  }

 private:
  static double Merit(double position_m, double rotation_rad) { return position_m + 0.1 * rotation_rad; }
  int window_;
  double best_ = std::numeric_limits<double>::infinity();
  int best_iteration_ = 0;
};

}  // namespace twinpick::planner::diffik
