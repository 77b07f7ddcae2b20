#include "twin/mesh_build.h"

#include <array>
#include <cmath>
#include <map>
#include <stdexcept>
#include <tuple>

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;

// Add a triangle unless two of its corners are the same vertex.
void AddFace(TriangleMesh& mesh, int a, int b, int c) {
  if (a == b || b == c || a == c) return;
  mesh.faces.emplace_back(a, b, c);
}

}  // namespace

TriangleMesh RevolveProfile(const std::vector<ProfilePoint>& profile, int segments) {
  if (profile.size() < 3 || segments < 3) throw std::invalid_argument("RevolveProfile: too few points");
  TriangleMesh mesh;
  // ring[i][j]: vertex index of profile point i at angle j (a pole keeps one vertex).
  std::vector<std::vector<int>> ring(profile.size(), std::vector<int>(segments));
  for (size_t i = 0; i < profile.size(); ++i) {
    const ProfilePoint& p = profile[i];
    if (p.r_m == 0.0) {
      const int v = static_cast<int>(mesh.vertices_m.size());
      mesh.vertices_m.emplace_back(0.0, 0.0, p.z_m);
      for (int j = 0; j < segments; ++j) ring[i][j] = v;
      continue;
    }
    for (int j = 0; j < segments; ++j) {
      const double theta = 2.0 * kPi * j / segments;
      ring[i][j] = static_cast<int>(mesh.vertices_m.size());
      mesh.vertices_m.emplace_back(p.r_m * std::cos(theta), p.r_m * std::sin(theta), p.z_m);
    }
  }
  // Two triangles per quad; (theta, profile) order makes the normal point outward.
  for (size_t i = 0; i + 1 < profile.size(); ++i) {
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      AddFace(mesh, ring[i][j], ring[i][jn], ring[i + 1][j]);
      AddFace(mesh, ring[i][jn], ring[i + 1][jn], ring[i + 1][j]);
    }
  }
  return mesh;
}

TriangleMesh ExtrudePolygon(const std::vector<Eigen::Vector2d>& polygon_ccw, double z0_m,
                            double z1_m, int layers) {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  for (const auto& p : polygon_ccw) centre += p;
  if (!polygon_ccw.empty()) centre /= static_cast<double>(polygon_ccw.size());
  return ExtrudePolygonFrom(polygon_ccw, centre, z0_m, z1_m, layers);
}

TriangleMesh ExtrudePolygonFrom(const std::vector<Eigen::Vector2d>& polygon_ccw,
                                const Eigen::Vector2d& centre, double z0_m, double z1_m, int layers) {
  const int n = static_cast<int>(polygon_ccw.size());
  if (n < 3 || !(z1_m > z0_m) || layers < 1) throw std::invalid_argument("ExtrudePolygon: bad polygon");
  TriangleMesh mesh;
  // Vertices: ring l (0..layers) holds indices l*n .. l*n+n-1; then bottom and top centres.
  for (int l = 0; l <= layers; ++l) {
    const double z = l == layers ? z1_m : z0_m + (z1_m - z0_m) * l / layers;
    for (const auto& p : polygon_ccw) mesh.vertices_m.emplace_back(p.x(), p.y(), z);
  }
  const int cb = (layers + 1) * n, ct = cb + 1;
  mesh.vertices_m.emplace_back(centre.x(), centre.y(), z0_m);
  mesh.vertices_m.emplace_back(centre.x(), centre.y(), z1_m);
  for (int k = 0; k < n; ++k) {
    const int kn = (k + 1) % n;
    // Side quads band by band, then the two cap fans.
    for (int l = 0; l < layers; ++l) {
      const int b = l * n, t = (l + 1) * n;
      AddFace(mesh, b + k, b + kn, t + kn);
      AddFace(mesh, b + k, t + kn, t + k);
    }
    AddFace(mesh, cb, kn, k);
    AddFace(mesh, ct, layers * n + k, layers * n + kn);
  }
  return mesh;
}

TriangleMesh SweepTubeXZ(const std::vector<Eigen::Vector3d>& path_m, double radius_m,
                         int segments) {
  const int n = static_cast<int>(path_m.size());
  if (n < 2 || segments < 3) throw std::invalid_argument("SweepTubeXZ: too few points");
  TriangleMesh mesh;
  const Eigen::Vector3d y = Eigen::Vector3d::UnitY();
  // One ring per path point, in the plane normal to the local tangent.
  for (int i = 0; i < n; ++i) {
    const Eigen::Vector3d t =
        (path_m[std::min(i + 1, n - 1)] - path_m[std::max(i - 1, 0)]).normalized();
    const Eigen::Vector3d nrm = t.cross(y).normalized();
    for (int j = 0; j < segments; ++j) {
      const double phi = 2.0 * kPi * j / segments;
      mesh.vertices_m.push_back(path_m[i] + radius_m * (std::cos(phi) * nrm + std::sin(phi) * y));
    }
  }
  const int c0 = static_cast<int>(mesh.vertices_m.size());
  mesh.vertices_m.push_back(path_m.front());
  mesh.vertices_m.push_back(path_m.back());
  for (int i = 0; i + 1 < n; ++i) {
    for (int j = 0; j < segments; ++j) {
      const int jn = (j + 1) % segments;
      AddFace(mesh, i * segments + j, (i + 1) * segments + j, i * segments + jn);
      AddFace(mesh, i * segments + jn, (i + 1) * segments + j, (i + 1) * segments + jn);
    }
  }
  for (int j = 0; j < segments; ++j) {
    const int jn = (j + 1) % segments;
    AddFace(mesh, c0, j, jn);
    AddFace(mesh, c0 + 1, (n - 1) * segments + jn, (n - 1) * segments + j);
  }
  // Flip the whole component when the winding came out inward.
  if (MeshVolume(mesh) < 0.0) {
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  }
  return mesh;
}

void AppendMesh(TriangleMesh& into, const TriangleMesh& part, const Eigen::Isometry3d& X) {
  const int offset = static_cast<int>(into.vertices_m.size());
  for (const auto& v : part.vertices_m) into.vertices_m.push_back(X * v);
  for (const auto& f : part.faces) into.faces.emplace_back(f.array() + offset);
}

double MeshVolume(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& f : mesh.faces) {
    six_v += mesh.vertices_m[f[0]].dot(mesh.vertices_m[f[1]].cross(mesh.vertices_m[f[2]]));
  }
  return six_v / 6.0;
}

Eigen::AlignedBox3d MeshBounds(const TriangleMesh& mesh) {
  Eigen::AlignedBox3d box;
  for (const auto& v : mesh.vertices_m) box.extend(v);
  return box;
}

bool IsClosedOriented(const TriangleMesh& mesh) {
  // Count every directed edge; a closed oriented surface has each exactly once, reversed once.
  std::map<std::pair<int, int>, int> edges;
  for (const auto& f : mesh.faces) {
    if (f[0] == f[1] || f[1] == f[2] || f[0] == f[2]) return false;
    for (int k = 0; k < 3; ++k) ++edges[{f[k], f[(k + 1) % 3]}];
  }
  for (const auto& [e, count] : edges) {
    if (count != 1) return false;
    const auto it = edges.find({e.second, e.first});
    if (it == edges.end() || it->second != 1) return false;
  }
  return !mesh.faces.empty();
}

void WeldIdenticalVertices(TriangleMesh& mesh) {
  // Map each distinct coordinate triple to its first index.
  std::map<std::tuple<double, double, double>, int> first;
  std::vector<int> remap(mesh.vertices_m.size());
  std::vector<Eigen::Vector3d> kept;
  for (size_t i = 0; i < mesh.vertices_m.size(); ++i) {
    const auto& v = mesh.vertices_m[i];
    const auto key = std::make_tuple(v.x(), v.y(), v.z());
    const auto [it, inserted] = first.emplace(key, static_cast<int>(kept.size()));
    if (inserted) kept.push_back(v);
    remap[i] = it->second;
  }
  std::vector<Eigen::Vector3i> faces;
  for (const auto& f : mesh.faces) {
    const Eigen::Vector3i g(remap[f[0]], remap[f[1]], remap[f[2]]);
    if (g[0] != g[1] && g[1] != g[2] && g[0] != g[2]) faces.push_back(g);
  }
  mesh.vertices_m = std::move(kept);
  mesh.faces = std::move(faces);
}

}  // namespace twinpick::twin
