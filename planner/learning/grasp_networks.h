#pragma once
// The paper's networks (FACTS §1) behind a LibTorch-free interface: a VGN-style 3D encoder over the
// two 40^3 TSDF channels with per-voxel FF heads (validness, GRS, rotation, width) and a 128-wide
// scene embedding, and the SE(3) diffusion model that maps (hand pose, step k, GRS bin, scene
// embedding) to the hand's denoising twist. The maths of the noise process: docs/diffusion.md.
//
// Twists: V = [w; v] (6), w the angular velocity in world axes, v the TCP point's linear velocity
// in world axes (the same convention as kinematics::ArmKinematics' TCP Jacobian), applied for
// dt = 1 s per denoising step (ApplyTwist). Poses are the TCP frame H in world W; the networks
// see them relative to the volume centre (world axes, origin at TsdfGrid::Centre_W()).
#include <cstdint>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/perception/tsdf.h"

namespace twinpick::planner::learning {

using Vector6d = Eigen::Matrix<double, 6, 1>;

inline constexpr int kModelFormatVersion = 1;
inline constexpr int kDiffusionSteps = 100;   // K
inline constexpr int kSceneEmbeddingSize = 128;
// The detector encoder's output: 64 channels over 5^3 voxels (the 40^3 input halved three times).
inline constexpr int kDetectorBottleneckChannels = 64, kDetectorBottleneckSide = 5;
inline constexpr int kDetectorBottleneckSize =
    kDetectorBottleneckChannels * kDetectorBottleneckSide * kDetectorBottleneckSide * kDetectorBottleneckSide;

// The encoder's per-voxel outputs (side^3 each, TsdfGrid's index order) and the scene embedding.
struct DetectorVolumes {
  int side = perception::kTsdfSide;
  Eigen::Vector3d origin_W_m = Eigen::Vector3d::Zero();  // same cube as the input volumes
  double voxel_m = perception::kTsdfVoxel_m;
  std::vector<float> validness;       // probability in [0, 1]
  std::vector<float> grs_N;           // predicted gravity rejection score [N]
  std::vector<float> quat_wxyz;       // 4 per voxel: unit quaternion of R_WH
  std::vector<float> width_m;         // opening [m]
  std::vector<float> scene_embedding; // kSceneEmbeddingSize
  std::vector<float> scene_tsdf, target_tsdf;  // the input volumes (side^3 each; the pose critic probes them)
  std::vector<float> bottleneck;      // the encoder's features, kDetectorBottleneckSize (DetectHeads' input)
  std::vector<float> head_logits20;   // the FF heads' logits on the 20^3 cells, 7 x 20^3 (DetectHeadLogits)
  Eigen::Vector3d Centre_W() const { return origin_W_m + Eigen::Vector3d::Constant(0.5 * side * voxel_m); }
};

// What a weights file says about itself (written by `twinpick train`, shown in the model card).
struct ModelInfo {
  int format_version = kModelFormatVersion;
  bool joint_training = true;         // false: the diffusion model was trained alone (ablation)
  bool bin_conditioning = true;       // false: the GRS-bin input is always zero (ablation)
  int epochs = 0;
  std::int64_t training_samples = 0;
  std::string dataset;                // dataset card's id
  bool pose_critic = false;           // the file holds a trained pose critic (issue 12; pose_critic.h)
};

// The reverse process for one set of volumes and one GRS bin, stepped one pose at a time (the
// planner's candidate threads): the conditioning (bin, scene embedding, the time embedding of
// every step) is folded into the first layer once, and a step allocates nothing. Const and
// thread-safe; it refers to the networks that made it, which must outlive it.
class PoseDenoiser {
 public:
  virtual ~PoseDenoiser() = default;
  // DenoisingTwists for the one pose X_WH at step k in [1, kDiffusionSteps] (the same twist up to
  // float rounding); with a generator, the process's noise for step k is added.
  Vector6d Twist(const Eigen::Isometry3d& X_WH, int k, std::mt19937_64* noise = nullptr) const {
    return Twist(X_WH, k, k - 1, noise);
  }
  // The step from k straight to k_next in [0, k) of a shorter schedule (ReverseSchedule;
  // ReverseTwist(D, k, k_next, noise)).
  virtual Vector6d Twist(const Eigen::Isometry3d& X_WH, int k, int k_next, std::mt19937_64* noise) const = 0;
};

class GraspNetworks {
 public:
  // Loads a weights file written by `twinpick train`. Throws twinpick::InputError(path, field, ...) for
  // a missing or unreadable file, a wrong format version, or tensors of the wrong shape.
  static std::unique_ptr<GraspNetworks> Load(const std::string& path);
  // Freshly initialised networks (deterministic from seed): for tests and as the start of training.
  static std::unique_ptr<GraspNetworks> CreateUntrained(std::uint64_t seed);
  virtual ~GraspNetworks() = default;

  // Encoder + FF heads + scene embedding: DetectEncoder, then DetectHeads. Throws
  // twinpick::InputError when the grids are not side^3 on the same cube.
  DetectorVolumes Detect(const perception::TsdfGrid& scene, const perception::TsdfGrid& target) const {
    DetectorVolumes v = DetectEncoder(scene, target);
    DetectHeads(&v);
    return v;
  }
  // The encoder alone (a tenth of Detect): the cube, the input volumes, the scene embedding (all
  // that MakeDenoiser and SampleInitialPoses need) and the bottleneck; the head volumes stay empty.
  virtual DetectorVolumes DetectEncoder(const perception::TsdfGrid& scene, const perception::TsdfGrid& target) const = 0;
  // The decoder and FF heads from volumes->bottleneck: fills validness, grs_N, quat_wxyz, width_m
  // (the same values as Detect). Throws twinpick::InputError when the bottleneck is missing.
  virtual void DetectHeads(DetectorVolumes* volumes) const = 0;
  // DetectHeads in two parts, for a planner that reads the head volumes at a few voxels only: the
  // decoder and the heads' logits on the 20^3 cells (volumes->head_logits20; most of the heads'
  // work is the upsampling to 40^3 and the decoding that this skips), then the voxels of the points
  // p_W (floor((p_W - origin_W_m) / voxel_m); points outside the cube are skipped) decoded from
  // them: the same values DetectHeads gives there. The first DecodeHeadsAt sizes validness, grs_N,
  // quat_wxyz and width_m to side^3 (zeros where nothing was decoded). Throw
  // twinpick::InputError when the bottleneck or head_logits20 is missing.
  virtual void DetectHeadLogits(DetectorVolumes* volumes) const = 0;
  virtual void DecodeHeadsAt(DetectorVolumes* volumes, const std::vector<Eigen::Vector3d>& p_W) const = 0;

  // Denoising twists for a batch of hand poses at step k in [1, kDiffusionSteps] (k = K: pure
  // noise, k = 1: the last step), conditioned on a GRS bin in [0, kNumGrsBins) or -1 (no bin). With
  // a generator, the process's noise term for step k is added; without one, the deterministic part.
  virtual std::vector<Vector6d> DenoisingTwists(const DetectorVolumes& volumes,
                                                const std::vector<Eigen::Isometry3d>& X_WH, int k,
                                                int grs_bin, std::mt19937_64* noise = nullptr) const = 0;

  // A PoseDenoiser for these volumes and GRS bin (as DenoisingTwists; same checks).
  virtual std::unique_ptr<PoseDenoiser> MakeDenoiser(const DetectorVolumes& volumes, int grs_bin) const = 0;
  // Initial poses for the reverse process: the step-K distribution around the volume centre.
  virtual std::vector<Eigen::Isometry3d> SampleInitialPoses(const DetectorVolumes& volumes, int count,
                                                            std::mt19937_64& rng) const = 0;

  // The pose critic's probability that each full hand pose X_WH is a valid grasp (pose_critic.h).
  // Throws twinpick::InputError when the weights hold no critic (info().pose_critic false) or the
  // volumes do not come from Detect.
  virtual std::vector<float> PoseValidness(const DetectorVolumes& volumes,
                                           const std::vector<Eigen::Isometry3d>& X_WH) const = 0;

  virtual const ModelInfo& info() const = 0;
};

// X_WH moved by V for dt_s: R <- exp([w] dt) R, p <- p + v dt (rotation about the TCP point).
Eigen::Isometry3d ApplyTwist(const Eigen::Isometry3d& X_WH, const Vector6d& V, double dt_s = 1.0);

// The unconstrained reverse process (floating hand, no arm): K steps of DenoisingTwists +
// ApplyTwist from SampleInitialPoses. Returns the final poses.
std::vector<Eigen::Isometry3d> SampleGraspPoses(const GraspNetworks& nets, const DetectorVolumes& volumes,
                                                int count, int grs_bin, std::mt19937_64& rng);

// Default weights shipped with the project: AssetsDir() + "/models/grasp_networks.pt".
std::string DefaultWeightsPath();

}  // namespace twinpick::planner::learning
