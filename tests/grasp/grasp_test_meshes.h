#pragma once
// Test meshes (closed, outward-oriented, world frame, resting on z = 0) and independent
// geometric checks for the grasp sampler's tests.
#include <algorithm>
#include <array>
#include <cmath>
#include <random>
#include <vector>

#include <Eigen/Geometry>

#include "planner/grasp/antipodal_sampler.h"

namespace twinpick::planner::grasp::testing {

// A closed frustum along z: radius r0 at z0, r1 at z1, `facets` sides, centred on (cx, cy).
inline MeshW Frustum(double r0, double r1, double z0, double z1, int facets, double cx = 0.0,
                     double cy = 0.0) {
  MeshW mesh;
  for (int ring = 0; ring < 2; ++ring) {
    const double r = ring == 0 ? r0 : r1, z = ring == 0 ? z0 : z1;
    for (int i = 0; i < facets; ++i) {
      const double a = 2.0 * M_PI * i / facets;
      mesh.vertices_W.emplace_back(cx + r * std::cos(a), cy + r * std::sin(a), z);
    }
  }
  const int bottom = static_cast<int>(mesh.vertices_W.size());
  mesh.vertices_W.emplace_back(cx, cy, z0);
  mesh.vertices_W.emplace_back(cx, cy, z1);
  const int top = bottom + 1;
  for (int i = 0; i < facets; ++i) {
    const int j = (i + 1) % facets;
    mesh.faces.emplace_back(i, j, facets + j);  // side, counter-clockwise seen from outside
    mesh.faces.emplace_back(i, facets + j, facets + i);
    mesh.faces.emplace_back(bottom, j, i);      // bottom cap faces -z
    mesh.faces.emplace_back(top, facets + i, facets + j);
  }
  return mesh;
}

inline MeshW Cylinder(double radius, double height, int facets = 48) {
  return Frustum(radius, radius, 0.0, height, facets);
}

// An axis-aligned box [lo, hi].
inline MeshW Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi) {
  MeshW mesh;
  for (int i = 0; i < 8; ++i) {
    mesh.vertices_W.emplace_back((i & 1) ? hi.x() : lo.x(), (i & 2) ? hi.y() : lo.y(),
                                 (i & 4) ? hi.z() : lo.z());
  }
  const int quads[6][4] = {{0, 2, 3, 1}, {4, 5, 7, 6}, {0, 1, 5, 4},
                           {2, 6, 7, 3}, {0, 4, 6, 2}, {1, 3, 7, 5}};
  for (const auto& q : quads) {
    mesh.faces.emplace_back(q[0], q[1], q[2]);
    mesh.faces.emplace_back(q[0], q[2], q[3]);
  }
  return mesh;
}

// Concatenation of closed meshes (overlapping components allowed, as in the catalog's mug).
inline MeshW Merge(const MeshW& a, const MeshW& b) {
  MeshW out = a;
  const int base = static_cast<int>(a.vertices_W.size());
  out.vertices_W.insert(out.vertices_W.end(), b.vertices_W.begin(), b.vertices_W.end());
  for (const auto& f : b.faces) out.faces.emplace_back(f + Eigen::Vector3i::Constant(base));
  return out;
}

// Volume centroid by the divergence theorem (closed, outward-oriented mesh).
inline Eigen::Vector3d VolumeCentroid(const MeshW& mesh) {
  double volume = 0.0;
  Eigen::Vector3d moment = Eigen::Vector3d::Zero();
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices_W[f[0]];
    const Eigen::Vector3d& b = mesh.vertices_W[f[1]];
    const Eigen::Vector3d& c = mesh.vertices_W[f[2]];
    const double v = a.dot(b.cross(c)) / 6.0;
    volume += v;
    moment += v * (a + b + c) / 4.0;
  }
  return moment / volume;
}

// True when p lies within tol_m of triangle t's plane and its projection inside the triangle.
inline bool InTriangle(const MeshW& mesh, int t, const Eigen::Vector3d& p, double tol_m) {
  const Eigen::Vector3d& a = mesh.vertices_W[mesh.faces[t][0]];
  const Eigen::Vector3d& b = mesh.vertices_W[mesh.faces[t][1]];
  const Eigen::Vector3d& c = mesh.vertices_W[mesh.faces[t][2]];
  const Eigen::Vector3d n = (b - a).cross(c - a);
  if (n.norm() == 0.0) return false;
  const Eigen::Vector3d u = n.normalized();
  if (std::abs(u.dot(p - a)) > tol_m) return false;
  // Barycentric coordinates of the projection.
  const Eigen::Vector3d q = p - u.dot(p - a) * u;
  const double area = n.norm();
  const double wa = (b - q).cross(c - q).dot(u) / area;
  const double wb = (c - q).cross(a - q).dot(u) / area;
  const double wc = 1.0 - wa - wb;
  const double eps = 1e-6;
  return wa >= -eps && wb >= -eps && wc >= -eps;
}

// Triangles that p lies on (within tol_m).
inline std::vector<int> TrianglesAt(const MeshW& mesh, const Eigen::Vector3d& p, double tol_m) {
  std::vector<int> found;
  for (size_t t = 0; t < mesh.faces.size(); ++t) {
    if (InTriangle(mesh, static_cast<int>(t), p, tol_m)) found.push_back(static_cast<int>(t));
  }
  return found;
}

inline Eigen::Vector3d TriangleNormal(const MeshW& mesh, int t) {
  const Eigen::Vector3d& a = mesh.vertices_W[mesh.faces[t][0]];
  const Eigen::Vector3d& b = mesh.vertices_W[mesh.faces[t][1]];
  const Eigen::Vector3d& c = mesh.vertices_W[mesh.faces[t][2]];
  return (b - a).cross(c - a).normalized();
}

// Dense surface points (own sampler: per-triangle count by area, at least the corners).
inline std::vector<Eigen::Vector3d> DenseSurfacePoints(const MeshW& mesh, double spacing_m) {
  std::vector<Eigen::Vector3d> points = mesh.vertices_W;
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3d& a = mesh.vertices_W[f[0]];
    const Eigen::Vector3d& b = mesh.vertices_W[f[1]];
    const Eigen::Vector3d& c = mesh.vertices_W[f[2]];
    const double area = 0.5 * (b - a).cross(c - a).norm();
    const int n = 1 + static_cast<int>(area / (spacing_m * spacing_m));
    for (int i = 0; i < n; ++i) {
      double r1 = u(rng), r2 = u(rng);
      if (r1 + r2 > 1.0) {
        r1 = 1.0 - r1;
        r2 = 1.0 - r2;
      }
      points.push_back(a + r1 * (b - a) + r2 * (c - a));
    }
  }
  return points;
}

// An oriented box of the gripper in the hand frame: centre and half extents.
struct TestBox {
  Eigen::Vector3d centre_H, half_H;
};

// The gripper's fingers (from the pad plane + inner_offset outward) and palm at an opening,
// written from the GripperGeometry field comments independently of the sampler.
inline std::array<TestBox, 3> TestGripperBoxes(const GripperGeometry& g, double width_m,
                                               double inner_offset_m) {
  const double y_in = 0.5 * width_m + inner_offset_m;
  const double y_out = 0.5 * width_m + g.finger_thickness_m;
  const double z_tip = 0.5 * g.pad_length_m, z_back = -g.finger_depth_m;
  std::array<TestBox, 3> boxes;
  boxes[0] = {{0.0, 0.5 * (y_in + y_out), 0.5 * (z_tip + z_back)},
              {0.5 * g.pad_width_m, 0.5 * (y_out - y_in), 0.5 * (z_tip - z_back)}};
  boxes[1] = boxes[0];
  boxes[1].centre_H.y() = -boxes[1].centre_H.y();
  boxes[2] = {{0.0, 0.0, z_back - 0.5 * g.palm_length_m},
              {g.palm_half_width_m, g.palm_half_width_m, 0.5 * g.palm_length_m}};
  return boxes;
}

// Lowest world z over all 8 corners of each box.
inline double LowestTestCornerZ(const std::array<TestBox, 3>& boxes, const Eigen::Isometry3d& X_WH) {
  double lowest = INFINITY;
  for (const TestBox& b : boxes) {
    for (int i = 0; i < 8; ++i) {
      const Eigen::Vector3d corner_H =
          b.centre_H + Eigen::Vector3d((i & 1) ? b.half_H.x() : -b.half_H.x(),
                                       (i & 2) ? b.half_H.y() : -b.half_H.y(),
                                       (i & 4) ? b.half_H.z() : -b.half_H.z());
      lowest = std::min(lowest, (X_WH * corner_H).z());
    }
  }
  return lowest;
}

// Number of points strictly inside any of the boxes (shrunk by margin_m) at X_WH.
inline int PointsInsideBoxes(const std::vector<Eigen::Vector3d>& points_W,
                             const std::array<TestBox, 3>& boxes, const Eigen::Isometry3d& X_WH,
                             double margin_m) {
  const Eigen::Isometry3d X_HW = X_WH.inverse();
  int inside = 0;
  for (const Eigen::Vector3d& p_W : points_W) {
    const Eigen::Vector3d p_H = X_HW * p_W;
    for (const TestBox& b : boxes) {
      const Eigen::Vector3d r = (p_H - b.centre_H).cwiseAbs();
      if ((r.array() < (b.half_H.array() - margin_m)).all()) {
        ++inside;
        break;
      }
    }
  }
  return inside;
}

}  // namespace twinpick::planner::grasp::testing
