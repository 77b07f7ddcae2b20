#pragma once
// A 40^3 TSDF grid with a sphere-like blob on the table (scene) or its half (target): a fixed
// network input for the learning tests and benchmarks.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "planner/perception/tsdf.h"

namespace twinpick::planner::testing {

inline perception::TsdfGrid BlobGrid(bool half) {
  perception::TsdfGrid g;
  g.origin_W_m = Eigen::Vector3d(0.35, -0.15, 0.0);
  g.values.resize(40 * 40 * 40);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) {
        const double r = std::sqrt((i - 20.0) * (i - 20.0) + (j - 20.0) * (j - 20.0) + (k - 8.0) * (k - 8.0));
        double v = std::clamp((r - 6.0) / 4.0, -1.0, 1.0);
        if (half && i < 20) v = 1.0;
        g.values[g.Index(i, j, k)] = static_cast<float>(v);
      }
  return g;
}

}  // namespace twinpick::planner::testing
