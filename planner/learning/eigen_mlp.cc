// Eigen inference of the diffusion MLP.
#include "planner/learning/eigen_mlp.h"

#include <stdexcept>
#include <string>

#include "planner/learning/mat_vec.h"

namespace twinpick::planner::learning {

namespace {
// SiLU in place: x * sigmoid(x) (a batch matrix, or one fixed-size activation).
template <typename Matrix>
void Silu(Matrix& x) {
  x.array() = x.array() / (1.0f + (-x.array()).exp());
}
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

FoldedDiffusionMlp::FoldedDiffusionMlp(const EigenDiffusionMlp& mlp, const Eigen::VectorXf& condition_131)
    : mlp_(mlp) {
  for (size_t i = 0; i + 1 < mlp.weights.size(); ++i)
    if (mlp.weights[i].rows() != kDiffusionHidden || (i > 0 && mlp.weights[i].cols() != kDiffusionHidden))
      throw std::logic_error("FoldedDiffusionMlp: hidden layers must be " + std::to_string(kDiffusionHidden) + " wide");
  if (mlp.weights.size() < 2 || mlp.weights.back().rows() != kDiffusionOutputSize ||
      mlp.weights.back().cols() != kDiffusionHidden)
    throw std::logic_error("FoldedDiffusionMlp: the output layer must be " + std::to_string(kDiffusionOutputSize) + " x " +
                           std::to_string(kDiffusionHidden));
  // bias0[:, k-1] = b0 + W0_time time(k) + W0_condition condition.
  const Eigen::MatrixXf& W0 = mlp.weights[0];
  const Eigen::VectorXf fixed = mlp.biases[0] + W0.rightCols(kGrsBinInputs + kSceneEmbeddingSize) * condition_131;
  Eigen::MatrixXf time(kTimeEmbeddingSize, kDiffusionSteps);
  for (int k = 1; k <= kDiffusionSteps; ++k) TimeEmbedding(mlp.fourier_w, k, time.col(k - 1).data());
  bias0_ = W0.middleCols(kPoseEncodingSize, kTimeEmbeddingSize) * time;
  bias0_.colwise() += fixed;
}

void FoldedDiffusionMlp::Forward(const float* pose_27, int k, float* out_6) const {
  // Fixed-size activations on the stack (two, used in turn); the weights stay where the MLP holds them.
  using Hidden = Eigen::Matrix<float, kDiffusionHidden, 1>;
  Hidden h, next;
  const Eigen::MatrixXf& W0 = mlp_.weights[0];
  MatVecAdd(W0.data(), kDiffusionHidden, kPoseEncodingSize, static_cast<int>(W0.outerStride()), pose_27,
            bias0_.col(k - 1).data(), h.data());
  Silu(h);
  const size_t n = mlp_.weights.size();
  for (size_t i = 1; i + 1 < n; ++i) {
    MatVecAdd(mlp_.weights[i].data(), kDiffusionHidden, kDiffusionHidden, kDiffusionHidden, h.data(),
              mlp_.biases[i].data(), next.data());
    Silu(next);
    h.swap(next);
  }
  const Eigen::MatrixXf& W_out = mlp_.weights[n - 1];
  MatVecAdd(W_out.data(), kDiffusionOutputSize, kDiffusionHidden, static_cast<int>(W_out.outerStride()), h.data(),
            mlp_.biases[n - 1].data(), out_6);
}

}  // namespace twinpick::planner::learning
