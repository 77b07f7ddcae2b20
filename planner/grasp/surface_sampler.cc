#include "planner/grasp/surface_sampler.h"

#include <algorithm>
#include <cmath>

namespace twinpick::planner::grasp {

std::vector<SurfacePoint> SampleSurfaceByArea(const TriangleBvh& mesh, int count,
                                              std::uint64_t seed) {
  // Cumulative areas for the triangle draw.
  const int n = mesh.num_triangles();
  std::vector<double> cumulative(n);
  double total = 0.0;
  for (int t = 0; t < n; ++t) {
    total += mesh.area_m2(t);
    cumulative[t] = total;
  }
  std::vector<SurfacePoint> points;
  if (n == 0 || !(total > 0.0) || count <= 0) return points;
  points.reserve(count);
  std::mt19937_64 rng(seed);
  for (int i = 0; i < count; ++i) {
    // Triangle by area (binary search), then uniform barycentric coordinates.
    const double target = Uniform01(rng) * total;
    int t = static_cast<int>(std::upper_bound(cumulative.begin(), cumulative.end(), target) -
                             cumulative.begin());
    t = std::min(t, n - 1);
    while (mesh.area_m2(t) <= 0.0 && t > 0) --t;  // never land on a zero-area sliver
    const double r1 = std::sqrt(Uniform01(rng));
    const double r2 = Uniform01(rng);
    SurfacePoint sp;
    sp.p_W = (1.0 - r1) * mesh.a(t) + r1 * (1.0 - r2) * mesh.b(t) + r1 * r2 * mesh.c(t);
    sp.triangle = t;
    points.push_back(sp);
  }
  return points;
}

}  // namespace twinpick::planner::grasp
