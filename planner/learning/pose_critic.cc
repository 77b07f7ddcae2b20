#include "planner/learning/pose_critic.h"

#include <algorithm>
#include <cmath>

namespace twinpick::planner::learning {

const std::array<Eigen::Vector3d, kCriticProbePoints>& CriticProbePoints_H() {
  static const std::array<Eigen::Vector3d, kCriticProbePoints> points = [] {
    std::array<Eigen::Vector3d, kCriticProbePoints> p;
    int n = 0;
    // The closing line between the pads (the object must be there).
    for (double y : {-0.030, -0.020, -0.010, 0.0, 0.010, 0.020, 0.030}) p[n++] = Eigen::Vector3d(0, y, 0);
    // Along the approach between the fingers: toward the palm and past the pad centre.
    for (double z : {-0.030, -0.015, 0.015}) p[n++] = Eigen::Vector3d(0, 0, z);
    // The open fingers (85 mm stroke plus half a finger), at the pad and halfway to the palm.
    for (double y : {-0.048, 0.048})
      for (double z : {0.0, -0.020}) p[n++] = Eigen::Vector3d(0, y, z);
    // The palm face, centre and its two ends along x, and one behind it.
    p[n++] = Eigen::Vector3d(0, 0, -0.050);
    p[n++] = Eigen::Vector3d(-0.030, 0, -0.050);
    p[n++] = Eigen::Vector3d(0.030, 0, -0.050);
    return p;
  }();
  return points;
}

int VoxelIndexAt(const CriticGrids& g, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d u = (p_W - g.origin_W_m) / g.voxel_m;
  const int i = static_cast<int>(std::floor(u.x())), j = static_cast<int>(std::floor(u.y())),
            k = static_cast<int>(std::floor(u.z()));
  if (i < 0 || j < 0 || k < 0 || i >= g.side || j >= g.side || k >= g.side) return -1;
  return (i * g.side + j) * g.side + k;
}

namespace {

// Trilinear value at p_W between voxel centres (clamped at the border); 1 (free) outside the cube.
float Probe(const float* values, const CriticGrids& g, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d u = (p_W - g.origin_W_m) / g.voxel_m - Eigen::Vector3d::Constant(0.5);
  if ((u.array() < -0.5).any() || (u.array() > g.side - 0.5).any()) return 1.0f;
  const Eigen::Vector3d c = u.cwiseMax(0.0).cwiseMin(g.side - 1.0);
  const int i0 = std::min(static_cast<int>(c.x()), g.side - 2), j0 = std::min(static_cast<int>(c.y()), g.side - 2),
            k0 = std::min(static_cast<int>(c.z()), g.side - 2);
  const double fx = c.x() - i0, fy = c.y() - j0, fz = c.z() - k0;
  double v = 0.0;
  for (int di = 0; di < 2; ++di)
    for (int dj = 0; dj < 2; ++dj)
      for (int dk = 0; dk < 2; ++dk) {
        const double w = (di ? fx : 1 - fx) * (dj ? fy : 1 - fy) * (dk ? fz : 1 - fz);
        v += w * values[((i0 + di) * g.side + (j0 + dj)) * g.side + (k0 + dk)];
      }
  return static_cast<float>(v);
}

}  // namespace

void CriticFeatures(const CriticGrids& grids, const float* heads7, const Eigen::Isometry3d& X_WH,
                    const Eigen::Vector3d& centre_W, float* out) {
  // Pose encoding, then scene / target probes, then the heads.
  EncodePose(X_WH, centre_W, out);
  int n = kPoseEncodingSize;
  for (const Eigen::Vector3d& p_H : CriticProbePoints_H()) {
    const Eigen::Vector3d p_W = X_WH * p_H;
    out[n++] = Probe(grids.scene, grids, p_W);
    out[n++] = Probe(grids.target, grids, p_W);
  }
  for (int c = 0; c < kCriticHeadFeatures; ++c) out[n++] = heads7[c];
}

Eigen::VectorXf EigenCriticMlp::Logits(const Eigen::MatrixXf& features) const {
  Eigen::MatrixXf h = features;
  for (size_t l = 0; l < weights.size(); ++l) {
    h = (weights[l] * h).colwise() + biases[l];
    if (l + 1 < weights.size()) h = h.array() / (1.0f + (-h.array()).exp());  // SiLU
  }
  return h.row(0).transpose();
}

}  // namespace twinpick::planner::learning
