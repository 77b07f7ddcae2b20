// Eigen inference of the diffusion MLP.
#include "planner/learning/eigen_mlp.h"

namespace twinpick::planner::learning {

namespace {
// SiLU in place: x * sigmoid(x).
void Silu(Eigen::MatrixXf& x) { x.array() = x.array() / (1.0f + (-x.array()).exp()); }
}  // namespace

Eigen::MatrixXf EigenDiffusionMlp::Forward(const Eigen::MatrixXf& poses_27xB, int k,
                                           const Eigen::VectorXf& condition_131) const {
  // First layer: pose columns times their weight block, plus the per-call bias from time and condition.
  const Eigen::MatrixXf& W0 = weights[0];
  Eigen::VectorXf time(kTimeEmbeddingSize);
  TimeEmbedding(fourier_w, k, time.data());
  const Eigen::VectorXf bias0 = biases[0] + W0.middleCols(kPoseEncodingSize, kTimeEmbeddingSize) * time +
                                W0.rightCols(kGrsBinInputs + kSceneEmbeddingSize) * condition_131;
  Eigen::MatrixXf h = W0.leftCols(kPoseEncodingSize) * poses_27xB;
  h.colwise() += bias0;
  Silu(h);
  // Hidden layers, then the linear output layer.
  const size_t n = weights.size();
  for (size_t i = 1; i < n; ++i) {
    Eigen::MatrixXf next = weights[i] * h;
    next.colwise() += biases[i];
    if (i + 1 < n) Silu(next);
    h.swap(next);
  }
  return h;
}

}  // namespace twinpick::planner::learning
