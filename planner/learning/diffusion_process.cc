// The SE(3) twist-form noise process: schedule, displacement targets, pose and time encodings.
#include "planner/learning/diffusion_process.h"

#include <algorithm>
#include <cmath>

namespace twinpick::planner::learning {

double ScheduleFraction(int k) { return static_cast<double>(std::clamp(k, 0, kDiffusionSteps)) / kDiffusionSteps; }

double StepFraction(int k) {
  // f_k = 1 - s_{k-1} / s_k: the share of the remaining way to X_0 covered by step k.
  const int kk = std::clamp(k, 1, kDiffusionSteps);
  return 1.0 - ScheduleFraction(kk - 1) / ScheduleFraction(kk);
}

double NoiseRotationStd_rad(int k) { return kNoiseRotationStd_rad * ScheduleFraction(k); }
double NoiseTranslationStd_m(int k) { return kNoiseTranslationStd_m * ScheduleFraction(k); }

Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R) {
  const Eigen::AngleAxisd aa(R);
  return aa.angle() * aa.axis();
}

Eigen::Matrix3d RotationExp(const Eigen::Vector3d& w) {
  const double angle = w.norm();
  if (angle < 1e-12) return Eigen::Matrix3d::Identity();
  return Eigen::AngleAxisd(angle, w / angle).toRotationMatrix();
}

Eigen::Matrix3d UniformRotation(std::mt19937_64& rng) {
  // A normalised 4-D Gaussian is a uniform unit quaternion.
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Quaterniond q(n01(rng), n01(rng), n01(rng), n01(rng));
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

Eigen::Matrix3d HalfTurnAboutApproach(const Eigen::Matrix3d& R_WH) {
  Eigen::Matrix3d R = R_WH;
  R.col(0) = -R_WH.col(0);
  R.col(1) = -R_WH.col(1);
  return R;
}

Eigen::Matrix3d NearestSymmetricRotation(const Eigen::Matrix3d& R_WH, const Eigen::Matrix3d& R_ref) {
  // trace(R_a R_ref^T) grows as the angle between them shrinks.
  const Eigen::Matrix3d R_twin = HalfTurnAboutApproach(R_WH);
  const double c_own = (R_WH * R_ref.transpose()).trace();
  const double c_twin = (R_twin * R_ref.transpose()).trace();
  return c_twin > c_own ? R_twin : R_WH;
}

Vector6d DisplacementToGrasp(const Eigen::Isometry3d& X_W0, const Eigen::Isometry3d& X_Wk) {
  const Eigen::Matrix3d R_0 = NearestSymmetricRotation(X_W0.linear(), X_Wk.linear());
  Vector6d D;
  D.head<3>() = RotationLog(R_0 * X_Wk.linear().transpose());
  D.tail<3>() = X_W0.translation() - X_Wk.translation();
  return D;
}

void EncodePose(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& centre_W_m, float* out) {
  // Centre point, then the 8 corners p + R c, c in {-1, 1}^3 * half edge.
  const Eigen::Vector3d p = (X_WH.translation() - centre_W_m) / kPoseLengthUnit_m;
  const Eigen::Matrix3d& R = X_WH.linear();
  int n = 0;
  for (int a = 0; a < 3; ++a) out[n++] = static_cast<float>(p[a]);
  for (int sx = -1; sx <= 1; sx += 2)
    for (int sy = -1; sy <= 1; sy += 2)
      for (int sz = -1; sz <= 1; sz += 2) {
        const Eigen::Vector3d corner = p + R * (kPoseCubeHalfEdge * Eigen::Vector3d(sx, sy, sz));
        for (int a = 0; a < 3; ++a) out[n++] = static_cast<float>(corner[a]);
      }
}

void TimeEmbedding(const std::vector<float>& fourier_w, int k, float* out) {
  const double t = ScheduleFraction(k);
  const int n = static_cast<int>(fourier_w.size());
  for (int j = 0; j < n; ++j) {
    const double phase = 2.0 * M_PI * t * fourier_w[j];
    out[j] = static_cast<float>(std::sin(phase));
    out[n + j] = static_cast<float>(std::cos(phase));
  }
}

std::vector<float> MakeFourierWeights(std::uint64_t seed) {
  std::mt19937_64 rng(seed ^ 0x5eedf0f1e5ULL);
  std::normal_distribution<double> n01(0.0, 1.0);
  std::vector<float> w(kFourierFeatures);
  for (float& x : w) x = static_cast<float>(kFourierScale * n01(rng));
  return w;
}

Eigen::Isometry3d InterpolateToNoise(const Eigen::Isometry3d& X_W0, const Eigen::Isometry3d& X_WN, double s) {
  // R_s = exp(s log(R_N R_0'^T)) R_0' with R_0' the symmetric grasp rotation nearest R_N.
  const Eigen::Matrix3d R_0 = NearestSymmetricRotation(X_W0.linear(), X_WN.linear());
  const Eigen::Vector3d omega = RotationLog(X_WN.linear() * R_0.transpose());
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = RotationExp(s * omega) * R_0;
  X.translation() = X_W0.translation() + s * (X_WN.translation() - X_W0.translation());
  return X;
}

Eigen::Isometry3d SampleNoisePose(const Eigen::Vector3d& centre_W_m, std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = UniformRotation(rng);
  X.translation() = centre_W_m + kInitialPositionStd_m * Eigen::Vector3d(n01(rng), n01(rng), n01(rng));
  return X;
}

NoisyPose SampleNoisyPose(const Eigen::Isometry3d& X_W0, const Eigen::Vector3d& centre_W_m, std::mt19937_64& rng) {
  // k uniform, X_k on the geodesic to a fresh noise pose, then a Gaussian twist perturbation.
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  std::normal_distribution<double> n01(0.0, 1.0);
  NoisyPose out;
  out.k = SampleTrainingStep(u01(rng));
  const Eigen::Isometry3d X_WN = SampleNoisePose(centre_W_m, rng);
  Eigen::Isometry3d X = InterpolateToNoise(X_W0, X_WN, ScheduleFraction(out.k));
  const double sw = NoiseRotationStd_rad(out.k), sv = NoiseTranslationStd_m(out.k);
  const Eigen::Vector3d dw(sw * n01(rng), sw * n01(rng), sw * n01(rng));
  const Eigen::Vector3d dv(sv * n01(rng), sv * n01(rng), sv * n01(rng));
  X.linear() = RotationExp(dw) * X.linear();
  X.translation() += dv;
  out.X_Wk = X;
  out.target_D = DisplacementToGrasp(X_W0, X);
  return out;
}

Vector6d OutputToDisplacement(const float* out) {
  Vector6d D;
  for (int a = 0; a < 3; ++a) D[a] = out[a];
  for (int a = 0; a < 3; ++a) D[3 + a] = kOutputTranslationScale_m * out[3 + a];
  return D;
}

void DisplacementToOutput(const Vector6d& D, float* out) {
  for (int a = 0; a < 3; ++a) out[a] = static_cast<float>(D[a]);
  for (int a = 0; a < 3; ++a) out[3 + a] = static_cast<float>(D[3 + a] / kOutputTranslationScale_m);
}

Vector6d ReverseTwist(const Vector6d& D_hat, int k, std::mt19937_64* noise) { return ReverseTwist(D_hat, k, k - 1, noise); }

Vector6d ReverseTwist(const Vector6d& D_hat, int k, int k_next, std::mt19937_64* noise) {
  const int kk = std::clamp(k, 1, kDiffusionSteps);
  const int next = std::clamp(k_next, 0, kk - 1);
  Vector6d V = (1.0 - ScheduleFraction(next) / ScheduleFraction(kk)) * D_hat;
  if (noise != nullptr && next > 0) {
    // The perturbation level of the pose the step lands on, X_{k_next}.
    std::normal_distribution<double> n01(0.0, 1.0);
    const double sw = NoiseRotationStd_rad(next), sv = NoiseTranslationStd_m(next);
    for (int a = 0; a < 3; ++a) V[a] += sw * n01(*noise);
    for (int a = 0; a < 3; ++a) V[3 + a] += sv * n01(*noise);
  }
  return V;
}

std::vector<int> ReverseSchedule(int steps) {
  const int n = std::clamp(steps, 1, kDiffusionSteps);
  std::vector<int> k(n);
  // ceil(K j / n) in integers; K / n >= 1 keeps the steps distinct.
  for (int j = n; j >= 1; --j) k[n - j] = (kDiffusionSteps * j + n - 1) / n;
  return k;
}

}  // namespace twinpick::planner::learning

namespace twinpick::planner::learning {

int SampleTrainingStep(double u) {
  // k = 1 + floor(K u^2): P(k <= m) = sqrt(m / K); the last steps, where the final precision is
  // decided, are drawn more often than under a uniform k.
  const int k = 1 + static_cast<int>(std::floor(kDiffusionSteps * u * u));
  return std::clamp(k, 1, kDiffusionSteps);
}

}  // namespace twinpick::planner::learning
