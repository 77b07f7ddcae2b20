#include "twin/hollow_pieces.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <utility>

#include "twin/mesh_build.h"

namespace twinpick::twin {
namespace {

// The solid as voxels: solid[(k * ny + j) * nx + i] for the voxel centred at origin + (i + 0.5, j + 0.5, k + 0.5) v.
struct VoxelGrid {
  Eigen::Vector3d origin_m = Eigen::Vector3d::Zero();
  double v_m = 0.0;
  int nx = 0, ny = 0, nz = 0;
  std::vector<std::uint8_t> solid;
  std::size_t Index(int i, int j, int k) const {
    return (static_cast<std::size_t>(k) * ny + j) * nx + i;
  }
  bool Solid(int i, int j, int k) const { return solid[Index(i, j, k)] != 0; }
};

// Signed crossings of the z column through each voxel column's centre: +1 entering the solid
// (a face turned down), -1 leaving it; a voxel is solid where the running sum is positive.
// Returns the columns whose crossings do not sum to zero (the mesh is open there).
int FillByColumns(const TriangleMesh& mesh, VoxelGrid& g) {
  std::vector<std::vector<std::pair<double, int>>> crossings(static_cast<std::size_t>(g.nx) * g.ny);
  // A tiny offset of the column centres keeps them off the grid-aligned vertices and edges.
  const double jitter_x = 1.37e-7, jitter_y = 2.91e-7;
  const auto centre = [&](int i, double o, double jitter) { return o + (i + 0.5) * g.v_m + jitter; };
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices_m[f[0]], &b = mesh.vertices_m[f[1]], &c = mesh.vertices_m[f[2]];
    const double n_z = (b - a).x() * (c - a).y() - (b - a).y() * (c - a).x();  // twice the xy area, signed
    if (std::abs(n_z) < 1e-18) continue;  // vertical: no z crossing
    const double x_lo = std::min({a.x(), b.x(), c.x()}), x_hi = std::max({a.x(), b.x(), c.x()});
    const double y_lo = std::min({a.y(), b.y(), c.y()}), y_hi = std::max({a.y(), b.y(), c.y()});
    const int i0 = std::max(0, static_cast<int>(std::floor((x_lo - g.origin_m.x()) / g.v_m - 0.5)));
    const int i1 = std::min(g.nx - 1, static_cast<int>(std::ceil((x_hi - g.origin_m.x()) / g.v_m - 0.5)));
    const int j0 = std::max(0, static_cast<int>(std::floor((y_lo - g.origin_m.y()) / g.v_m - 0.5)));
    const int j1 = std::min(g.ny - 1, static_cast<int>(std::ceil((y_hi - g.origin_m.y()) / g.v_m - 0.5)));
    const int sign = n_z > 0.0 ? -1 : +1;  // counter-clockwise seen from above: facing up, leaving
    for (int j = j0; j <= j1; ++j) {
      const double y = centre(j, g.origin_m.y(), jitter_y);
      for (int i = i0; i <= i1; ++i) {
        const double x = centre(i, g.origin_m.x(), jitter_x);
        // Barycentric weights of (x, y) in the triangle's xy projection.
        const double wa = ((b.x() - x) * (c.y() - y) - (b.y() - y) * (c.x() - x)) / n_z;
        const double wb = ((c.x() - x) * (a.y() - y) - (c.y() - y) * (a.x() - x)) / n_z;
        const double wc = 1.0 - wa - wb;
        if (wa < 0.0 || wb < 0.0 || wc < 0.0) continue;
        crossings[static_cast<std::size_t>(j) * g.nx + i].emplace_back(wa * a.z() + wb * b.z() + wc * c.z(), sign);
      }
    }
  }
  // Walk each column upwards.
  int unbalanced = 0;
  for (int j = 0; j < g.ny; ++j) {
    for (int i = 0; i < g.nx; ++i) {
      auto& list = crossings[static_cast<std::size_t>(j) * g.nx + i];
      if (list.empty()) continue;
      std::sort(list.begin(), list.end());
      int winding = 0;
      std::size_t next = 0;
      for (int k = 0; k < g.nz; ++k) {
        const double z = g.origin_m.z() + (k + 0.5) * g.v_m;
        while (next < list.size() && list[next].first < z) winding += list[next++].second;
        if (winding > 0) g.solid[g.Index(i, j, k)] = 1;
      }
      while (next < list.size()) winding += list[next++].second;
      unbalanced += winding != 0;
    }
  }
  return unbalanced;
}

// Empty voxels with solid on both sides along at least two of the three axes (1 = cavity).
std::vector<std::uint8_t> CavityVoxels(const VoxelGrid& g) {
  std::vector<std::uint8_t> enclosed(g.solid.size(), 0);
  const std::array<int, 3> n = {g.nx, g.ny, g.nz};
  for (int axis = 0; axis < 3; ++axis) {
    const int u = (axis + 1) % 3, w = (axis + 2) % 3;
    for (int a = 0; a < n[u]; ++a) {
      for (int b = 0; b < n[w]; ++b) {
        // Index of step s along the axis on this line.
        const auto at = [&](int s) {
          std::array<int, 3> ijk{};
          ijk[axis] = s;
          ijk[u] = a;
          ijk[w] = b;
          return g.Index(ijk[0], ijk[1], ijk[2]);
        };
        int first = -1, last = -1;
        for (int s = 0; s < n[axis]; ++s) {
          if (g.solid[at(s)]) {
            if (first < 0) first = s;
            last = s;
          }
        }
        for (int s = first + 1; s < last; ++s)
          if (!g.solid[at(s)]) ++enclosed[at(s)];
      }
    }
  }
  for (std::uint8_t& e : enclosed) e = e >= 2;
  return enclosed;
}

// Counts of a 0/1 voxel mask in boxes of voxels, from a 3D prefix sum.
class BoxCounter {
 public:
  BoxCounter(const VoxelGrid& g, const std::vector<std::uint8_t>& mask)
      : nx_(g.nx + 1), ny_(g.ny + 1), sum_(static_cast<std::size_t>(nx_) * ny_ * (g.nz + 1), 0) {
    for (int k = 0; k < g.nz; ++k)
      for (int j = 0; j < g.ny; ++j)
        for (int i = 0; i < g.nx; ++i)
          sum_[At(i + 1, j + 1, k + 1)] = mask[g.Index(i, j, k)] + sum_[At(i, j + 1, k + 1)] + sum_[At(i + 1, j, k + 1)] +
                                          sum_[At(i + 1, j + 1, k)] - sum_[At(i, j, k + 1)] - sum_[At(i, j + 1, k)] -
                                          sum_[At(i + 1, j, k)] + sum_[At(i, j, k)];
  }
  // Voxels [lo, hi) per axis.
  long long Count(const std::array<int, 3>& lo, const std::array<int, 3>& hi) const {
    const auto s = [&](int i, int j, int k) { return sum_[At(i, j, k)]; };
    return s(hi[0], hi[1], hi[2]) - s(lo[0], hi[1], hi[2]) - s(hi[0], lo[1], hi[2]) - s(hi[0], hi[1], lo[2]) +
           s(lo[0], lo[1], hi[2]) + s(lo[0], hi[1], lo[2]) + s(hi[0], lo[1], lo[2]) - s(lo[0], lo[1], lo[2]);
  }

 private:
  std::size_t At(int i, int j, int k) const { return (static_cast<std::size_t>(k) * ny_ + j) * nx_ + i; }
  int nx_, ny_;
  std::vector<long long> sum_;
};

// A piece while it is built: its corner points (voxel-corner indices) and their box.
struct PieceBuild {
  std::vector<std::array<int, 3>> corners;
  std::array<int, 3> lo{}, hi{};  // corner-index box, [lo, hi]
  long long cavity = 0;           // cavity voxels inside the box
};

// Per cell of c voxels, the outer corners of each voxel column's lowest and highest solid voxel
// in the cell (their hull is the hull of the cell's solid voxels).
std::vector<PieceBuild> CellPieces(const VoxelGrid& g, int c) {
  std::vector<PieceBuild> pieces;
  for (int ck = 0; ck < g.nz; ck += c) {
    for (int cj = 0; cj < g.ny; cj += c) {
      for (int ci = 0; ci < g.nx; ci += c) {
        PieceBuild p;
        for (int j = cj; j < std::min(g.ny, cj + c); ++j) {
          for (int i = ci; i < std::min(g.nx, ci + c); ++i) {
            int k_lo = -1, k_hi = -1;
            for (int k = ck; k < std::min(g.nz, ck + c); ++k) {
              if (!g.Solid(i, j, k)) continue;
              if (k_lo < 0) k_lo = k;
              k_hi = k;
            }
            if (k_lo < 0) continue;
            for (int di = 0; di <= 1; ++di)
              for (int dj = 0; dj <= 1; ++dj) {
                p.corners.push_back({i + di, j + dj, k_lo});
                p.corners.push_back({i + di, j + dj, k_hi + 1});
              }
          }
        }
        if (!p.corners.empty()) pieces.push_back(std::move(p));
      }
    }
  }
  return pieces;
}

// The box of a piece's corners and the cavity voxels inside it.
void Measure(PieceBuild& p, const BoxCounter& cavity) {
  p.lo = p.hi = p.corners.front();
  for (const auto& q : p.corners)
    for (int a = 0; a < 3; ++a) p.lo[a] = std::min(p.lo[a], q[a]), p.hi[a] = std::max(p.hi[a], q[a]);
  p.cavity = cavity.Count(p.lo, p.hi);
}

// Merges touching pieces while the merged box holds no cavity voxel that the two boxes did not
// (a merge never bridges a cavity; fewer pieces, fewer contacts): the first such pair in the list's
// order, then the scan starts again, until no pair merges.
void MergePieces(std::vector<PieceBuild>& pieces, const BoxCounter& cavity) {
  for (PieceBuild& p : pieces) Measure(p, cavity);
  for (bool merged = true; merged;) {
    merged = false;
    for (std::size_t a = 0; a < pieces.size() && !merged; ++a) {
      for (std::size_t b = a + 1; b < pieces.size() && !merged; ++b) {
        std::array<int, 3> lo{}, hi{}, common_lo{}, common_hi{};
        bool touching = true;
        for (int x = 0; x < 3; ++x) {
          lo[x] = std::min(pieces[a].lo[x], pieces[b].lo[x]);
          hi[x] = std::max(pieces[a].hi[x], pieces[b].hi[x]);
          common_lo[x] = std::max(pieces[a].lo[x], pieces[b].lo[x]);
          common_hi[x] = std::min(pieces[a].hi[x], pieces[b].hi[x]);
          touching = touching && common_lo[x] <= common_hi[x];
        }
        if (!touching) continue;
        // Cavity voxels in the two boxes together (inclusion-exclusion) against the merged box.
        const long long in_both = pieces[a].cavity + pieces[b].cavity - cavity.Count(common_lo, common_hi);
        if (cavity.Count(lo, hi) > in_both) continue;
        pieces[a].corners.insert(pieces[a].corners.end(), pieces[b].corners.begin(), pieces[b].corners.end());
        pieces.erase(pieces.begin() + static_cast<long>(b));
        Measure(pieces[a], cavity);
        merged = true;
      }
    }
  }
}

}  // namespace

HollowPieces DecomposeHollowMesh(const TriangleMesh& mesh, const HollowPieceOptions& options) {
  HollowPieces out;
  if (mesh.faces.empty() || options.voxel_m <= 0.0 || options.cell_m < options.voxel_m) return out;
  // The grid: the bounds, one empty voxel around them.
  const Eigen::AlignedBox3d bounds = MeshBounds(mesh);
  VoxelGrid g;
  g.v_m = options.voxel_m;
  g.origin_m = bounds.min() - Eigen::Vector3d::Constant(g.v_m);
  const Eigen::Vector3d extent_m = bounds.sizes() + Eigen::Vector3d::Constant(2.0 * g.v_m);
  const auto count = [&](double e) { return static_cast<int>(std::ceil(e / g.v_m)); };
  g.nx = count(extent_m.x());
  g.ny = count(extent_m.y());
  g.nz = count(extent_m.z());
  if (std::max({g.nx, g.ny, g.nz}) > options.max_voxels_per_axis) return out;
  g.solid.assign(static_cast<std::size_t>(g.nx) * g.ny * g.nz, 0);
  // Trust the voxels only when every column closes and they hold the mesh's enclosed volume.
  if (FillByColumns(mesh, g) > 0) return out;
  const std::size_t solid = static_cast<std::size_t>(std::count(g.solid.begin(), g.solid.end(), 1));
  const double mesh_volume_m3 = MeshVolume(mesh);
  const double voxel_volume_m3 = static_cast<double>(solid) * g.v_m * g.v_m * g.v_m;
  if (solid == 0 || mesh_volume_m3 <= 0.0 ||
      std::abs(voxel_volume_m3 - mesh_volume_m3) > options.max_volume_error * mesh_volume_m3)
    return out;
  const std::vector<std::uint8_t> cavity = CavityVoxels(g);
  out.cavity_fraction = static_cast<double>(std::count(cavity.begin(), cavity.end(), 1)) / static_cast<double>(solid);
  if (out.cavity_fraction <= options.min_cavity_fraction) return out;
  // Cell pieces, merged where that bridges no cavity; their corners in metres, each once.
  const int cell_voxels = std::max(1, static_cast<int>(std::lround(options.cell_m / g.v_m)));
  std::vector<PieceBuild> pieces = CellPieces(g, cell_voxels);
  MergePieces(pieces, BoxCounter(g, cavity));
  for (PieceBuild& p : pieces) {
    std::sort(p.corners.begin(), p.corners.end());
    p.corners.erase(std::unique(p.corners.begin(), p.corners.end()), p.corners.end());
    std::vector<Eigen::Vector3d> points;
    points.reserve(p.corners.size());
    for (const auto& q : p.corners) points.push_back(g.origin_m + g.v_m * Eigen::Vector3d(q[0], q[1], q[2]));
    out.pieces_O_m.push_back(std::move(points));
  }
  return out;
}

}  // namespace twinpick::twin
