#pragma once
// A bounding-volume hierarchy over a world-frame triangle mesh: line crossings (Möller–Trumbore)
// and box-overlap queries for the antipodal sampler. Frame: whatever frame the mesh is in (W).
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/grasp/antipodal_sampler.h"

namespace twinpick::planner::grasp {

// An axis-aligned box [lo, hi] in the mesh frame [m].
struct Aabb {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e300);
  Eigen::Vector3d hi = Eigen::Vector3d::Constant(-1e300);
  void Extend(const Eigen::Vector3d& p) {
    lo = lo.cwiseMin(p);
    hi = hi.cwiseMax(p);
  }
  void Extend(const Aabb& b) {
    lo = lo.cwiseMin(b.lo);
    hi = hi.cwiseMax(b.hi);
  }
  bool Overlaps(const Aabb& b) const {
    return (lo.array() <= b.hi.array()).all() && (b.lo.array() <= hi.array()).all();
  }
};

// One crossing of a line p + s d with triangle `triangle`: s is the signed distance along d [m].
struct LineHit {
  double s_m = 0.0;
  int triangle = -1;
};

class TriangleBvh {
 public:
  // Copies the triangles; faces must index valid vertices (checked by the caller).
  explicit TriangleBvh(const MeshW& mesh);

  // Every crossing of the infinite line p_W + s d_W (d_W unit) with the mesh, sorted by s.
  void IntersectLine(const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W,
                     std::vector<LineHit>* hits) const;

  // Indices of the triangles whose bounding box overlaps `box` (appended to *out).
  void QueryAabb(const Aabb& box, std::vector<int>* out) const;

  int num_triangles() const { return static_cast<int>(a_.size()); }
  const Eigen::Vector3d& a(int t) const { return a_[t]; }
  const Eigen::Vector3d& b(int t) const { return b_[t]; }
  const Eigen::Vector3d& c(int t) const { return c_[t]; }
  // Unit outward normal of triangle t (right-hand rule on its face order); zero if degenerate.
  const Eigen::Vector3d& normal(int t) const { return n_[t]; }
  double area_m2(int t) const { return area_[t]; }
  const Aabb& bounds() const { return nodes_.front().box; }

 private:
  struct Node {
    Aabb box;
    int left = -1;   // child node index; -1 for a leaf
    int right = -1;
    int first = 0;   // leaf: first entry in order_
    int count = 0;   // leaf: number of triangles
  };
  int Build(int first, int count);

  std::vector<Eigen::Vector3d> a_, b_, c_, n_;
  std::vector<double> area_;
  std::vector<Aabb> tri_box_;
  std::vector<int> order_;  // triangle indices, grouped by leaf
  std::vector<Node> nodes_;
};

}  // namespace twinpick::planner::grasp
