#include "planner/grasp/mesh_bvh.h"

#include <algorithm>
#include <cmath>

namespace twinpick::planner::grasp {
namespace {

constexpr int kLeafSize = 4;
constexpr double kBaryEps = 1e-9;  // barycentric tolerance: a line through an edge hits both sides

// True when the infinite line p + s d meets the box.
bool LineMeetsBox(const Aabb& box, const Eigen::Vector3d& p, const Eigen::Vector3d& d) {
  double s_lo = -1e300, s_hi = 1e300;
  for (int k = 0; k < 3; ++k) {
    if (std::abs(d[k]) < 1e-15) {
      if (p[k] < box.lo[k] || p[k] > box.hi[k]) return false;
      continue;
    }
    double s0 = (box.lo[k] - p[k]) / d[k];
    double s1 = (box.hi[k] - p[k]) / d[k];
    if (s0 > s1) std::swap(s0, s1);
    s_lo = std::max(s_lo, s0);
    s_hi = std::min(s_hi, s1);
    if (s_lo > s_hi) return false;
  }
  return true;
}

}  // namespace

TriangleBvh::TriangleBvh(const MeshW& mesh) {
  // Per-triangle corners, normals, areas and boxes.
  const int n = static_cast<int>(mesh.faces.size());
  a_.resize(n);
  b_.resize(n);
  c_.resize(n);
  n_.resize(n);
  area_.resize(n);
  tri_box_.resize(n);
  order_.resize(n);
  for (int t = 0; t < n; ++t) {
    const Eigen::Vector3i& f = mesh.faces[t];
    a_[t] = mesh.vertices_W[f[0]];
    b_[t] = mesh.vertices_W[f[1]];
    c_[t] = mesh.vertices_W[f[2]];
    const Eigen::Vector3d cross = (b_[t] - a_[t]).cross(c_[t] - a_[t]);
    const double norm = cross.norm();
    area_[t] = 0.5 * norm;
    n_[t] = norm > 0.0 ? Eigen::Vector3d(cross / norm) : Eigen::Vector3d::Zero();
    tri_box_[t].Extend(a_[t]);
    tri_box_[t].Extend(b_[t]);
    tri_box_[t].Extend(c_[t]);
    order_[t] = t;
  }
  // Tree: median splits on the longest axis of the centroid bounds.
  nodes_.reserve(2 * std::max(1, n / kLeafSize) + 1);
  Build(0, n);
}

int TriangleBvh::Build(int first, int count) {
  const int index = static_cast<int>(nodes_.size());
  nodes_.emplace_back();
  Aabb box, centroids;
  for (int i = first; i < first + count; ++i) {
    const int t = order_[i];
    box.Extend(tri_box_[t]);
    centroids.Extend((a_[t] + b_[t] + c_[t]) / 3.0);
  }
  nodes_[index].box = box;
  if (count <= kLeafSize) {
    nodes_[index].first = first;
    nodes_[index].count = count;
    return index;
  }
  int axis = 0;
  (centroids.hi - centroids.lo).maxCoeff(&axis);
  const int half = count / 2;
  std::nth_element(order_.begin() + first, order_.begin() + first + half,
                   order_.begin() + first + count, [&](int l, int r) {
                     const double cl = a_[l][axis] + b_[l][axis] + c_[l][axis];
                     const double cr = a_[r][axis] + b_[r][axis] + c_[r][axis];
                     return cl < cr || (cl == cr && l < r);
                   });
  const int left = Build(first, half);
  const int right = Build(first + half, count - half);
  nodes_[index].left = left;
  nodes_[index].right = right;
  return index;
}

void TriangleBvh::IntersectLine(const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W,
                                std::vector<LineHit>* hits) const {
  hits->clear();
  if (a_.empty()) return;
  // Depth-first walk over the boxes the line meets; Möller–Trumbore with an unbounded s.
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!LineMeetsBox(node.box, p_W, d_W)) continue;
    if (node.left >= 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      const int t = order_[i];
      const Eigen::Vector3d e1 = b_[t] - a_[t];
      const Eigen::Vector3d e2 = c_[t] - a_[t];
      const Eigen::Vector3d pvec = d_W.cross(e2);
      const double det = e1.dot(pvec);
      if (std::abs(det) < 1e-18) continue;  // line parallel to the triangle's plane
      const double inv = 1.0 / det;
      const Eigen::Vector3d tvec = p_W - a_[t];
      const double u = tvec.dot(pvec) * inv;
      if (u < -kBaryEps || u > 1.0 + kBaryEps) continue;
      const Eigen::Vector3d qvec = tvec.cross(e1);
      const double v = d_W.dot(qvec) * inv;
      if (v < -kBaryEps || u + v > 1.0 + kBaryEps) continue;
      hits->push_back({e2.dot(qvec) * inv, t});
    }
  }
  std::sort(hits->begin(), hits->end(), [](const LineHit& l, const LineHit& r) {
    return l.s_m < r.s_m || (l.s_m == r.s_m && l.triangle < r.triangle);
  });
}

void TriangleBvh::QueryAabb(const Aabb& box, std::vector<int>* out) const {
  if (a_.empty()) return;
  int stack[128];
  int top = 0;
  stack[top++] = 0;
  while (top > 0) {
    const Node& node = nodes_[stack[--top]];
    if (!node.box.Overlaps(box)) continue;
    if (node.left >= 0) {
      stack[top++] = node.left;
      stack[top++] = node.right;
      continue;
    }
    for (int i = node.first; i < node.first + node.count; ++i) {
      if (tri_box_[order_[i]].Overlaps(box)) out->push_back(order_[i]);
    }
  }
}

}  // namespace twinpick::planner::grasp
