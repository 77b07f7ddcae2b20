// The carried object's collision capsule from points of its shape (issue 10; the oracle's
// ground-truth mesh since issue 11).
#include <cmath>

#include "planner/motion/pick_place_motion.h"

namespace twinpick::planner::motion {

CarriedCapsule BoundingCapsule_T(const std::vector<Eigen::Vector3d>& points_W, const Eigen::Isometry3d& X_WH,
                                 double grow_m) {
  CarriedCapsule cap;
  if (points_W.empty()) return cap;
  // The points' box in the TCP frame, grown by grow_m.
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (const Eigen::Vector3d& p_W : points_W) {
    const Eigen::Vector3d p = X_HW * p_W;
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  lo.array() -= grow_m;
  hi.array() += grow_m;
  const Eigen::Vector3d centre = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
  // One capsule along the longest side, its radius covering the box's cross-section.
  int a = 0;
  for (int k = 1; k < 3; ++k)
    if (half[k] > half[a]) a = k;
  const int b = (a + 1) % 3, c = (a + 2) % 3;
  cap.radius_m = std::hypot(half[b], half[c]);
  Eigen::Vector3d axis = Eigen::Vector3d::Zero();
  axis[a] = half[a];
  cap.a_T_m = centre - axis;
  cap.b_T_m = centre + axis;
  return cap;
}

}  // namespace twinpick::planner::motion
