// TsdfGrid geometry (voxel centres, VoxelOf, trilinear Sample), cube placement, bad input and the
// perception input built from one image.
#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "planner/perception/tsdf.h"
#include "tests/perception/synthetic_scene.h"
#include "common/input_error.h"

namespace twinpick::planner::perception {
namespace {

// A grid whose voxel-centre values are the linear function a.p + b.
TsdfGrid LinearGrid(const Eigen::Vector3d& a, double b) {
  TsdfGrid grid;
  grid.origin_W_m = {0.1, -0.2, 0.0};
  grid.values.resize(40 * 40 * 40);
  for (int i = 0; i < 40; ++i)
    for (int j = 0; j < 40; ++j)
      for (int k = 0; k < 40; ++k) grid.values[grid.Index(i, j, k)] = static_cast<float>(a.dot(grid.VoxelCentre_W(i, j, k)) + b);
  return grid;
}

TEST(TsdfGrid, CubeIsCentredOnTheTargetAndStandsOnTheTable) {
  const Eigen::Vector3d origin = CubeOriginForTarget({0.5, 0.1, 0.03}, 0.0);
  EXPECT_TRUE(origin.isApprox(Eigen::Vector3d(0.35, -0.05, 0.0), 1e-12));
  TsdfGrid grid;
  grid.origin_W_m = origin;
  EXPECT_TRUE(grid.Centre_W().isApprox(Eigen::Vector3d(0.5, 0.1, 0.15), 1e-12));
  EXPECT_TRUE(grid.VoxelCentre_W(0, 0, 0).isApprox(origin + Eigen::Vector3d::Constant(0.00375), 1e-12));
  EXPECT_TRUE(grid.VoxelCentre_W(39, 2, 5).isApprox(origin + 0.0075 * Eigen::Vector3d(39.5, 2.5, 5.5), 1e-12));
  EXPECT_EQ(grid.Index(1, 2, 3), (1 * 40 + 2) * 40 + 3);
  EXPECT_NEAR(CubeOriginForTarget({0.5, 0.1, 0.03}, 0.02).z(), 0.02, 1e-12);
}

TEST(TsdfGrid, VoxelOfInvertsVoxelCentreAndRejectsOutsidePoints) {
  TsdfGrid grid;
  grid.origin_W_m = {0.1, -0.2, 0.0};
  int i = -1, j = -1, k = -1;
  for (const auto& ijk : {Eigen::Vector3i(0, 0, 0), Eigen::Vector3i(39, 39, 39), Eigen::Vector3i(3, 17, 28)}) {
    ASSERT_TRUE(grid.VoxelOf(grid.VoxelCentre_W(ijk.x(), ijk.y(), ijk.z()), &i, &j, &k));
    EXPECT_EQ(Eigen::Vector3i(i, j, k), ijk);
  }
  // Just inside the lower corner; the upper faces belong to no voxel.
  ASSERT_TRUE(grid.VoxelOf(grid.origin_W_m + Eigen::Vector3d::Constant(1e-9), &i, &j, &k));
  EXPECT_EQ(Eigen::Vector3i(i, j, k), Eigen::Vector3i(0, 0, 0));
  EXPECT_FALSE(grid.VoxelOf(grid.origin_W_m + Eigen::Vector3d(0.3, 0.1, 0.1), &i, &j, &k));
  EXPECT_FALSE(grid.VoxelOf(grid.origin_W_m + Eigen::Vector3d(0.1, -1e-9, 0.1), &i, &j, &k));
  EXPECT_FALSE(grid.VoxelOf(Eigen::Vector3d(NAN, 0.0, 0.0), &i, &j, &k));
}

TEST(TsdfGrid, SampleIsTrilinearAndClampsAtTheBorder) {
  const Eigen::Vector3d a(2.0, -3.0, 5.0);
  const TsdfGrid grid = LinearGrid(a, 0.25);
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> inner(0.00375, 0.3 - 0.00375);
  for (int n = 0; n < 200; ++n) {
    const Eigen::Vector3d p = grid.origin_W_m + Eigen::Vector3d(inner(rng), inner(rng), inner(rng));
    EXPECT_NEAR(grid.Sample(p), a.dot(p) + 0.25, 1e-5);
  }
  // Exactly at a voxel centre: that voxel's value.
  EXPECT_FLOAT_EQ(grid.Sample(grid.VoxelCentre_W(4, 5, 6)), grid.At(4, 5, 6));
  // Outside the cube: the value at the nearest point of the centres' box.
  const Eigen::Vector3d below = grid.VoxelCentre_W(10, 10, 0) - Eigen::Vector3d(0, 0, 0.5);
  EXPECT_NEAR(grid.Sample(below), grid.At(10, 10, 0), 1e-5);
  const Eigen::Vector3d far_corner = grid.origin_W_m + Eigen::Vector3d::Constant(5.0);
  EXPECT_NEAR(grid.Sample(far_corner), grid.At(39, 39, 39), 1e-5);
}

DepthImage FlatImage() {
  DepthImage image = testing::MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0}, 64, 48, 54.0);
  image.depth_m.assign(64 * 48, 0.85f);
  image.mask.assign(64 * 48, 0);
  return image;
}

TEST(TsdfGrid, BadInputThrowsInputError) {
  const Eigen::Vector3d origin = CubeOriginForTarget({0.55, 0.10, 0.0}, 0.0);
  std::string why;
  ASSERT_TRUE(FlatImage().IsValid(&why)) << why;
  EXPECT_NO_THROW(IntegrateDepth(FlatImage(), origin));
  DepthImage image = FlatImage();
  image.depth_m.pop_back();
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.mask.resize(10);
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.fx_px = 0.0;
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.depth_m[5] = -0.1f;
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.depth_m[7] = NAN;
  EXPECT_FALSE(image.IsValid(&why));
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.depth_m[7] = INFINITY;
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.width_px = 0;
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  image = FlatImage();
  image.X_WC.linear() *= 2.0;
  EXPECT_THROW(IntegrateDepth(image, origin), twinpick::InputError);
  // Masked mode needs a mask.
  image = FlatImage();
  image.mask.clear();
  EXPECT_NO_THROW(IntegrateDepth(image, origin));
  EXPECT_THROW(IntegrateDepth(image, origin, {}, 1), twinpick::InputError);
  EXPECT_THROW(BuildPerceptionInput(image, 0, {0.55, 0.10, 0.0}), twinpick::InputError);
  EXPECT_THROW(BuildPerceptionInput(FlatImage(), -1, {0.55, 0.10, 0.0}), twinpick::InputError);
  EXPECT_THROW(BuildPerceptionInput(FlatImage(), 0, {NAN, 0.10, 0.0}), twinpick::InputError);
  // Options.
  TsdfOptions options;
  options.side = 1;
  EXPECT_THROW(IntegrateDepth(FlatImage(), origin, options), twinpick::InputError);
  options = {};
  options.voxel_m = 0.0;
  EXPECT_THROW(IntegrateDepth(FlatImage(), origin, options), twinpick::InputError);
  options = {};
  options.truncation_voxels = 0;
  EXPECT_FALSE(options.IsValid(&why));
  EXPECT_THROW(IntegrateDepth(FlatImage(), origin, options), twinpick::InputError);
  // The message names the source and the field.
  try {
    image = FlatImage();
    image.fy_px = -1.0;
    IntegrateDepth(image, origin);
    FAIL() << "no throw";
  } catch (const twinpick::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("depth image"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("focal"), std::string::npos) << e.what();
  }
}

TEST(PerceptionInput, BothVolumesOnTheTargetCubeAndTheTargetCloudOnItsSurface) {
  testing::SyntheticScene scene;
  scene.shapes.push_back({false, {0.60, 0.14, 0.04}, 0.04, {}, 1});
  scene.shapes.push_back({true, {0.50, 0.06, 0.04}, 0.0, {0.03, 0.03, 0.04}, 2});
  DepthImage image = testing::MakeCamera({0.55, 0.10, 0.85}, {0.55, 0.10, 0.0});
  testing::RenderSynthetic(scene, &image);
  const Eigen::Vector3d p_target(0.50, 0.06, 0.04);
  const PerceptionInput input = BuildPerceptionInput(image, 1, p_target);
  const Eigen::Vector3d origin = CubeOriginForTarget(p_target, 0.0);
  EXPECT_TRUE(input.scene.origin_W_m.isApprox(origin));
  EXPECT_TRUE(input.target.origin_W_m.isApprox(origin));
  EXPECT_TRUE(input.p_target_W_m.isApprox(p_target));
  EXPECT_EQ(input.scene.values, IntegrateDepth(image, origin, {}, 0).values);
  EXPECT_EQ(input.target.values, IntegrateDepth(image, origin, {}, 2).values);
  EXPECT_NE(input.scene.values, input.target.values);
  int target_pixels = 0;
  for (const auto label : image.mask) target_pixels += label == 2;
  ASSERT_GT(target_pixels, 1000);
  ASSERT_EQ(static_cast<int>(input.target_cloud_W_m.size()), target_pixels);
  for (const auto& p : input.target_cloud_W_m) ASSERT_LT(std::abs(scene.shapes[1].Sdf(p)), 1e-4) << p.transpose();
}

}  // namespace
}  // namespace twinpick::planner::perception
