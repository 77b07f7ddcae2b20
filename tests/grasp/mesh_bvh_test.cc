// The sampler's geometry kernels: line crossings, box queries, triangle-box overlap, and the
// area-uniform surface sampler.
#include <gtest/gtest.h>

#include <random>

#include "grasp_test_meshes.h"
#include "planner/grasp/box_triangle.h"
#include "planner/grasp/mesh_bvh.h"
#include "planner/grasp/surface_sampler.h"

namespace twinpick::planner::grasp {
namespace {

TEST(TriangleBvh, LineCrossingsMatchTheBoxFaces) {
  const TriangleBvh bvh(testing::Box({-0.02, -0.03, 0.0}, {0.02, 0.03, 0.1}));
  std::vector<LineHit> hits;
  // A line along x through the interior: crosses x = -0.02 and x = +0.02 (one triangle each).
  bvh.IntersectLine({0.5, 0.011, 0.037}, {-1, 0, 0}, &hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].s_m, 0.48, 1e-12);
  EXPECT_NEAR(hits[1].s_m, 0.52, 1e-12);
  EXPECT_NEAR(bvh.normal(hits[0].triangle).x(), 1.0, 1e-12);   // entering through +x face
  EXPECT_NEAR(bvh.normal(hits[1].triangle).x(), -1.0, 1e-12);  // leaving through -x face
  // Negative s is reported too (the line is infinite); off the quads' diagonals.
  bvh.IntersectLine({0.013, -0.004, 0.05}, {0, 0, 1}, &hits);
  ASSERT_EQ(hits.size(), 2u);
  EXPECT_NEAR(hits[0].s_m, -0.05, 1e-12);
  EXPECT_NEAR(hits[1].s_m, 0.05, 1e-12);
  // A line along a quad's diagonal point meets both of its triangles.
  bvh.IntersectLine({0.0, 0.0, 0.05}, {0, 0, 1}, &hits);
  EXPECT_EQ(hits.size(), 4u);
  // A line that misses.
  bvh.IntersectLine({0.0, 0.05, 0.05}, {1, 0, 0}, &hits);
  EXPECT_TRUE(hits.empty());
}

TEST(TriangleBvh, LineCrossingsAgreeWithBruteForceOnACylinder) {
  const MeshW mesh = testing::Cylinder(0.03, 0.12, 40);
  const TriangleBvh bvh(mesh);
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::vector<LineHit> hits;
  for (int trial = 0; trial < 200; ++trial) {
    const Eigen::Vector3d p(0.03 * u(rng), 0.03 * u(rng), 0.06 + 0.06 * u(rng));
    const Eigen::Vector3d d = Eigen::Vector3d(u(rng), u(rng), u(rng)).normalized();
    bvh.IntersectLine(p, d, &hits);
    // Brute force: plane crossing inside the triangle, for every triangle.
    int expected = 0;
    for (size_t t = 0; t < mesh.faces.size(); ++t) {
      const Eigen::Vector3d& a = mesh.vertices_W[mesh.faces[t][0]];
      const Eigen::Vector3d n = testing::TriangleNormal(mesh, static_cast<int>(t));
      if (std::abs(n.dot(d)) < 1e-12) continue;
      const double s = n.dot(a - p) / n.dot(d);
      expected += testing::InTriangle(mesh, static_cast<int>(t), p + s * d, 1e-9);
    }
    EXPECT_EQ(static_cast<int>(hits.size()), expected) << "trial " << trial;
    // A line through a closed mesh crosses it an even number of times.
    EXPECT_EQ(hits.size() % 2, 0u) << "trial " << trial;
    for (size_t i = 1; i < hits.size(); ++i) EXPECT_LE(hits[i - 1].s_m, hits[i].s_m);
  }
}

TEST(TriangleBvh, BoxQueryFindsExactlyTheOverlappingTriangleBoxes) {
  const MeshW mesh = testing::Cylinder(0.03, 0.12, 40);
  const TriangleBvh bvh(mesh);
  Aabb query;
  query.lo = Eigen::Vector3d(0.01, -0.01, 0.02);
  query.hi = Eigen::Vector3d(0.05, 0.01, 0.05);
  std::vector<int> found;
  bvh.QueryAabb(query, &found);
  std::sort(found.begin(), found.end());
  std::vector<int> expected;
  for (int t = 0; t < bvh.num_triangles(); ++t) {
    Aabb box;
    box.Extend(bvh.a(t));
    box.Extend(bvh.b(t));
    box.Extend(bvh.c(t));
    if (box.Overlaps(query)) expected.push_back(t);
  }
  EXPECT_FALSE(expected.empty());
  EXPECT_EQ(found, expected);
}

TEST(TriangleBoxOverlap, AgreesWithDenseSampling) {
  // Random triangles against a box: overlap iff some point of the triangle is inside; sampling
  // finds a witness for clear overlaps, and a separating test must never report overlap when
  // the triangle is far outside on one side.
  const Eigen::Vector3d half(0.01, 0.02, 0.03);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-0.05, 0.05);
  int overlaps = 0, separated = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    const Eigen::Vector3d v0(u(rng), u(rng), u(rng)), v1(u(rng), u(rng), u(rng)), v2(u(rng), u(rng), u(rng));
    const bool exact = TriangleOverlapsCentredBox(half, v0, v1, v2);
    bool witness = false;
    for (int i = 0; i <= 60 && !witness; ++i) {
      for (int j = 0; i + j <= 60 && !witness; ++j) {
        const Eigen::Vector3d p = v0 + (i / 60.0) * (v1 - v0) + (j / 60.0) * (v2 - v0);
        witness = (p.cwiseAbs().array() <= half.array()).all();
      }
    }
    if (witness) {
      EXPECT_TRUE(exact) << "trial " << trial;
    }
    // Shrunk box with no witness on a finer grid -> inflated-by-grid tolerance check.
    if (exact && !witness) {
      // Overlap only by a sliver: the triangle must pass within a grid step of the box.
      double closest = 1e9;
      for (int i = 0; i <= 200; ++i) {
        for (int j = 0; i + j <= 200; ++j) {
          const Eigen::Vector3d p = v0 + (i / 200.0) * (v1 - v0) + (j / 200.0) * (v2 - v0);
          closest = std::min(closest, (p.cwiseAbs() - half).cwiseMax(0.0).norm());
        }
      }
      EXPECT_LT(closest, 0.002) << "trial " << trial;
    }
    overlaps += exact;
    separated += !exact;
  }
  EXPECT_GT(overlaps, 100);
  EXPECT_GT(separated, 100);
  // A triangle beside the box's vertical edge: bounding boxes overlap, its plane
  // 2x + y = 0.05 separates it (the box reaches 2x + y = 0.04).
  EXPECT_FALSE(TriangleOverlapsCentredBox(half, {0.025, 0.0, -0.1}, {0.0, 0.05, -0.1}, {0.0125, 0.025, 0.1}));
  EXPECT_TRUE(TriangleOverlapsCentredBox(half, {-0.1, -0.1, 0.0}, {0.1, -0.1, 0.0}, {0.0, 0.1, 0.0}));
}

TEST(SurfaceSampler, UniformByAreaAndDeterministic) {
  // Two triangles with areas 1 : 3.
  MeshW mesh;
  mesh.vertices_W = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {2, 0, 0}, {5, 0, 0}, {2, 1, 0}};
  mesh.faces = {{0, 1, 2}, {3, 4, 5}};
  const TriangleBvh bvh(mesh);
  const auto a = SampleSurfaceByArea(bvh, 20000, 9);
  const auto b = SampleSurfaceByArea(bvh, 20000, 9);
  const auto c = SampleSurfaceByArea(bvh, 20000, 10);
  ASSERT_EQ(a.size(), 20000u);
  int on_small = 0, below_diagonal = 0;
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].p_W, b[i].p_W);
    on_small += a[i].triangle == 0;
    if (a[i].triangle == 0) {
      // Inside the small triangle; half of its area lies below x + y = 1/sqrt(2).
      EXPECT_GE(a[i].p_W.x(), 0.0);
      EXPECT_GE(a[i].p_W.y(), 0.0);
      EXPECT_LE(a[i].p_W.x() + a[i].p_W.y(), 1.0 + 1e-12);
      below_diagonal += a[i].p_W.x() + a[i].p_W.y() < std::sqrt(0.5);
    }
  }
  EXPECT_NEAR(on_small / 20000.0, 0.25, 0.015);
  EXPECT_NEAR(static_cast<double>(below_diagonal) / on_small, 0.5, 0.03);
  EXPECT_NE(a[0].p_W, c[0].p_W);
  // The raw-bit uniform stays in [0, 1).
  std::mt19937_64 rng(1);
  for (int i = 0; i < 1000; ++i) {
    const double x = Uniform01(rng);
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
}

}  // namespace
}  // namespace twinpick::planner::grasp
