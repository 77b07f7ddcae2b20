#pragma once
// The diffusion MLP's inference in Eigen (float), on weights exported from the LibTorch module:
// input [pose 27 | time 32 | bin 3 | scene 128] -> hidden (SiLU) x kDiffusionHiddenLayers -> 6.
// The conditioning part of the first layer (bin + scene + time) is folded into a bias per call.
#include <vector>

#include <Eigen/Core>

#include "planner/learning/diffusion_process.h"

namespace twinpick::planner::learning {

inline constexpr int kDiffusionHidden = 256;
inline constexpr int kDiffusionHiddenLayers = 3;   // linear layers: 3 hidden + 1 output

using MatrixXfR = Eigen::Matrix<float, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;

struct EigenDiffusionMlp {
  // layers[i]: weight (out x in) and bias (out), the LibTorch nn::Linear layout.
  std::vector<Eigen::MatrixXf> weights;
  std::vector<Eigen::VectorXf> biases;
  std::vector<float> fourier_w;   // kFourierFeatures

  bool Empty() const { return weights.empty(); }
  // Displacement outputs (6 x batch, network units) for encoded poses (27 x batch) at step k
  // with the conditioning vector [bin one-hot 3 | scene 128].
  Eigen::MatrixXf Forward(const Eigen::MatrixXf& poses_27xB, int k, const Eigen::VectorXf& condition_131) const;
};

// The MLP for one conditioning vector, one pose at a time: the first layer's bias from the
// condition and from the time embedding of every step k = 1..kDiffusionSteps is folded once, so a
// step is the pose block of the first layer and the hidden layers, with no allocation. The same
// outputs as Forward with a batch of one (up to float rounding). Keeps a reference to mlp.
class FoldedDiffusionMlp {
 public:
  FoldedDiffusionMlp(const EigenDiffusionMlp& mlp, const Eigen::VectorXf& condition_131);
  // Outputs (6, network units) for one encoded pose (27 floats) at step k in [1, kDiffusionSteps].
  void Forward(const float* pose_27, int k, float* out_6) const;

 private:
  const EigenDiffusionMlp& mlp_;
  Eigen::MatrixXf bias0_;  // hidden x kDiffusionSteps: column k - 1 for step k
};

}  // namespace twinpick::planner::learning
