// The pose estimator's error the twin adds to the target pose (issue 10): seeded, zero-mean,
// the stated spreads; "none" is the true pose; bad settings name the allowed form.
#include "twin/pose_estimate.h"

#include <cmath>

#include <gtest/gtest.h>

#include "common/input_error.h"

namespace twinpick::twin {
namespace {

TEST(PoseEstimate, SeededErrorsWithTheStatedSpread) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(0.5, 0.1, 0.0);
  const PoseErrorModel model = ParsePoseErrorModel("default");
  EXPECT_NEAR(model.position_sigma_m, 0.003, 1e-12);
  EXPECT_TRUE(EstimatePose(X, model, 7).isApprox(EstimatePose(X, model, 7)));
  EXPECT_FALSE(EstimatePose(X, model, 7).isApprox(EstimatePose(X, model, 8)));
  // Spread over many seeds: position per axis ~3 mm, tilt of z ~1 deg (Rayleigh-like mean).
  double sx = 0.0, sum_x = 0.0, tilt = 0.0;
  const int n = 4000;
  for (int s = 0; s < n; ++s) {
    const Eigen::Isometry3d E = EstimatePose(X, model, static_cast<std::uint64_t>(s));
    const double dx = E.translation().x() - 0.5;
    sum_x += dx;
    sx += dx * dx;
    tilt += std::acos(std::min(1.0, E.linear()(2, 2)));
  }
  EXPECT_NEAR(std::sqrt(sx / n), 0.003, 0.0003);
  EXPECT_NEAR(sum_x / n, 0.0, 0.0002);
  EXPECT_NEAR(tilt / n * 180.0 / 3.14159265358979, 1.0 * std::sqrt(2.0 / 3.14159265358979), 0.1);  // mean |N(0, 1 deg)|
  EXPECT_TRUE(EstimatePose(X, ParsePoseErrorModel("none"), 3).isApprox(X));
}

TEST(PoseEstimate, ParsesTheFormsAndRejectsTheRest) {
  const PoseErrorModel m = ParsePoseErrorModel("5,2.5,0");
  EXPECT_NEAR(m.position_sigma_m, 0.005, 1e-12);
  EXPECT_NEAR(m.yaw_sigma_deg, 2.5, 1e-12);
  EXPECT_EQ(m.ToString(), "5,2.5,0");
  for (const char* bad : {"", "1,2", "1,2,3,4", "a,b,c", "-1,0,0", "60,0,0", "1,90,0", "1x,0,0"}) {
    try {
      ParsePoseErrorModel(bad);
      ADD_FAILURE() << "accepted '" << bad << "'";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("--pose-error"), std::string::npos) << e.what();
    }
  }
}

}  // namespace
}  // namespace twinpick::twin
