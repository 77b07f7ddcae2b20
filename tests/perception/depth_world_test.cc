// The collision world from depth (issue 10): observed surfaces and their shadows, the target
// apart, the table and everything outside the region left out, the perceived object's extent.
// Frames are ray-cast analytically (tests/perception/synthetic_scene.h; no EGL).
#include "planner/perception/depth_world.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <gtest/gtest.h>

#include "tests/perception/synthetic_scene.h"
#include "common/input_error.h"

namespace twinpick::planner::perception {
namespace {

// An axis-aligned box from its corners, with a mask label.
testing::SyntheticShape Box(const Eigen::Vector3d& lo, const Eigen::Vector3d& hi, std::uint16_t label) {
  testing::SyntheticShape s;
  s.is_box = true;
  s.centre_W_m = 0.5 * (lo + hi);
  s.half_W_m = 0.5 * (hi - lo);
  s.label = label;
  return s;
}

// A 320 x 240 pinhole camera (f = 300 px) at p_W looking at lookat_W; the shapes on the table.
DepthImage Render(const Eigen::Vector3d& p_W, const Eigen::Vector3d& lookat_W,
                  const std::vector<testing::SyntheticShape>& shapes, int w = 320, int h = 240, double f = 300.0) {
  testing::SyntheticScene scene;
  scene.shapes = shapes;
  DepthImage img = testing::MakeCamera(p_W, lookat_W, w, h, f);
  testing::RenderSynthetic(scene, &img);
  return img;
}

bool Near(const std::vector<Eigen::Vector3d>& voxels, const Eigen::Vector3d& p, double r) {
  for (const Eigen::Vector3d& c : voxels)
    if ((c - p).norm() <= r) return true;
  return false;
}

// p lies inside the occupied set: the boundary voxels of its column reach above and below it
// (the world returns only boundary voxels; an enclosed point is interior).
bool Enclosed(const std::vector<Eigen::Vector3d>& voxels, const Eigen::Vector3d& p, double voxel_m = 0.01) {
  bool above = false, below = false;
  for (const Eigen::Vector3d& c : voxels) {
    if (std::abs(c.x() - p.x()) > 0.5 * voxel_m || std::abs(c.y() - p.y()) > 0.5 * voxel_m) continue;
    above = above || c.z() >= p.z() - 0.5 * voxel_m;
    below = below || c.z() <= p.z() + 0.5 * voxel_m;
  }
  return above && below;
}

DepthWorldOptions Options() {
  DepthWorldOptions o;
  o.pixel_stride = 1;
  SetPickRegion(Eigen::Vector2d(0.5, 0.0), 0.30, 0.10, 0.0, 0.45, &o);
  return o;
}

TEST(DepthWorld, TopDownBoxIsOccupiedDownToTheTableTargetApart) {
  const auto target = Box({0.46, -0.03, 0.0}, {0.54, 0.03, 0.10}, 1);
  const auto other = Box({0.40, 0.08, 0.0}, {0.46, 0.14, 0.05}, 2);
  const DepthImage img = Render({0.5, 0.0, 1.0}, {0.5, 0.0, 0.0}, {target, other});
  const DepthWorld w = BuildDepthWorld({img}, 1, 0.0, Options());
  ASSERT_FALSE(w.target_voxels_W.empty());
  ASSERT_FALSE(w.obstacle_voxels_W.empty());
  // The other box's top and its hidden sides down to the table are obstacles, not target.
  EXPECT_TRUE(Enclosed(w.obstacle_voxels_W, {0.435, 0.115, 0.03}));   // inside the other box
  EXPECT_TRUE(Near(w.obstacle_voxels_W, {0.40, 0.11, 0.01}, 0.012));   // a side face, at the table
  EXPECT_FALSE(Near(w.obstacle_voxels_W, {0.50, 0.0, 0.095}, 0.015));  // the target's top is not an obstacle
  // The target: top and sides down to the table; nothing above it, nothing beside it.
  EXPECT_TRUE(Near(w.target_voxels_W, {0.50, 0.0, 0.10}, 0.011));
  EXPECT_TRUE(Near(w.target_voxels_W, {0.46, 0.0, 0.01}, 0.012));
  EXPECT_TRUE(Enclosed(w.target_voxels_W, {0.505, 0.005, 0.05}));
  EXPECT_FALSE(Near(w.target_voxels_W, {0.50, 0.0, 0.13}, 0.015));
  EXPECT_FALSE(Near(w.target_voxels_W, {0.60, 0.0, 0.01}, 0.02));
  // The table itself is not occupied; every voxel lies inside the region.
  for (const auto& p : w.obstacle_voxels_W) {
    EXPECT_GT(p.z(), 0.0);
    EXPECT_TRUE(p.x() >= 0.25 && p.x() <= 0.75 && p.y() >= -0.25 && p.y() <= 0.25) << p.transpose();
  }
  // The perceived object: footprint centre, height, box.
  const PerceivedObject o = PerceiveObject(w);
  ASSERT_TRUE(o.ok);
  EXPECT_NEAR(o.footprint_centre_W_m.x(), 0.50, 0.005);
  EXPECT_NEAR(o.footprint_centre_W_m.y(), 0.00, 0.005);
  EXPECT_NEAR(o.height_m, 0.10, 0.003);
  EXPECT_NEAR(o.min_W_m.x(), 0.46, 0.011);
  EXPECT_NEAR(o.max_W_m.x(), 0.54, 0.011);
  EXPECT_NEAR(o.max_W_m.z(), 0.10, 0.011);
}

TEST(DepthWorld, TheHiddenSpaceBehindATallObjectIsOccupied) {
  // An oblique camera on the -x side: the far side of the tall box (+x) and the table behind it
  // are unseen; the shadow must cover them so that no motion passes there.
  const auto tall = Box({0.48, -0.02, 0.0}, {0.52, 0.02, 0.20}, 2);
  const DepthImage img = Render({0.0, 0.0, 0.6}, {0.5, 0.0, 0.05}, {tall});
  const DepthWorld w = BuildDepthWorld({img}, 1, 0.0, Options());
  EXPECT_TRUE(Enclosed(w.obstacle_voxels_W, {0.535, 0.005, 0.105}));  // just behind the far face
  EXPECT_TRUE(Enclosed(w.obstacle_voxels_W, {0.605, 0.005, 0.025}));  // the table's shadowed strip
  EXPECT_FALSE(Enclosed(w.obstacle_voxels_W, {0.405, 0.005, 0.105})); // in front of it: seen free
  EXPECT_FALSE(Near(w.obstacle_voxels_W, {0.40, 0.0, 0.10}, 0.02));
}

TEST(DepthWorld, BadInputIsAnInputErrorNamingTheField) {
  DepthImage img = Render({0.5, 0.0, 1.0}, {0.5, 0.0, 0.0}, {}, 32, 24, 30.0);
  DepthImage no_mask = img;
  no_mask.mask.clear();
  try {
    BuildDepthWorld({no_mask}, 1, 0.0, Options());
    FAIL() << "no error";
  } catch (const twinpick::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("frames[0].mask"), std::string::npos) << e.what();
  }
  EXPECT_THROW(BuildDepthWorld({}, 1, 0.0, Options()), twinpick::InputError);
  DepthWorldOptions bad = Options();
  bad.voxel_m = 0.0;
  EXPECT_THROW(BuildDepthWorld({img}, 1, 0.0, bad), twinpick::InputError);
  DepthImage nan = img;
  nan.depth_m[3] = std::numeric_limits<float>::quiet_NaN();
  EXPECT_THROW(BuildDepthWorld({nan}, 1, 0.0, Options()), twinpick::InputError);
  // Nothing seen of the target: no perceived object (a status, not an exception).
  EXPECT_FALSE(PerceiveObject(BuildDepthWorld({img}, 1, 0.0, Options())).ok);
}

}  // namespace
}  // namespace twinpick::planner::perception
