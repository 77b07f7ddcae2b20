// Validation figures: detector accuracy / AP / errors at labelled voxels, reverse-process distances.
#include "planner/learning/validation.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <map>
#include <random>
#include <sstream>

#include "planner/learning/diffusion_process.h"
#include "planner/learning/pose_critic.h"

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
  double rot_nearest = 0, groups = 0;
  double c_tp = 0, c_fp = 0, c_fn = 0, c_tn = 0;
  // Sample masks: [0] validness, [1] critic; counts of (pass & good), pass, good.
  double m_pass_good[2] = {0, 0}, m_pass[2] = {0, 0}, n_good = 0;
  f.has_critic = nets.info().pose_critic;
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
    // Rotation head against the nearest valid label of each voxel.
    std::map<int, double> best_of_voxel;
    for (const VoxelLabel& l : s->voxels) {
      if (!l.valid) continue;
      const float* q = &v.quat_wxyz[4 * l.voxel];
      const Eigen::Quaterniond qp(q[0], q[1], q[2], q[3]), ql(l.quat_wxyz[0], l.quat_wxyz[1], l.quat_wxyz[2], l.quat_wxyz[3]);
      const double a = SymmetricAngle_deg(qp.normalized().toRotationMatrix(), ql.normalized().toRotationMatrix());
      const auto it = best_of_voxel.find(l.voxel);
      if (it == best_of_voxel.end() || a < it->second) best_of_voxel[l.voxel] = a;
    }
    for (const auto& [voxel, a] : best_of_voxel) rot_nearest += a, groups += 1;
    // The critic on the label grasps: valid against the twin's invalid ones.
    if (f.has_critic) {
      std::vector<Eigen::Isometry3d> X;
      for (const PoseLabel& g : s->poses) X.push_back(g.X_WH);
      const size_t n_valid = X.size();
      X.insert(X.end(), s->invalid_poses.begin(), s->invalid_poses.end());
      const std::vector<float> p = nets.PoseValidness(v, X);
      for (size_t i = 0; i < p.size(); ++i) {
        const bool valid = i < n_valid, pass = p[i] >= 0.5f;
        c_tp += valid && pass, c_fn += valid && !pass, c_fp += !valid && pass, c_tn += !valid && !pass;
      }
    }
    // Reverse process against the valid grasps.
    if (s->poses.empty() || sampled_scenes >= max_sample_scenes || samples_per_scene <= 0) continue;
    ++sampled_scenes;
    const int bin = nets.info().bin_conditioning ? s->HighestBin() : -1;
    const auto t1 = Clock::now();
    const auto X = SampleGraspPoses(nets, v, samples_per_scene, bin, rng);
    sample_s += std::chrono::duration<double>(Clock::now() - t1).count();
    const std::vector<float> critic_p = f.has_critic ? nets.PoseValidness(v, X) : std::vector<float>(X.size(), 1.0f);
    const CriticGrids grids{v.scene_tsdf.data(), v.target_tsdf.data(), v.origin_W_m, v.voxel_m, v.side};
    for (size_t xi = 0; xi < X.size(); ++xi) {
      const auto& x = X[xi];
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
      // The masks: validness at the TCP voxel (as the planner applies it) and the critic.
      const int voxel = VoxelIndexAt(grids, x.translation());
      const bool pass[2] = {voxel >= 0 && v.validness[voxel] >= 0.5f, critic_p[xi] >= 0.5f};
      n_good += close;
      for (int m = 0; m < 2; ++m) m_pass[m] += pass[m], m_pass_good[m] += pass[m] && close;
      ++f.sampled_poses;
    }
  }
  const double nv = std::max<double>(1, f.voxels), np = std::max(1.0, pos);
  const double ns = std::max(1, f.sampled_poses);
  f.validness_accuracy = correct / nv;
  f.validness_balanced_accuracy = 0.5 * (tp / std::max(1.0, pos) + tn / std::max(1.0, neg));
  f.validness_ap = AveragePrecision(scored);
  f.grs_mae_N = grs_err / np;
  f.rotation_error_deg = rot_err / np;
  f.width_mae_mm = width_err / np;
  f.sample_position_error_mm = sample_pos / ns;
  f.sample_rotation_error_deg = sample_rot / ns;
  f.sample_within_2cm_30deg = sample_close / ns;
  f.rotation_error_voxel_nearest_deg = rot_nearest / std::max(1.0, groups);
  f.critic_examples = static_cast<std::int64_t>(c_tp + c_fp + c_fn + c_tn);
  f.critic_precision = c_tp / std::max(1.0, c_tp + c_fp);
  f.critic_recall = c_tp / std::max(1.0, c_tp + c_fn);
  f.critic_accuracy = (c_tp + c_tn) / std::max(1.0, c_tp + c_fp + c_fn + c_tn);
  f.sample_good = n_good / ns;
  f.sample_validness_pass = m_pass[0] / ns;
  f.sample_validness_precision = m_pass_good[0] / std::max(1.0, m_pass[0]);
  f.sample_validness_recall = m_pass_good[0] / std::max(1.0, n_good);
  f.sample_critic_pass = m_pass[1] / ns;
  f.sample_critic_precision = m_pass_good[1] / std::max(1.0, m_pass[1]);
  f.sample_critic_recall = m_pass_good[1] / std::max(1.0, n_good);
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
    << ", \"sample_ms\": " << f.sample_ms
    << ", \"rotation_error_voxel_nearest_deg\": " << f.rotation_error_voxel_nearest_deg
    << ", \"has_critic\": " << (f.has_critic ? "true" : "false") << ", \"critic_examples\": " << f.critic_examples
    << ", \"critic_precision\": " << f.critic_precision << ", \"critic_recall\": " << f.critic_recall
    << ", \"critic_accuracy\": " << f.critic_accuracy << ", \"sample_good\": " << f.sample_good
    << ", \"sample_validness_pass\": " << f.sample_validness_pass
    << ", \"sample_validness_precision\": " << f.sample_validness_precision
    << ", \"sample_validness_recall\": " << f.sample_validness_recall
    << ", \"sample_critic_pass\": " << f.sample_critic_pass << ", \"sample_critic_precision\": " << f.sample_critic_precision
    << ", \"sample_critic_recall\": " << f.sample_critic_recall << "}";
  return s.str();
}

}  // namespace twinpick::planner::learning
