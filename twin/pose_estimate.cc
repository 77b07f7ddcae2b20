// A pose estimator's error on the twin's true target pose (pose_estimate.h).
#include "twin/pose_estimate.h"

#include <cmath>
#include <random>
#include <sstream>
#include <vector>

#include "common/input_error.h"

namespace twinpick::twin {
namespace {
constexpr double kDegToRad = 3.14159265358979323846 / 180.0;
}

std::string PoseErrorModel::ToString() const {
  std::ostringstream s;
  s << position_sigma_m * 1000.0 << "," << yaw_sigma_deg << "," << tilt_sigma_deg;
  return s.str();
}

PoseErrorModel ParsePoseErrorModel(const std::string& text) {
  if (text == "none") return PoseErrorModel{0.0, 0.0, 0.0};
  if (text == "default") return PoseErrorModel{};
  const char* kForm = "use none, default or POSITION_MM,YAW_DEG,TILT_DEG (standard deviations, "
                      "position in [0, 50] mm, angles in [0, 45] deg), got '";
  std::vector<double> v;
  std::stringstream ss(text);
  std::string part;
  while (std::getline(ss, part, ',')) {
    try {
      size_t used = 0;
      v.push_back(std::stod(part, &used));
      if (used != part.size()) throw std::invalid_argument(part);
    } catch (const std::exception&) {
      throw InputError("--pose-error", "pose error", kForm + text + "'");
    }
  }
  if (v.size() != 3 || !(v[0] >= 0 && v[0] <= 50 && v[1] >= 0 && v[1] <= 45 && v[2] >= 0 && v[2] <= 45))
    throw InputError("--pose-error", "pose error", kForm + text + "'");
  return PoseErrorModel{v[0] / 1000.0, v[1], v[2]};
}

Eigen::Isometry3d EstimatePose(const Eigen::Isometry3d& X_WO_true, const PoseErrorModel& model, std::uint64_t seed) {
  if (model.IsNone()) return X_WO_true;
  std::mt19937_64 rng(seed ^ 0x9e3779b97f4a7c15ULL);
  std::normal_distribution<double> n(0.0, 1.0);
  std::uniform_real_distribution<double> u(0.0, 2.0 * 3.14159265358979323846);
  // Position per axis; yaw about world z; tilt about a random horizontal axis.
  const Eigen::Vector3d dp(n(rng), n(rng), n(rng));
  const double yaw = model.yaw_sigma_deg * kDegToRad * n(rng);
  const double tilt = model.tilt_sigma_deg * kDegToRad * n(rng);
  const double axis_angle = u(rng);
  const Eigen::Vector3d tilt_axis(std::cos(axis_angle), std::sin(axis_angle), 0.0);
  Eigen::Isometry3d X = X_WO_true;
  X.translation() += model.position_sigma_m * dp;
  X.linear() = (Eigen::AngleAxisd(tilt, tilt_axis) * Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())).toRotationMatrix() *
               X_WO_true.linear();
  return X;
}

}  // namespace twinpick::twin
