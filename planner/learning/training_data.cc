// TPGS sample -> detector voxel labels and diffusion poses.
#include "planner/learning/training_data.h"

#include <cmath>

#include "common/input_error.h"

namespace twinpick::planner::learning {

namespace {
// Storage index of the voxel holding p, or -1 outside the cube.
int VoxelIndex(const Eigen::Vector3d& origin, double voxel_m, int side, const Eigen::Vector3d& p) {
  int idx[3];
  for (int a = 0; a < 3; ++a) {
    idx[a] = static_cast<int>(std::floor((p[a] - origin[a]) / voxel_m));
    if (idx[a] < 0 || idx[a] >= side) return -1;
  }
  return (idx[0] * side + idx[1]) * side + idx[2];
}
}  // namespace

Eigen::Vector3d TrainingScene::Centre_W() const {
  return origin_W_m + Eigen::Vector3d::Constant(0.5 * perception::kTsdfSide * voxel_m);
}

int TrainingScene::HighestBin() const {
  int best = -1;
  for (const PoseLabel& p : poses) best = std::max(best, p.grs_bin);
  return best;
}

int GrsBinOf(double grs_N) {
  int bin = 0;
  for (double edge : grasp::kGrsBinEdges_N)
    if (grs_N >= edge) ++bin;
  return bin;
}

TrainingScene MakeTrainingScene(const grasp::GraspSample& sample, const std::string& name) {
  const int side = perception::kTsdfSide;
  const size_t n = static_cast<size_t>(side) * side * side;
  if (sample.scene.side != side || sample.scene.values.size() != n || sample.target.side != side ||
      sample.target.values.size() != n)
    throw twinpick::InputError(name, "scene/target", "volumes must be 40^3");
  if ((sample.scene.origin_W_m - sample.target.origin_W_m).norm() > 1e-9 ||
      std::abs(sample.scene.voxel_m - sample.target.voxel_m) > 1e-12)
    throw twinpick::InputError(name, "target.origin_W_m", "the two volumes must share one cube");
  TrainingScene out;
  out.name = name;
  out.origin_W_m = sample.scene.origin_W_m;
  out.voxel_m = sample.scene.voxel_m;
  out.scene = sample.scene.values;
  out.target = sample.target.values;
  // Grasps: a label at the TCP voxel; valid ones also become diffusion poses.
  for (const grasp::GraspLabel& g : sample.grasps) {
    const int v = VoxelIndex(out.origin_W_m, out.voxel_m, side, g.X_WH.translation());
    if (v < 0) continue;
    VoxelLabel label;
    label.voxel = v;
    label.valid = g.valid;
    if (g.valid) {
      label.grs_N = static_cast<float>(g.grs_N);
      const Eigen::Quaterniond q(g.X_WH.linear());
      label.quat_wxyz[0] = static_cast<float>(q.w());
      label.quat_wxyz[1] = static_cast<float>(q.x());
      label.quat_wxyz[2] = static_cast<float>(q.y());
      label.quat_wxyz[3] = static_cast<float>(q.z());
      label.width_m = static_cast<float>(g.width_m);
      PoseLabel pose;
      pose.X_WH = g.X_WH;
      pose.grs_bin = GrsBinOf(g.grs_N);
      out.poses.push_back(pose);
    } else {
      out.invalid_poses.push_back(g.X_WH);
    }
    out.voxels.push_back(label);
  }
  for (const Eigen::Vector3d& p : sample.negative_points_W_m) {
    const int v = VoxelIndex(out.origin_W_m, out.voxel_m, side, p);
    if (v < 0) continue;
    VoxelLabel label;
    label.voxel = v;
    out.voxels.push_back(label);
    out.negative_points_W_m.push_back(p);
  }
  return out;
}

}  // namespace twinpick::planner::learning
