// TSDF integration against analytic scenes: ray-cast depth images of spheres and boxes on a table,
// integrated and compared with the exact signed distance; the masked mode and the -1 / +1 conventions.
#include <cmath>
#include <cstdint>
#include <iostream>
#include <string>

#include <gtest/gtest.h>

#include "planner/perception/tsdf.h"
#include "tests/perception/synthetic_scene.h"

namespace twinpick::planner::perception {
namespace {

using testing::MakeCamera;
using testing::RenderSynthetic;
using testing::SyntheticScene;
using testing::SyntheticShape;
using testing::VisibleFromCamera;

SyntheticShape Sphere(const Eigen::Vector3d& c, double r, std::uint16_t label) {
  SyntheticShape s;
  s.centre_W_m = c;
  s.radius_m = r;
  s.label = label;
  return s;
}

SyntheticShape Box(const Eigen::Vector3d& c, const Eigen::Vector3d& half, std::uint16_t label) {
  SyntheticShape s;
  s.is_box = true;
  s.centre_W_m = c;
  s.half_W_m = half;
  s.label = label;
  return s;
}

// How many voxels each analytic check covered (so that no check passes on an empty set).
struct CheckCounts {
  int near_surface = 0, free_space = 0, positive = 0, inside = 0, deep_unobserved = 0;
};

// Compares grid with the analytic SDF of scene seen by image:
// - near the surface point its own camera ray hits: value * truncation within 1 voxel of the SDF;
// - visible voxels farther than 5 voxels from any surface: exactly +1; visible, > 0.5 voxel out: > 0;
// - voxels inside an object by more than 0.5 voxel: < 0; by more than 5 voxels: exactly -1.
CheckCounts CheckAgainstAnalytic(const SyntheticScene& scene, const DepthImage& image, const TsdfGrid& grid) {
  CheckCounts counts;
  const double voxel = grid.voxel_m;
  const double trunc = kTsdfTruncationVoxels * voxel;
  const Eigen::Vector3d camera_W = image.X_WC.translation();
  for (int i = 0; i < grid.side; ++i) {
    for (int j = 0; j < grid.side; ++j) {
      for (int k = 0; k < grid.side; ++k) {
        const Eigen::Vector3d p = grid.VoxelCentre_W(i, j, k);
        const float value = grid.At(i, j, k);
        const double s = scene.Sdf(p);
        const bool visible = s > 0.0 && VisibleFromCamera(scene, image, p);
        const std::string where = "voxel (" + std::to_string(i) + ", " + std::to_string(j) + ", " +
                                  std::to_string(k) + ") sdf " + std::to_string(s) + " value " + std::to_string(value);
        // Near a surface point q that the ray through p itself hits (within 0.75 voxel): there the
        // projective distance equals the true one up to the ray's slant (not at grazing incidence).
        const Eigen::Vector3d g = scene.Gradient(p);
        if (std::abs(g.norm() - 1.0) < 1e-3 && std::abs(s) <= trunc) {
          const Eigen::Vector3d q = p - s * g.normalized();
          const Eigen::Vector3d ray = (p - camera_W).normalized();
          std::uint16_t label = 0;
          const Eigen::Vector3d h = camera_W + scene.Hit(camera_W, ray, &label) * ray;
          const double facing = g.normalized().dot(-ray);  // not grazing: pixel rays hit the same surface
          if ((h - q).norm() < 0.75 * voxel && facing > 0.5 && testing::InImage(image, p) &&
              VisibleFromCamera(scene, image, q + 1e-3 * g.normalized())) {
            ++counts.near_surface;
            EXPECT_NEAR(value * trunc, s, voxel) << where;
          }
        }
        if (visible && s > 5 * voxel) {
          ++counts.free_space;
          EXPECT_EQ(value, 1.0f) << where;
        }
        if (visible && s > 0.5 * voxel) {
          ++counts.positive;
          EXPECT_GT(value, 0.0f) << where;
        }
        if (s < -0.5 * voxel) {
          ++counts.inside;
          EXPECT_LT(value, 0.0f) << where;
        }
        if (s < -5 * voxel) {
          ++counts.deep_unobserved;
          EXPECT_EQ(value, -1.0f) << where;
        }
      }
    }
  }
  return counts;
}

TEST(TsdfIntegration, SphereSeenFromAboveMatchesAnalyticSdf) {
  SyntheticScene scene;
  scene.shapes.push_back(Sphere({0.55, 0.10, 0.06}, 0.06, 1));
  DepthImage image = MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
  RenderSynthetic(scene, &image);
  const TsdfGrid grid = IntegrateDepth(image, CubeOriginForTarget({0.55, 0.10, 0.06}, 0.0));
  ASSERT_EQ(grid.values.size(), 40u * 40u * 40u);
  const CheckCounts c = CheckAgainstAnalytic(scene, image, grid);
  std::cout << "checked voxels: near surface " << c.near_surface << ", free " << c.free_space << ", positive "
            << c.positive << ", inside " << c.inside << ", deep inside " << c.deep_unobserved << "\n";
  EXPECT_GT(c.near_surface, 1500);
  EXPECT_GT(c.free_space, 20000);
  EXPECT_GT(c.inside, 400);
  EXPECT_GT(c.deep_unobserved, 0);
}

TEST(TsdfIntegration, BoxSeenObliquelyMatchesAnalyticSdf) {
  SyntheticScene scene;
  scene.shapes.push_back(Box({0.50, 0.00, 0.06}, {0.05, 0.045, 0.06}, 1));
  DepthImage image = MakeCamera({0.25, -0.30, 0.60}, {0.50, 0.00, 0.06});
  RenderSynthetic(scene, &image);
  const TsdfGrid grid = IntegrateDepth(image, CubeOriginForTarget({0.50, 0.00, 0.06}, 0.0));
  const CheckCounts c = CheckAgainstAnalytic(scene, image, grid);
  std::cout << "checked voxels: near surface " << c.near_surface << ", free " << c.free_space << ", positive "
            << c.positive << ", inside " << c.inside << ", deep inside " << c.deep_unobserved << "\n";
  EXPECT_GT(c.near_surface, 500);
  EXPECT_GT(c.free_space, 15000);
  EXPECT_GT(c.inside, 1000);
  EXPECT_GT(c.deep_unobserved, 0);
}

TEST(TsdfIntegration, TableSurfaceIsNearZeroAtTheCubeBottom) {
  SyntheticScene scene;  // table only
  DepthImage image = MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
  RenderSynthetic(scene, &image);
  const TsdfGrid grid = IntegrateDepth(image, CubeOriginForTarget({0.55, 0.10, 0.0}, 0.0));
  // Layer k is (k + 0.5) voxels above the table: value (k + 0.5) / 4, clamped at 1.
  for (int k = 0; k < 6; ++k) {
    const float expected = std::min(1.0f, (k + 0.5f) / kTsdfTruncationVoxels);
    EXPECT_NEAR(grid.At(20, 20, k), expected, 1e-4) << "k = " << k;
    EXPECT_NEAR(grid.At(0, 39, k), expected, 1e-4) << "k = " << k;
  }
}

// Masked mode: pixels of the target give the full-scene value, any other pixel is free space.
TEST(TsdfIntegration, MaskedModeKeepsTargetAndFreesEverythingElse) {
  SyntheticScene scene;
  scene.shapes.push_back(Sphere({0.60, 0.14, 0.04}, 0.04, 1));
  scene.shapes.push_back(Box({0.50, 0.06, 0.04}, {0.03, 0.03, 0.04}, 2));
  DepthImage image = MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
  RenderSynthetic(scene, &image);
  const Eigen::Vector3d origin = CubeOriginForTarget({0.55, 0.10, 0.04}, 0.0);
  const TsdfGrid full = IntegrateDepth(image, origin, {}, 0);
  const TsdfGrid masked = IntegrateDepth(image, origin, {}, 2);
  const Eigen::Isometry3d X_CW = image.X_WC.inverse();
  int target_voxels = 0, freed_voxels = 0, freed_sphere_inside = 0;
  for (int i = 0; i < 40; ++i) {
    for (int j = 0; j < 40; ++j) {
      for (int k = 0; k < 40; ++k) {
        const Eigen::Vector3d p_C = X_CW * full.VoxelCentre_W(i, j, k);
        const long u = std::lround(image.fx_px * p_C.x() / p_C.z() + image.cx_px);
        const long v = std::lround(image.fy_px * p_C.y() / p_C.z() + image.cy_px);
        ASSERT_TRUE(u >= 0 && u < image.width_px && v >= 0 && v < image.height_px);
        if (image.mask[v * image.width_px + u] == 2) {
          ++target_voxels;
          EXPECT_EQ(masked.At(i, j, k), full.At(i, j, k));
        } else {
          ++freed_voxels;
          EXPECT_EQ(masked.At(i, j, k), 1.0f);
          if (scene.shapes[0].Sdf(full.VoxelCentre_W(i, j, k)) < -0.005) {
            ++freed_sphere_inside;
            EXPECT_LT(full.At(i, j, k), 0.0f);
          }
        }
      }
    }
  }
  EXPECT_GT(target_voxels, 2000);
  EXPECT_GT(freed_voxels, 40000);
  EXPECT_GT(freed_sphere_inside, 100);
}

TEST(TsdfIntegration, NoReturnIsUnobservedInFullModeAndFreeInMaskedMode) {
  SyntheticScene scene;
  scene.table = false;  // every ray misses: depth 0, mask 0
  DepthImage image = MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
  RenderSynthetic(scene, &image);
  const Eigen::Vector3d origin = CubeOriginForTarget({0.55, 0.10, 0.0}, 0.0);
  for (const float v : IntegrateDepth(image, origin, {}, 0).values) ASSERT_EQ(v, -1.0f);
  for (const float v : IntegrateDepth(image, origin, {}, 1).values) ASSERT_EQ(v, 1.0f);
}

TEST(TsdfIntegration, VoxelsOutsideTheImageOrBehindTheCameraAreUnobserved) {
  SyntheticScene scene;
  // A narrow image sees only the middle of the cube: the rest is -1 in both modes.
  DepthImage narrow = MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0}, 40, 30, 540.0);
  RenderSynthetic(scene, &narrow);
  const Eigen::Vector3d origin = CubeOriginForTarget({0.55, 0.10, 0.0}, 0.0);
  const TsdfGrid full = IntegrateDepth(narrow, origin);
  const TsdfGrid masked = IntegrateDepth(narrow, origin, {}, 1);
  EXPECT_EQ(full.At(0, 0, 0), -1.0f);
  EXPECT_EQ(masked.At(0, 0, 0), -1.0f);
  EXPECT_EQ(full.At(39, 39, 39), -1.0f);
  EXPECT_EQ(full.At(20, 20, 39), 1.0f);  // seen: 0.3 m above the table
  EXPECT_EQ(masked.At(20, 20, 39), 1.0f);
  // A camera inside the cube looking along +x_W: the half behind it is -1.
  DepthImage inside = MakeCamera({0.55, 0.10, 0.15}, {1.55, 0.10, 0.15});
  RenderSynthetic(scene, &inside);
  const TsdfGrid behind = IntegrateDepth(inside, origin, {}, 1);
  for (int i = 0; i < 19; ++i) EXPECT_EQ(behind.At(i, 20, 20), -1.0f) << i;
  EXPECT_EQ(behind.At(30, 20, 20), 1.0f);
}

TEST(TsdfIntegration, OptionsChangeTheGrid) {
  SyntheticScene scene;
  DepthImage image = MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
  RenderSynthetic(scene, &image);
  TsdfOptions options;
  options.side = 20;
  options.voxel_m = 0.01;
  options.truncation_voxels = 2;
  const TsdfGrid grid = IntegrateDepth(image, CubeOriginForTarget({0.55, 0.10, 0.0}, 0.0, options), options);
  EXPECT_EQ(grid.side, 20);
  EXPECT_EQ(grid.values.size(), 8000u);
  EXPECT_NEAR(grid.At(10, 10, 0), 0.25f, 1e-4);  // 5 mm above the table / 20 mm truncation
  EXPECT_NEAR(grid.At(10, 10, 1), 0.75f, 1e-4);
  EXPECT_EQ(grid.At(10, 10, 2), 1.0f);
}

}  // namespace
}  // namespace twinpick::planner::perception
