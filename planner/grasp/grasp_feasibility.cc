#include "planner/grasp/grasp_feasibility.h"

#include "planner/grasp/box_triangle.h"

namespace twinpick::planner::grasp {

bool HandBoxesHitMesh(const TriangleBvh& mesh, const std::array<HandBox, 3>& boxes,
                      const Eigen::Isometry3d& X_WH, std::vector<int>* scratch) {
  const Eigen::Matrix3d& R_WH = X_WH.linear();
  for (const HandBox& box : boxes) {
    // Broad phase: the box's world AABB against the tree.
    const Eigen::Vector3d centre_W = X_WH * box.centre_H;
    const Eigen::Vector3d reach_W = R_WH.cwiseAbs() * box.half_H;
    Aabb query;
    query.lo = centre_W - reach_W;
    query.hi = centre_W + reach_W;
    scratch->clear();
    mesh.QueryAabb(query, scratch);
    // Narrow phase: exact triangle-box test in the box frame.
    for (int t : *scratch) {
      const Eigen::Vector3d v0 = R_WH.transpose() * (mesh.a(t) - centre_W);
      const Eigen::Vector3d v1 = R_WH.transpose() * (mesh.b(t) - centre_W);
      const Eigen::Vector3d v2 = R_WH.transpose() * (mesh.c(t) - centre_W);
      if (TriangleOverlapsCentredBox(box.half_H, v0, v1, v2)) return true;
    }
  }
  return false;
}

double PadSupportFraction(const TriangleBvh& mesh, const Eigen::Isometry3d& X_WH, double width_m,
                          const GripperGeometry& gripper, double slack_m, double tolerance_m,
                          std::vector<LineHit>* scratch) {
  const Eigen::Vector3d x_W = X_WH.linear().col(0);
  const Eigen::Vector3d y_W = X_WH.linear().col(1);
  const Eigen::Vector3d z_W = X_WH.linear().col(2);
  const double half = 0.5 * width_m;
  int supported = 0;
  // 3 x 3 probe lines along y through the pad area; each line scores both pads.
  for (int i = -1; i <= 1; ++i) {
    for (int k = -1; k <= 1; ++k) {
      const Eigen::Vector3d p_W = X_WH.translation() + 0.35 * i * gripper.pad_width_m * x_W +
                                  0.35 * k * gripper.pad_length_m * z_W;
      mesh.IntersectLine(p_W, y_W, scratch);
      if (scratch->empty()) continue;
      const double s_neg = scratch->front().s_m, s_pos = scratch->back().s_m;
      if (s_pos <= half + slack_m + tolerance_m && s_pos >= half - tolerance_m) ++supported;
      if (s_neg >= -half - slack_m - tolerance_m && s_neg <= -half + tolerance_m) ++supported;
    }
  }
  return supported / 18.0;
}

}  // namespace twinpick::planner::grasp
