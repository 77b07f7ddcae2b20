// Validation figures: detector accuracy / AP / errors at labelled voxels, reverse-process distances.
#include "planner/learning/validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <random>
#include <sstream>

#include "planner/learning/diffusion_process.h"

namespace twinpick::planner::learning {

namespace {
using Clock = std::chrono::steady_clock;

// Angle between two hand rotations, the nearer of the symmetric pair [deg].
double SymmetricAngle_deg(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const Eigen::Matrix3d R = NearestSymmetricRotation(R_a, R_b);
  return RotationLog(R * R_b.transpose()).norm() * 180.0 / M_PI;
}

// Average precision of scores for binary labels (area under the precision-recall steps).
double AveragePrecision(std::vector<std::pair<float, bool>> scored) {
  std::sort(scored.begin(), scored.end(), [](const auto& a, const auto& b) { return a.first > b.first; });
  const double positives = std::count_if(scored.begin(), scored.end(), [](const auto& s) { return s.second; });
  if (positives == 0) return 0.0;
  double tp = 0, ap = 0;
  for (size_t i = 0; i < scored.size(); ++i)
    if (scored[i].second) {
      tp += 1;
      ap += tp / static_cast<double>(i + 1);
    }
  return ap / positives;
}
}  // namespace

ValidationFigures ComputeValidationFigures(const GraspNetworks& nets, const std::vector<const TrainingScene*>& scenes,
                                           int samples_per_scene, int max_sample_scenes, std::uint64_t seed) {
  ValidationFigures f;
  std::vector<std::pair<float, bool>> scored;
  double correct = 0, tp = 0, tn = 0, pos = 0, neg = 0, grs_err = 0, rot_err = 0, width_err = 0, detect_s = 0,
         sample_s = 0, sample_pos = 0, sample_rot = 0, sample_close = 0;
  int sampled_scenes = 0;
  std::mt19937_64 rng(seed);
  for (const TrainingScene* s : scenes) {
    perception::TsdfGrid scene, target;
    scene.origin_W_m = target.origin_W_m = s->origin_W_m;
    scene.voxel_m = target.voxel_m = s->voxel_m;
    scene.values = s->scene;
    target.values = s->target;
    const auto t0 = Clock::now();
    const DetectorVolumes v = nets.Detect(scene, target);
    detect_s += std::chrono::duration<double>(Clock::now() - t0).count();
    ++f.scenes;
    // Detector at the labelled voxels.
    for (const VoxelLabel& l : s->voxels) {
      const float p = v.validness[l.voxel];
      scored.emplace_back(p, l.valid);
      const bool predicted = p >= 0.5f;
      correct += predicted == l.valid;
      ++f.voxels;
      if (l.valid) {
        ++f.positive_voxels;
        pos += 1;
        tp += predicted;
        grs_err += std::abs(v.grs_N[l.voxel] - l.grs_N);
        width_err += std::abs(v.width_m[l.voxel] - l.width_m) * 1000.0;
        const float* q = &v.quat_wxyz[4 * l.voxel];
        const Eigen::Quaterniond qp(q[0], q[1], q[2], q[3]), ql(l.quat_wxyz[0], l.quat_wxyz[1], l.quat_wxyz[2], l.quat_wxyz[3]);
        rot_err += SymmetricAngle_deg(qp.normalized().toRotationMatrix(), ql.normalized().toRotationMatrix());
      } else {
        neg += 1;
        tn += !predicted;
      }
    }
    // Reverse process against the valid grasps.
    if (s->poses.empty() || sampled_scenes >= max_sample_scenes || samples_per_scene <= 0) continue;
    ++sampled_scenes;
    const int bin = nets.info().bin_conditioning ? s->HighestBin() : -1;
    const auto t1 = Clock::now();
    const auto X = SampleGraspPoses(nets, v, samples_per_scene, bin, rng);
    sample_s += std::chrono::duration<double>(Clock::now() - t1).count();
    for (const auto& x : X) {
      double best = 1e9, best_rot = 0;
      bool close = false;
      for (const PoseLabel& g : s->poses) {
        const double d = (x.translation() - g.X_WH.translation()).norm();
        const double a = SymmetricAngle_deg(x.linear(), g.X_WH.linear());
        if (d < best) { best = d; best_rot = a; }
        close = close || (d < 0.02 && a < 30.0);
      }
      sample_pos += best * 1000.0;
      sample_rot += best_rot;
      sample_close += close;
      ++f.sampled_poses;
    }
  }
  const double nv = std::max<double>(1, f.voxels), np = std::max(1.0, pos);
  f.validness_accuracy = correct / nv;
  f.validness_balanced_accuracy = 0.5 * (tp / std::max(1.0, pos) + tn / std::max(1.0, neg));
  f.validness_ap = AveragePrecision(scored);
  f.grs_mae_N = grs_err / np;
  f.rotation_error_deg = rot_err / np;
  f.width_mae_mm = width_err / np;
  const double ns = std::max(1, f.sampled_poses);
  f.sample_position_error_mm = sample_pos / ns;
  f.sample_rotation_error_deg = sample_rot / ns;
  f.sample_within_2cm_30deg = sample_close / ns;
  f.detect_ms = 1000.0 * detect_s / std::max(1, f.scenes);
  f.sample_ms = 1000.0 * sample_s / std::max(1, sampled_scenes);
  return f;
}

std::string ValidationFiguresJson(const ValidationFigures& f) {
  std::ostringstream s;
  s << "{\"scenes\": " << f.scenes << ", \"voxels\": " << f.voxels << ", \"positive_voxels\": " << f.positive_voxels
    << ", \"validness_accuracy\": " << f.validness_accuracy
    << ", \"validness_balanced_accuracy\": " << f.validness_balanced_accuracy << ", \"validness_ap\": " << f.validness_ap
    << ", \"grs_mae_N\": " << f.grs_mae_N << ", \"rotation_error_deg\": " << f.rotation_error_deg
    << ", \"width_mae_mm\": " << f.width_mae_mm << ", \"sampled_poses\": " << f.sampled_poses
    << ", \"sample_position_error_mm\": " << f.sample_position_error_mm
    << ", \"sample_rotation_error_deg\": " << f.sample_rotation_error_deg
    << ", \"sample_within_2cm_30deg\": " << f.sample_within_2cm_30deg << ", \"detect_ms\": " << f.detect_ms
    << ", \"sample_ms\": " << f.sample_ms << "}";
  return s.str();
}

}  // namespace twinpick::planner::learning
