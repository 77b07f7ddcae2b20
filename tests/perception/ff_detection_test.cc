// FF detection on hand-made detector volumes: one peak, two peaks in both orders, suppression,
// threshold, the cap, degenerate heads and bad input.
#include <cmath>

#include <gtest/gtest.h>

#include "planner/grasp/ff_detection.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

constexpr int kSide = 40;

// Empty volumes: validness 0, identity rotation, width 5 cm, GRS 10 N.
learning::DetectorVolumes EmptyVolumes() {
  learning::DetectorVolumes v;
  v.origin_W_m = {0.4, -0.05, 0.0};
  const int n = kSide * kSide * kSide;
  v.validness.assign(n, 0.0f);
  v.grs_N.assign(n, 10.0f);
  v.width_m.assign(n, 0.05f);
  v.quat_wxyz.assign(4 * n, 0.0f);
  for (int i = 0; i < n; ++i) v.quat_wxyz[4 * i] = 1.0f;
  v.scene_embedding.assign(learning::kSceneEmbeddingSize, 0.0f);
  return v;
}

int Index(int i, int j, int k) { return (i * kSide + j) * kSide + k; }

// Validness value in the (2h+1)^3 cube around (i, j, k).
void Blob(learning::DetectorVolumes* v, int i, int j, int k, int h, float value) {
  for (int a = i - h; a <= i + h; ++a)
    for (int b = j - h; b <= j + h; ++b)
      for (int c = k - h; c <= k + h; ++c) v->validness[Index(a, b, c)] = value;
}

// Sum of the normalised Gaussian kernel (sigma 1, radius 3) over [-h, h]: the blurred value at
// the centre of a blob of half size h is value * this^3.
double KernelMass(int h) {
  double total = 0.0, inside = 0.0;
  for (int t = -3; t <= 3; ++t) {
    const double w = std::exp(-0.5 * t * t);
    total += w;
    if (std::abs(t) <= h) inside += w;
  }
  return inside / total;
}

TEST(FfDetection, OnePeakGivesOneGraspAtItsCentreWithItsHeads) {
  learning::DetectorVolumes v = EmptyVolumes();
  Blob(&v, 10, 20, 30, 3, 1.0f);
  const int c = Index(10, 20, 30);
  // A quaternion of norm 2 (the head is not normalised): 90 deg about x_W.
  const double s = std::sqrt(0.5);
  v.quat_wxyz[4 * c + 0] = static_cast<float>(2 * s);
  v.quat_wxyz[4 * c + 1] = static_cast<float>(2 * s);
  v.quat_wxyz[4 * c + 2] = 0.0f;
  v.quat_wxyz[4 * c + 3] = 0.0f;
  v.width_m[c] = 0.042f;
  v.grs_N[c] = 27.5f;
  const auto grasps = DetectFfGrasps(v);
  ASSERT_EQ(grasps.size(), 1u);
  const FfGrasp& g = grasps[0];
  EXPECT_EQ(g.i, 10);
  EXPECT_EQ(g.j, 20);
  EXPECT_EQ(g.k, 30);
  EXPECT_NEAR(g.quality, std::pow(KernelMass(3), 3), 1e-5);
  EXPECT_NEAR(g.width_m, 0.042, 1e-7);
  EXPECT_NEAR(g.grs_N, 27.5, 1e-6);
  EXPECT_TRUE(g.X_WH.translation().isApprox(v.origin_W_m + 0.0075 * Eigen::Vector3d(10.5, 20.5, 30.5), 1e-12));
  const Eigen::Matrix3d R_expected = Eigen::AngleAxisd(M_PI / 2, Eigen::Vector3d::UnitX()).toRotationMatrix();
  EXPECT_TRUE(g.X_WH.linear().isApprox(R_expected, 1e-6)) << g.X_WH.linear();
  EXPECT_NEAR(g.X_WH.linear().determinant(), 1.0, 1e-9);
}

TEST(FfDetection, ABlobTooSmallForTheThresholdAfterBlurGivesNothing) {
  learning::DetectorVolumes v = EmptyVolumes();
  Blob(&v, 10, 20, 30, 1, 1.0f);  // centre after blur: 0.883^3 = 0.69 < 0.9
  ASSERT_LT(std::pow(KernelMass(1), 3), 0.9);
  EXPECT_TRUE(DetectFfGrasps(v).empty());
  FfDetectionOptions lower;
  lower.quality_threshold = 0.6;
  EXPECT_EQ(DetectFfGrasps(v, lower).size(), 1u);
  FfDetectionOptions no_blur;
  no_blur.blur_sigma_voxels = 0.0;  // a 3^3 plateau of 1.0: one survivor (the lowest index)
  const auto plateau = DetectFfGrasps(v, no_blur);
  ASSERT_EQ(plateau.size(), 1u);
  EXPECT_EQ(plateau[0].i, 9);
  EXPECT_EQ(plateau[0].j, 19);
  EXPECT_EQ(plateau[0].k, 29);
}

TEST(FfDetection, TwoPeaksAreOrderedByQualityOrByGrs) {
  learning::DetectorVolumes v = EmptyVolumes();
  Blob(&v, 8, 8, 8, 3, 1.0f);      // better quality, low GRS
  Blob(&v, 28, 28, 20, 3, 0.95f);  // worse quality, high GRS
  v.grs_N[Index(8, 8, 8)] = 5.0f;
  v.grs_N[Index(28, 28, 20)] = 40.0f;
  const auto by_quality = DetectFfGrasps(v);
  ASSERT_EQ(by_quality.size(), 2u);
  EXPECT_EQ(by_quality[0].i, 8);
  EXPECT_EQ(by_quality[1].i, 28);
  EXPECT_GT(by_quality[0].quality, by_quality[1].quality);
  FfDetectionOptions grs;
  grs.order = FfOrder::kGrs;
  const auto by_grs = DetectFfGrasps(v, grs);
  ASSERT_EQ(by_grs.size(), 2u);
  EXPECT_EQ(by_grs[0].i, 28);
  EXPECT_NEAR(by_grs[0].grs_N, 40.0, 1e-6);
  EXPECT_EQ(by_grs[1].i, 8);
}

TEST(FfDetection, NonMaximumSuppressionKeepsTheBestWithinTheRadius) {
  learning::DetectorVolumes v = EmptyVolumes();
  v.validness[Index(10, 10, 10)] = 0.95f;
  v.validness[Index(12, 10, 10)] = 0.97f;   // 2 voxels away
  v.validness[Index(20, 20, 20)] = 0.93f;   // far away
  FfDetectionOptions options;
  options.blur_sigma_voxels = 0.0;
  const auto r2 = DetectFfGrasps(v, options);
  ASSERT_EQ(r2.size(), 2u);
  EXPECT_EQ(r2[0].i, 12);
  EXPECT_NEAR(r2[0].quality, 0.97, 1e-6);
  EXPECT_EQ(r2[1].i, 20);
  options.nms_radius_voxels = 1;
  const auto r1 = DetectFfGrasps(v, options);
  ASSERT_EQ(r1.size(), 3u);
  EXPECT_EQ(r1[1].i, 10);
  options.nms_radius_voxels = 0;
  v.validness[Index(11, 10, 10)] = 0.96f;  // no suppression at all
  EXPECT_EQ(DetectFfGrasps(v, options).size(), 4u);
}

TEST(FfDetection, ConstantVolumeSurvivesTheBlurAndGivesOnePlateauGrasp) {
  learning::DetectorVolumes v = EmptyVolumes();
  v.validness.assign(v.validness.size(), 1.0f);  // the blur repeats edge values: stays 1 everywhere
  const auto grasps = DetectFfGrasps(v);
  ASSERT_EQ(grasps.size(), 1u);
  EXPECT_EQ(grasps[0].i + grasps[0].j + grasps[0].k, 0);
  EXPECT_NEAR(grasps[0].quality, 1.0, 1e-5);
}

TEST(FfDetection, CapAndDegenerateHeads) {
  learning::DetectorVolumes v = EmptyVolumes();
  int peaks = 0;
  for (int i = 2; i < kSide; i += 6)
    for (int j = 2; j < kSide; j += 6) {
      v.validness[Index(i, j, 5)] = 0.91f + 0.001f * peaks;
      ++peaks;
    }
  FfDetectionOptions options;
  options.blur_sigma_voxels = 0.0;
  options.max_grasps = 1000;
  ASSERT_EQ(static_cast<int>(DetectFfGrasps(v, options).size()), peaks);
  options.max_grasps = 5;
  const auto capped = DetectFfGrasps(v, options);
  ASSERT_EQ(capped.size(), 5u);
  for (std::size_t n = 1; n < capped.size(); ++n) EXPECT_GE(capped[n - 1].quality, capped[n].quality);
  EXPECT_NEAR(capped[0].quality, 0.91 + 0.001 * (peaks - 1), 1e-6);
  // A zero quaternion or a NaN GRS at a peak: that peak gives no grasp.
  options.max_grasps = 1000;
  const int first = Index(2, 2, 5), second = Index(2, 8, 5);
  for (int c = 0; c < 4; ++c) v.quat_wxyz[4 * first + c] = 0.0f;
  v.grs_N[second] = NAN;
  EXPECT_EQ(static_cast<int>(DetectFfGrasps(v, options).size()), peaks - 2);
}

TEST(FfDetection, BadInputThrowsInputError) {
  learning::DetectorVolumes v = EmptyVolumes();
  v.validness.pop_back();
  EXPECT_THROW(DetectFfGrasps(v), twinpick::InputError);
  v = EmptyVolumes();
  v.quat_wxyz.resize(kSide * kSide * kSide);  // 1 per voxel instead of 4
  EXPECT_THROW(DetectFfGrasps(v), twinpick::InputError);
  v = EmptyVolumes();
  v.width_m.clear();
  EXPECT_THROW(DetectFfGrasps(v), twinpick::InputError);
  v = EmptyVolumes();
  v.grs_N.resize(10);
  EXPECT_THROW(DetectFfGrasps(v), twinpick::InputError);
  v = EmptyVolumes();
  v.side = 39;
  try {
    DetectFfGrasps(v);
    FAIL() << "no throw";
  } catch (const twinpick::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("ff detection options"), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("validness"), std::string::npos) << e.what();
  }
  v = EmptyVolumes();
  FfDetectionOptions o;
  o.quality_threshold = 1.5;
  EXPECT_THROW(DetectFfGrasps(v, o), twinpick::InputError);
  o = {};
  o.blur_sigma_voxels = -1.0;
  EXPECT_THROW(DetectFfGrasps(v, o), twinpick::InputError);
  o = {};
  o.nms_radius_voxels = -1;
  EXPECT_THROW(DetectFfGrasps(v, o), twinpick::InputError);
  o = {};
  o.max_grasps = 0;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_THROW(DetectFfGrasps(v, o), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::grasp
