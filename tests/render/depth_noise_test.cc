// Depth-camera noise models (twin/render/depth_noise.h) on synthetic 640 x 480 frames, f = 540 px
// (no EGL): "none" is the identity, seeds decide, the axial spread follows sigma_z(z) and the
// surface angle, quantisation gives the disparity lattice, dropouts stay at depth steps, the mask
// boundary moves by at most mask_boundary_px, bad input throws naming the field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <opencv2/core.hpp>

#include "common/input_error.h"
#include "twin/render/depth_noise.h"

namespace twinpick::render {
namespace {

constexpr int kW = 640, kH = 480;
constexpr double kFx = 540.0;
const cv::Rect kSquare(220, 140, 200, 200);  // the near square of the step frame

// A fronto-parallel plane at z_m over the whole image.
cv::Mat Plane(double z_m) { return cv::Mat(kH, kW, CV_32FC1, cv::Scalar(z_m)); }

// A step: background at 1.0 m, kSquare at 0.8 m.
cv::Mat Step() {
  cv::Mat z = Plane(1.0);
  z(kSquare).setTo(0.8);
  return z;
}

// Labels: 1 = a large object, 2 = a smaller one touching 1 on its right, 3 = an isolated one,
// 4 = a 3 x 3 speck.
cv::Mat Labels() {
  cv::Mat mask = cv::Mat::zeros(kH, kW, CV_16UC1);
  mask(cv::Rect(100, 100, 220, 200)).setTo(1);
  mask(cv::Rect(320, 150, 80, 80)).setTo(2);
  mask(cv::Rect(480, 320, 60, 40)).setTo(3);
  mask(cv::Rect(50, 400, 3, 3)).setTo(4);
  return mask;
}

bool BitIdentical(const cv::Mat& a, const cv::Mat& b) {
  if (a.size() != b.size() || a.type() != b.type()) return false;
  for (int v = 0; v < a.rows; ++v) {
    if (std::memcmp(a.ptr(v), b.ptr(v), a.cols * a.elemSize()) != 0) return false;
  }
  return true;
}

// sigma_z(z) of a model without the angle gain.
double SigmaZ(const DepthNoiseModel& m, double z_m) {
  const double dz = z_m - m.axial_z0_m;
  return m.axial_a_m + m.axial_b_per_m * dz * dz;
}

// Mean and standard deviation of the valid (> 0) pixels; *valid: their count.
void ValidStats(const cv::Mat& z, double* mean, double* std_dev, int* valid) {
  double sum = 0.0, sum_sq = 0.0;
  *valid = 0;
  for (int v = 0; v < z.rows; ++v) {
    for (int u = 0; u < z.cols; ++u) {
      const double x = z.at<float>(v, u);
      if (x <= 0.0) continue;
      sum += x, sum_sq += x * x, ++*valid;
    }
  }
  *mean = sum / *valid;
  *std_dev = std::sqrt(std::max(0.0, sum_sq / *valid - *mean * *mean));
}

// Chebyshev distance from (u, v) to the border of kSquare (inside or outside).
int DistanceToSquareEdge(int u, int v) {
  const int du_out = std::max({kSquare.x - u, u - (kSquare.x + kSquare.width - 1), 0});
  const int dv_out = std::max({kSquare.y - v, v - (kSquare.y + kSquare.height - 1), 0});
  if (du_out > 0 || dv_out > 0) return std::max(du_out, dv_out) - 1;  // 0: the pixel next to it
  return std::min({u - kSquare.x, kSquare.x + kSquare.width - 1 - u, v - kSquare.y,
                   kSquare.y + kSquare.height - 1 - v});
}

// The error a test expects: InputError whose message names `field`.
template <typename F>
void ExpectInputError(F&& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "no twinpick::InputError for " << field;
  } catch (const twinpick::InputError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(DepthNoiseTest, NamesRoundTrip) {
  const std::vector<std::string> expected = {"none", "kinect", "d435"};
  EXPECT_EQ(DepthNoiseNames(), expected);
  for (const std::string& name : DepthNoiseNames()) EXPECT_EQ(DepthNoiseByName(name).name, name);
  EXPECT_TRUE(DepthNoiseByName("none").IsNone());
  EXPECT_FALSE(DepthNoiseByName("kinect").IsNone());
}

TEST(DepthNoiseTest, NoneLeavesFrameBitIdentical) {
  cv::Mat depth = Step();
  depth(cv::Rect(0, 0, 10, 10)).setTo(0.0);  // some no-return pixels too
  cv::Mat mask = Labels();
  const cv::Mat depth0 = depth.clone(), mask0 = mask.clone();
  ApplyDepthNoise(DepthNoiseByName("none"), 123, kFx, &depth, &mask);
  EXPECT_TRUE(BitIdentical(depth, depth0));
  EXPECT_TRUE(BitIdentical(mask, mask0));
}

TEST(DepthNoiseTest, SameSeedSameFrameOtherSeedOther) {
  for (const char* name : {"kinect", "d435"}) {
    SCOPED_TRACE(name);
    const DepthNoiseModel model = DepthNoiseByName(name);
    cv::Mat d1 = Step(), d2 = Step(), d3 = Step();
    cv::Mat m1 = Labels(), m2 = Labels(), m3 = Labels();
    ApplyDepthNoise(model, 42, kFx, &d1, &m1);
    ApplyDepthNoise(model, 42, kFx, &d2, &m2);
    ApplyDepthNoise(model, 43, kFx, &d3, &m3);
    EXPECT_TRUE(BitIdentical(d1, d2));
    EXPECT_TRUE(BitIdentical(m1, m2));
    // Another seed: many depths differ (two draws often share a quantisation level).
    EXPECT_GT(cv::countNonZero(d1 != d3), kW * kH / 4);
    EXPECT_FALSE(BitIdentical(m1, m3));
  }
}

// A flat plane seen straight on: the spread of the valid depths is sigma_z(z) (the quantisation
// included), within 15 %, for both models at 0.5 m and 1.0 m; no bias beyond a fraction of it.
TEST(DepthNoiseTest, AxialSpreadOfAPlaneMatchesSigmaZ) {
  for (const char* name : {"kinect", "d435"}) {
    const DepthNoiseModel model = DepthNoiseByName(name);
    for (double z_m : {0.5, 1.0}) {
      SCOPED_TRACE(std::string(name) + " at " + std::to_string(z_m) + " m");
      cv::Mat depth = Plane(z_m);
      ApplyDepthNoise(model, 7, kFx, &depth, nullptr);
      double mean = 0.0, std_dev = 0.0;
      int valid = 0;
      ValidStats(depth, &mean, &std_dev, &valid);
      const double sigma = SigmaZ(model, z_m);
      EXPECT_NEAR(std_dev / sigma, 1.0, 0.15) << "std " << std_dev << " m, sigma_z " << sigma << " m";
      EXPECT_NEAR(mean, z_m, 0.2 * sigma);
      // The random dropouts alone remove about random_dropout of the pixels.
      const double dropped = 1.0 - static_cast<double>(valid) / (kW * kH);
      EXPECT_NEAR(dropped, model.random_dropout, 0.15 * model.random_dropout);
    }
  }
}

// A plane tilted 70 deg about the camera's y axis (normal at 70 deg to the optical axis, the same
// for every pixel; 0.6..1.3 m, neighbours < edge_jump_m apart): without lateral noise or
// quantisation, residual / sigma_z(z) has the spread of the angle gain 1 + g ((70 - 60) / 30)^2.
TEST(DepthNoiseTest, AxialSpreadGrowsWithSurfaceAngle) {
  DepthNoiseModel model = DepthNoiseByName("kinect");
  model.lateral_px = 0.0;
  model.baseline_m = 0.0, model.disparity_step_px = 0.0, model.occlusion_shadow = false;
  model.edge_dropout = 0.0, model.random_dropout = 0.0;
  const double theta = 70.0 * M_PI / 180.0;
  const double d_m = std::cos(theta);  // plane n . p = d, depth 1 m at the image centre
  cv::Mat depth(kH, kW, CV_32FC1);
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const double x = (u - 0.5 * (kW - 1)) / kFx;
      const double z = d_m / (std::cos(theta) + std::sin(theta) * x);
      depth.at<float>(v, u) = z > 0.6 && z < 1.3 ? static_cast<float>(z) : 0.0f;
    }
  }
  const cv::Mat clean = depth.clone();
  ApplyDepthNoise(model, 11, kFx, &depth, nullptr);
  double sum_sq = 0.0;
  int n = 0;
  for (int v = 1; v < kH - 1; ++v) {
    for (int u = 1; u < kW - 1; ++u) {
      const double z = clean.at<float>(v, u);
      if (z <= 0.0 || clean.at<float>(v, u - 1) <= 0.0 || clean.at<float>(v, u + 1) <= 0.0) continue;
      const double r = (depth.at<float>(v, u) - z) / SigmaZ(model, z);
      sum_sq += r * r, ++n;
    }
  }
  ASSERT_GT(n, 10000);
  const double expected_gain = 1.0 + model.axial_angle_gain * (10.0 / 30.0) * (10.0 / 30.0);
  EXPECT_NEAR(std::sqrt(sum_sq / n) / expected_gain, 1.0, 0.1);
}

// Every valid depth is fx b / (k step) for an integer k; neighbouring levels of a plane at 1 m
// are z^2 step / (fx b) apart (3.1 mm for the Kinect at f = 540 px).
TEST(DepthNoiseTest, QuantisationGivesDisparityLevels) {
  const DepthNoiseModel model = DepthNoiseByName("kinect");
  cv::Mat depth = Plane(1.0);
  ApplyDepthNoise(model, 5, kFx, &depth, nullptr);
  const double fb = kFx * model.baseline_m;
  std::map<long, int> count_of_level;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const double z = depth.at<float>(v, u);
      if (z <= 0.0) continue;
      const double k = fb / (z * model.disparity_step_px);
      ASSERT_NEAR(k, std::round(k), 2e-3) << "depth " << z << " m at (" << u << ", " << v << ")";
      ++count_of_level[std::lround(k)];
    }
  }
  ASSERT_GE(count_of_level.size(), 3u);
  // The two most populated levels are adjacent; their depth difference is the step.
  std::vector<std::pair<int, long>> by_count;
  for (const auto& [k, c] : count_of_level) by_count.push_back({c, k});
  std::sort(by_count.rbegin(), by_count.rend());
  const long k1 = by_count[0].second, k2 = by_count[1].second;
  EXPECT_EQ(std::abs(k1 - k2), 1);
  const double z1 = fb / (k1 * model.disparity_step_px), z2 = fb / (k2 * model.disparity_step_px);
  const double expected_step_m = 1.0 * 1.0 * model.disparity_step_px / fb;
  EXPECT_NEAR(std::abs(z1 - z2), expected_step_m, 0.05 * expected_step_m);
  EXPECT_NEAR(expected_step_m, 0.0031, 0.0002);
}

// Without random dropouts, every invalid pixel is at the square's border: within edge_radius_px,
// or in the occlusion shadow left of the square, at most fx b (1/0.8 - 1/1.0) px wide.
TEST(DepthNoiseTest, EdgeDropoutsOnlyNearADepthStep) {
  for (const char* name : {"kinect", "d435"}) {
    SCOPED_TRACE(name);
    DepthNoiseModel model = DepthNoiseByName(name);
    model.random_dropout = 0.0;
    cv::Mat depth = Step();
    ApplyDepthNoise(model, 3, kFx, &depth, nullptr);
    const double shadow_px = kFx * model.baseline_m * (1.0 / 0.8 - 1.0 / 1.0);
    int invalid = 0, in_shadow = 0;
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) {
        if (depth.at<float>(v, u) > 0.0f) continue;
        ++invalid;
        const int d = DistanceToSquareEdge(u, v);
        const bool beside_left_edge = u < kSquare.x && u >= kSquare.x - std::ceil(shadow_px) &&
                                      v >= kSquare.y && v < kSquare.y + kSquare.height;
        if (beside_left_edge) {
          ++in_shadow;
          continue;
        }
        ASSERT_LT(d, model.edge_radius_px) << "invalid pixel (" << u << ", " << v << ") " << d << " px from the step";
      }
    }
    // The shadow band is there (most of it) and some border pixels dropped.
    EXPECT_GE(in_shadow, 0.9 * std::floor(shadow_px) * kSquare.height);
    EXPECT_GT(invalid - in_shadow, 100);
  }
}

// The D435's flying pixels lie between the two depths and only at the step; elsewhere each depth
// stays within 6 sigma_z of the truth.
TEST(DepthNoiseTest, FlyingPixelsOnlyAtADepthStep) {
  DepthNoiseModel model = DepthNoiseByName("d435");
  model.lateral_px = 0.0;
  cv::Mat depth = Step();
  const cv::Mat clean = depth.clone();
  ApplyDepthNoise(model, 9, kFx, &depth, nullptr);
  int flying = 0;
  for (int v = 0; v < kH; ++v) {
    for (int u = 0; u < kW; ++u) {
      const double z = depth.at<float>(v, u), z0 = clean.at<float>(v, u);
      if (z <= 0.0) continue;
      const double q_m = z0 * z0 * model.disparity_step_px / (kFx * model.baseline_m);
      if (std::abs(z - z0) <= 6.0 * SigmaZ(model, z0) + q_m) continue;
      ++flying;
      EXPECT_LT(DistanceToSquareEdge(u, v), model.edge_radius_px) << "(" << u << ", " << v << ")";
      EXPECT_GT(z, 0.8 - 6.0 * SigmaZ(model, 0.8));
      EXPECT_LT(z, 1.0 + 6.0 * SigmaZ(model, 1.0));
    }
  }
  EXPECT_GT(flying, 50);
}

// Over many seeds: every changed label is within mask_boundary_px of an original boundary, the
// interior of the large object keeps its label, both erosions and dilations happen, the boundary
// always moves, and no object disappears.
TEST(DepthNoiseTest, MaskBoundaryMovesByAtMostTheBound) {
  const DepthNoiseModel model = DepthNoiseByName("kinect");
  const int r = model.mask_boundary_px;
  ASSERT_EQ(r, 3);
  const cv::Mat original = Labels();
  const int area1 = cv::countNonZero(original == 1);
  int grew = 0, shrank = 0;
  for (std::uint64_t seed = 1; seed <= 24; ++seed) {
    SCOPED_TRACE(seed);
    cv::Mat depth = Plane(0.8), mask = original.clone();
    ApplyDepthNoise(model, seed, kFx, &depth, &mask);
    int changed = 0;
    for (int v = 0; v < kH; ++v) {
      for (int u = 0; u < kW; ++u) {
        const std::uint16_t was = original.at<std::uint16_t>(v, u);
        if (mask.at<std::uint16_t>(v, u) == was) continue;
        ++changed;
        // Some original pixel with another label within r (Chebyshev).
        bool near_boundary = false;
        for (int dv = -r; dv <= r && !near_boundary; ++dv) {
          for (int du = -r; du <= r && !near_boundary; ++du) {
            const int uu = u + du, vv = v + dv;
            if (uu < 0 || vv < 0 || uu >= kW || vv >= kH) continue;
            near_boundary = original.at<std::uint16_t>(vv, uu) != was;
          }
        }
        ASSERT_TRUE(near_boundary) << "label changed at (" << u << ", " << v << "), more than " << r << " px inside";
      }
    }
    EXPECT_GT(changed, 0);
    // The large object's interior (more than r from its boundary) keeps label 1.
    const cv::Rect interior(100 + r + 1, 100 + r + 1, 220 - 2 * (r + 1), 200 - 2 * (r + 1));
    EXPECT_EQ(cv::countNonZero(mask(interior) != 1), 0);
    for (int label = 1; label <= 4; ++label) EXPECT_GT(cv::countNonZero(mask == label), 0) << "label " << label;
    const int area = cv::countNonZero(mask == 1);
    grew += area > area1, shrank += area < area1;
  }
  EXPECT_GT(grew, 0);
  EXPECT_GT(shrank, 0);
}

// Bad input throws twinpick::InputError naming the field, before the frame changes.
TEST(DepthNoiseTest, BadInputNamesTheField) {
  const DepthNoiseModel kinect = DepthNoiseByName("kinect");
  ExpectInputError([] { DepthNoiseByName("kinnect"); }, "model");
  ExpectInputError([] { DepthNoiseByName("kinnect"); }, "--depth-noise");
  ExpectInputError([] { DepthNoiseByName(""); }, "use none, kinect or d435");
  // Depth: wrong type, empty, null.
  ExpectInputError([&] {
    cv::Mat d(kH, kW, CV_64FC1, cv::Scalar(1.0));
    ApplyDepthNoise(kinect, 1, kFx, &d, nullptr);
  }, "depth_m");
  ExpectInputError([&] {
    cv::Mat d;
    ApplyDepthNoise(kinect, 1, kFx, &d, nullptr);
  }, "depth_m");
  ExpectInputError([&] { ApplyDepthNoise(kinect, 1, kFx, nullptr, nullptr); }, "depth_m");
  // Mask: wrong type, wrong size.
  ExpectInputError([&] {
    cv::Mat d = Plane(1.0), m = cv::Mat::zeros(kH, kW, CV_8UC1);
    ApplyDepthNoise(kinect, 1, kFx, &d, &m);
  }, "mask");
  ExpectInputError([&] {
    cv::Mat d = Plane(1.0), m = cv::Mat::zeros(kH / 2, kW, CV_16UC1);
    ApplyDepthNoise(kinect, 1, kFx, &d, &m);
  }, "mask");
  // Focal length.
  for (double fx : {0.0, -540.0, std::numeric_limits<double>::quiet_NaN()}) {
    ExpectInputError([&] {
      cv::Mat d = Plane(1.0);
      ApplyDepthNoise(kinect, 1, fx, &d, nullptr);
    }, "fx_px");
  }
  // Invalid model parameters.
  ExpectInputError([&] {
    DepthNoiseModel m = kinect;
    m.edge_dropout = 1.5;
    cv::Mat d = Plane(1.0);
    ApplyDepthNoise(m, 1, kFx, &d, nullptr);
  }, "model.edge_dropout");
  ExpectInputError([&] {
    DepthNoiseModel m = kinect;
    m.baseline_m = 0.0;
    cv::Mat d = Plane(1.0);
    ApplyDepthNoise(m, 1, kFx, &d, nullptr);
  }, "model.occlusion_shadow");
  // A NaN or negative depth: the error names depth_m and nothing has changed.
  for (float bad : {std::numeric_limits<float>::quiet_NaN(), -0.5f, std::numeric_limits<float>::infinity()}) {
    cv::Mat d = Plane(1.0), m = Labels();
    d.at<float>(kH - 1, kW - 1) = bad;
    const cv::Mat d0 = d.clone(), m0 = m.clone();
    ExpectInputError([&] { ApplyDepthNoise(kinect, 1, kFx, &d, &m); }, "depth_m");
    EXPECT_TRUE(BitIdentical(d, d0));
    EXPECT_TRUE(BitIdentical(m, m0));
  }
}

}  // namespace
}  // namespace twinpick::render
