// Occupancy from depth frames: observed points, their shadows, boundary voxels (depth_world.h).
#include "planner/perception/depth_world.h"

#include <algorithm>
#include <cmath>

#include "common/input_error.h"

namespace twinpick::planner::perception {
namespace {

constexpr std::uint8_t kFree = 0, kTarget = 1, kObstacle = 2;

// A dense label grid over the region, voxel (i, j, k) centred at lo + (i + 0.5) voxel.
struct LabelGrid {
  Eigen::Vector3d lo;
  double voxel = 0.01;
  Eigen::Vector3i n = Eigen::Vector3i::Zero();
  std::vector<std::uint8_t> label;
  std::size_t Index(int i, int j, int k) const { return (static_cast<std::size_t>(i) * n.y() + j) * n.z() + k; }
  bool Cell(const Eigen::Vector3d& p, int* i, int* j, int* k) const {
    const Eigen::Vector3d u = (p - lo) / voxel;
    *i = static_cast<int>(std::floor(u.x()));
    *j = static_cast<int>(std::floor(u.y()));
    *k = static_cast<int>(std::floor(u.z()));
    return *i >= 0 && *j >= 0 && *k >= 0 && *i < n.x() && *j < n.y() && *k < n.z();
  }
  Eigen::Vector3d Centre(int i, int j, int k) const { return lo + voxel * Eigen::Vector3d(i + 0.5, j + 0.5, k + 0.5); }
  // Obstacle wins over target: hidden space behind a neighbour stays an obstacle.
  void Mark(const Eigen::Vector3d& p, std::uint8_t l) {
    int i, j, k;
    if (!Cell(p, &i, &j, &k)) return;
    std::uint8_t& v = label[Index(i, j, k)];
    v = std::max(v, l);
  }
};

// Pixels of the target mask grown by r pixels (square neighbourhood).
std::vector<std::uint8_t> GrownTargetMask(const DepthImage& image, std::uint16_t label, int r) {
  const int w = image.width_px, h = image.height_px;
  std::vector<std::uint8_t> grown(static_cast<std::size_t>(w) * h, 0);
  for (int v = 0; v < h; ++v)
    for (int u = 0; u < w; ++u) {
      if (image.mask[static_cast<std::size_t>(v) * w + u] != label) continue;
      for (int dv = -r; dv <= r; ++dv)
        for (int du = -r; du <= r; ++du) {
          const int uu = u + du, vv = v + dv;
          if (uu >= 0 && vv >= 0 && uu < w && vv < h) grown[static_cast<std::size_t>(vv) * w + uu] = 1;
        }
    }
  return grown;
}

}  // namespace

bool DepthWorldOptions::IsValid(std::string* why) const {
  const auto fail = [why](const std::string& m) {
    if (why) *why = m;
    return false;
  };
  if (!(std::isfinite(voxel_m) && voxel_m >= 0.002 && voxel_m <= 0.05)) return fail("voxel_m must be in [0.002, 0.05] m");
  if (!(std::isfinite(table_margin_m) && table_margin_m >= 0.0 && table_margin_m <= 0.05))
    return fail("table_margin_m must be in [0, 0.05] m");
  if (pixel_stride < 1 || pixel_stride > 16) return fail("pixel_stride must be in [1, 16]");
  if (mask_grow_px < 0 || mask_grow_px > 10) return fail("mask_grow_px must be in [0, 10]");
  const Eigen::Vector3d extent = region_max_W_m - region_min_W_m;
  if (!extent.allFinite() || extent.minCoeff() <= 0.0 || extent.maxCoeff() > 2.0)
    return fail("the region must be a finite box with sides in (0, 2] m");
  return true;
}

void SetPickRegion(const Eigen::Vector2d& centre_W_m, double side_m, double margin_m, double table_z_m,
                   double height_m, DepthWorldOptions* options) {
  const double half = 0.5 * side_m + margin_m;
  options->region_min_W_m = Eigen::Vector3d(centre_W_m.x() - half, centre_W_m.y() - half, table_z_m);
  options->region_max_W_m = Eigen::Vector3d(centre_W_m.x() + half, centre_W_m.y() + half, table_z_m + height_m);
}

DepthWorld BuildDepthWorld(const std::vector<DepthImage>& frames, std::uint16_t target_label, double table_z_m,
                           const DepthWorldOptions& options,
                           const std::function<bool(const Eigen::Vector3d&, const Eigen::Vector3d&)>& ignore_W) {
  std::string why;
  if (!options.IsValid(&why)) throw twinpick::InputError("depth world options", "options", why);
  if (frames.empty()) throw twinpick::InputError("depth image", "frames", "at least one depth frame is needed");
  // The label grid over the region (the table's voxel layer starts at table_z).
  LabelGrid grid;
  grid.voxel = options.voxel_m;
  grid.lo = options.region_min_W_m;
  grid.lo.z() = std::max(grid.lo.z(), table_z_m);
  // x, y on the world's voxel lattice, so the collision model's voxelisation keeps every centre.
  for (int a = 0; a < 2; ++a) grid.lo[a] = std::floor(grid.lo[a] / grid.voxel + 1e-9) * grid.voxel;
  const Eigen::Vector3d extent = options.region_max_W_m - grid.lo;
  if (!(extent.z() > 0.0)) throw twinpick::InputError("depth world options", "region_max_W_m", "must lie above the table");
  for (int a = 0; a < 3; ++a) grid.n[a] = std::max(1, static_cast<int>(std::ceil(extent[a] / grid.voxel)));
  grid.label.assign(static_cast<std::size_t>(grid.n.x()) * grid.n.y() * grid.n.z(), kFree);

  DepthWorld world;
  world.voxel_m = options.voxel_m;
  world.table_z_m = table_z_m;
  const double z_floor = table_z_m + options.table_margin_m;
  for (size_t f = 0; f < frames.size(); ++f) {
    const DepthImage& image = frames[f];
    if (!image.IsValid(&why)) throw twinpick::InputError("depth image", "frames[" + std::to_string(f) + "]", why);
    if (image.mask.empty())
      throw twinpick::InputError("depth image", "frames[" + std::to_string(f) + "].mask", "every frame needs the target's mask");
    const std::vector<std::uint8_t> grown = GrownTargetMask(image, target_label, options.mask_grow_px);
    const Eigen::Vector3d o_W = image.X_WC.translation();
    const int s = options.pixel_stride;
    for (int v = 0; v < image.height_px; v += s)
      for (int u = 0; u < image.width_px; u += s) {
        const std::size_t i = static_cast<std::size_t>(v) * image.width_px + u;
        const double z = image.depth_m[i];
        if (!(z > 0.0)) continue;  // no return: neighbours' shadows cover small holes
        const Eigen::Vector3d p_W = PointAtPixelW(image, u, v, z);
        if (p_W.z() < z_floor) continue;  // the table
        if ((p_W.array() < options.region_min_W_m.array()).any() || (p_W.array() > options.region_max_W_m.array()).any())
          continue;
        if (ignore_W && ignore_W(p_W, o_W)) {
          ++world.ignored_points;
          continue;
        }
        const bool target = grown[i];  // the grown mask holds the mask's own pixels
        const std::uint8_t l = target ? kTarget : kObstacle;
        ++world.observed_points;
        if (target && image.mask[i] == target_label) world.target_observed_W.push_back(p_W);
        // The surface point and its shadow: the ray behind it down to the table, half-voxel steps.
        const Eigen::Vector3d ray = (p_W - o_W).normalized();
        if (!(ray.z() < -1e-3)) {
          grid.Mark(p_W, l);
          continue;
        }
        const double step = 0.5 * grid.voxel;
        const double length = (p_W.z() - table_z_m) / -ray.z();
        for (double t = 0.0; t <= length; t += step) grid.Mark(p_W + t * ray, l);
      }
  }
  // Boundary voxels of each label: a 6-neighbour with another label (or outside the grid, or
  // below the table, which counts as free for the bottom layer: the table is in the static cell).
  const Eigen::Vector3i& n = grid.n;
  for (int i = 0; i < n.x(); ++i)
    for (int j = 0; j < n.y(); ++j)
      for (int k = 0; k < n.z(); ++k) {
        const std::uint8_t l = grid.label[grid.Index(i, j, k)];
        if (l == kFree) continue;
        ++world.occupied_voxels;
        bool boundary = false;
        const int nb[6][3] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
        for (const auto& d : nb) {
          const int a = i + d[0], b = j + d[1], c = k + d[2];
          if (a < 0 || b < 0 || c < 0 || a >= n.x() || b >= n.y() || c >= n.z() || grid.label[grid.Index(a, b, c)] != l) {
            boundary = true;
            break;
          }
        }
        if (!boundary) continue;
        (l == kTarget ? world.target_voxels_W : world.obstacle_voxels_W).push_back(grid.Centre(i, j, k));
      }
  return world;
}

bool ObservedTopBandCentre(const std::vector<Eigen::Vector3d>& observed_W, double table_z_m,
                           Eigen::Vector2d* centre_W_m, double* top_m) {
  double top = table_z_m;
  for (const Eigen::Vector3d& p : observed_W) top = std::max(top, p.z());
  if (top_m) *top_m = top;
  const double band_floor = top - std::max(0.02, 0.3 * (top - table_z_m));
  Eigen::Vector2d sum = Eigen::Vector2d::Zero();
  int n = 0;
  for (const Eigen::Vector3d& p : observed_W)
    if (p.z() >= band_floor) {
      sum += p.head<2>();
      ++n;
    }
  *centre_W_m = sum / static_cast<double>(std::max(n, 1));
  return n > 0;
}

PerceivedObject PerceiveObject(const DepthWorld& world, int min_points) {
  PerceivedObject o;
  o.observed_points = static_cast<int>(world.target_observed_W.size());
  if (o.observed_points < min_points || world.target_voxels_W.empty()) return o;
  // Height (top of the observed surface above the table) and the footprint centre.
  double top = world.table_z_m;
  Eigen::Vector2d c = Eigen::Vector2d::Zero();
  ObservedTopBandCentre(world.target_observed_W, world.table_z_m, &c, &top);
  o.height_m = top - world.table_z_m;
  o.footprint_centre_W_m = Eigen::Vector3d(c.x(), c.y(), world.table_z_m);
  // Bounding box and completed shape from the target's boundary voxels (their hull is the shape).
  o.min_W_m = Eigen::Vector3d::Constant(INFINITY);
  o.max_W_m = Eigen::Vector3d::Constant(-INFINITY);
  const Eigen::Vector3d half = Eigen::Vector3d::Constant(0.5 * world.voxel_m);
  for (const Eigen::Vector3d& p : world.target_voxels_W) {
    o.min_W_m = o.min_W_m.cwiseMin(p - half);
    o.max_W_m = o.max_W_m.cwiseMax(p + half);
  }
  o.min_W_m.z() = std::max(o.min_W_m.z(), world.table_z_m);
  o.points_W = world.target_voxels_W;
  o.ok = true;
  return o;
}

}  // namespace twinpick::planner::perception
