#include "planner/grasp/box_triangle.h"

#include <algorithm>
#include <cmath>

namespace twinpick::planner::grasp {
namespace {

// True when `axis` separates the triangle from the box (projections do not overlap).
bool Separates(const Eigen::Vector3d& axis, const Eigen::Vector3d& half,
               const Eigen::Vector3d& v0, const Eigen::Vector3d& v1, const Eigen::Vector3d& v2) {
  const double p0 = axis.dot(v0), p1 = axis.dot(v1), p2 = axis.dot(v2);
  const double radius = half.x() * std::abs(axis.x()) + half.y() * std::abs(axis.y()) +
                        half.z() * std::abs(axis.z());
  return std::min({p0, p1, p2}) > radius || std::max({p0, p1, p2}) < -radius;
}

}  // namespace

bool TriangleOverlapsCentredBox(const Eigen::Vector3d& half_B, const Eigen::Vector3d& v0_B,
                                const Eigen::Vector3d& v1_B, const Eigen::Vector3d& v2_B) {
  // Box face normals: the triangle's bounding box against the box.
  for (int k = 0; k < 3; ++k) {
    if (std::min({v0_B[k], v1_B[k], v2_B[k]}) > half_B[k]) return false;
    if (std::max({v0_B[k], v1_B[k], v2_B[k]}) < -half_B[k]) return false;
  }
  // Triangle normal.
  const Eigen::Vector3d e0 = v1_B - v0_B, e1 = v2_B - v1_B, e2 = v0_B - v2_B;
  const Eigen::Vector3d normal = e0.cross(-e2);
  if (normal.squaredNorm() > 0.0 && Separates(normal, half_B, v0_B, v1_B, v2_B)) return false;
  // Edge x box-axis cross products (a zero axis never separates).
  const Eigen::Vector3d edges[3] = {e0, e1, e2};
  for (const Eigen::Vector3d& e : edges) {
    for (int k = 0; k < 3; ++k) {
      const Eigen::Vector3d axis = e.cross(Eigen::Vector3d::Unit(k));
      if (axis.squaredNorm() < 1e-30) continue;
      if (Separates(axis, half_B, v0_B, v1_B, v2_B)) return false;
    }
  }
  return true;
}

}  // namespace twinpick::planner::grasp
