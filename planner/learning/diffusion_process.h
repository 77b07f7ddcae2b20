#pragma once
// The SE(3) noise process of the diffusion model in twist form (maths: docs/diffusion.md).
// Torch-free: shared by the LibTorch training code, the Eigen inference and the tests.
//
// Step k in [0, K]: X_0 is the grasp, X_K the noise pose. The forward process puts X_k on the
// geodesic from X_0 to a noise pose X_N at the fraction s_k = k / K (rotation about the TCP point
// in world axes, translation of the TCP point) and perturbs it by a small Gaussian twist of
// standard deviation sigma(k). The network predicts the displacement D = [log(R_0 R_k^T); p_0 - p_k]
// (grasp symmetric under a half turn about the approach axis: the nearer of the two R_0 is used),
// and the reverse step's twist is f_k D with f_k = 1 - s_{k-1} / s_k (f_1 = 1).
#include <random>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/learning/grasp_networks.h"

namespace twinpick::planner::learning {

// Sizes of the diffusion MLP's input.
inline constexpr int kPoseEncodingSize = 27;     // 9 points x 3
inline constexpr int kFourierFeatures = 16;      // time embedding = 2 x 16 (sin, cos)
inline constexpr int kTimeEmbeddingSize = 2 * kFourierFeatures;
inline constexpr double kFourierScale = 30.0;    // std of the fixed random frequencies
inline constexpr int kGrsBinInputs = 3;          // one-hot GRS bin (planner::grasp::kNumGrsBins)
inline constexpr int kDiffusionInputSize = kPoseEncodingSize + kTimeEmbeddingSize + kGrsBinInputs + kSceneEmbeddingSize;
inline constexpr int kDiffusionOutputSize = 6;

// Noise-process constants.
inline constexpr double kPoseLengthUnit_m = 0.1;       // pose encoding: positions in units of 0.1 m
inline constexpr double kPoseCubeHalfEdge = 1.0;       // cube of edge 2 units (0.2 m) centred at the TCP
inline constexpr double kInitialPositionStd_m = 0.08;   // X_N: p ~ centre + N(0, std^2 I); R uniform
inline constexpr double kNoiseRotationStd_rad = 0.10;   // sigma(k) = std * s_k
inline constexpr double kNoiseTranslationStd_m = 0.008;
inline constexpr double kOutputTranslationScale_m = 0.1;  // network output v is D_v / scale

// Schedule: s_k = k / K; f_k = 1 - s_{k-1} / s_k; sigma(k) scale = s_k.
double ScheduleFraction(int k);        // s_k, k in [0, K]
double StepFraction(int k);            // f_k, k in [1, K]
// Standard deviations of the perturbation of X_k (and of the reverse noise added at step k + 1).
double NoiseRotationStd_rad(int k);
double NoiseTranslationStd_m(int k);

// SO(3) helpers: rotation vector of R (angle in [0, pi]) and its inverse.
Eigen::Vector3d RotationLog(const Eigen::Matrix3d& R);
Eigen::Matrix3d RotationExp(const Eigen::Vector3d& w);
// Uniformly distributed rotation.
Eigen::Matrix3d UniformRotation(std::mt19937_64& rng);
// The hand's symmetric twin: R_WH turned by pi about its approach axis z_H.
Eigen::Matrix3d HalfTurnAboutApproach(const Eigen::Matrix3d& R_WH);
// Of R_WH and its half-turn twin, the one closest to R_ref.
Eigen::Matrix3d NearestSymmetricRotation(const Eigen::Matrix3d& R_WH, const Eigen::Matrix3d& R_ref);

// D = [log(R_0' R_k^T); p_0 - p_k] with R_0' the symmetric version of R_0 nearest R_k.
Vector6d DisplacementToGrasp(const Eigen::Isometry3d& X_W0, const Eigen::Isometry3d& X_Wk);

// The 27 network inputs: 8 corners + centre of a cube of edge 2 units centred at the TCP, world
// axes, relative to the volume centre, in units of kPoseLengthUnit_m (so that the rotation shows
// in the corners at the same scale as the translation in the centre; docs/diffusion.md). Order: centre, then corners (sx, sy, sz) in {-1, 1}^3,
// x slowest. Written as float into out[0..26].
void EncodePose(const Eigen::Isometry3d& X_WH, const Eigen::Vector3d& centre_W_m, float* out);

// Gaussian Fourier time embedding of step k: [sin(2 pi t w_j), cos(2 pi t w_j)], t = k / K.
void TimeEmbedding(const std::vector<float>& fourier_w, int k, float* out);
// The fixed random frequencies (kFourierFeatures, N(0, kFourierScale^2)) drawn from a seed.
std::vector<float> MakeFourierWeights(std::uint64_t seed);

// One forward-process draw: step k in [1, K] (SampleTrainingStep), the noise pose, and the noisy X_k.
struct NoisyPose {
  int k = 1;
  Eigen::Isometry3d X_Wk = Eigen::Isometry3d::Identity();
  Vector6d target_D = Vector6d::Zero();   // DisplacementToGrasp(X_0, X_k)
};
// The training distribution of k for u uniform in [0, 1): 1 + floor(K u^2), density ~ 1 / sqrt(k).
int SampleTrainingStep(double u);
NoisyPose SampleNoisyPose(const Eigen::Isometry3d& X_W0, const Eigen::Vector3d& centre_W_m, std::mt19937_64& rng);
// X_k for a given k and noise pose X_N (the deterministic part; perturbation separate).
Eigen::Isometry3d InterpolateToNoise(const Eigen::Isometry3d& X_W0, const Eigen::Isometry3d& X_WN, double s);

// A draw of the step-K distribution around the volume centre.
Eigen::Isometry3d SampleNoisePose(const Eigen::Vector3d& centre_W_m, std::mt19937_64& rng);

// Network output (6: w, v / kOutputTranslationScale_m) <-> displacement D.
Vector6d OutputToDisplacement(const float* out);
void DisplacementToOutput(const Vector6d& D, float* out);

// The reverse step's twist: f_k D, plus (with a generator, k > 1) Gaussian noise of std sigma(k-1).
Vector6d ReverseTwist(const Vector6d& D_hat, int k, std::mt19937_64* noise);
// The same from step k straight to step k_next in [0, k): (1 - s_{k_next} / s_k) D, plus (with a
// generator, k_next > 0) noise of std sigma(k_next). k_next = k - 1 is ReverseTwist above.
Vector6d ReverseTwist(const Vector6d& D_hat, int k, int k_next, std::mt19937_64* noise);

// The steps of a reverse process of `steps` network evaluations in [1, K], descending from K to
// k >= 1: k_j = ceil(K j / steps) for j = steps .. 1 (steps = K: every k; fewer: the K-step
// schedule at even spacing, each step covering its share of the way as ReverseTwist(D, k, k_next)).
std::vector<int> ReverseSchedule(int steps);

}  // namespace twinpick::planner::learning
