// The LibTorch modules: VGN-style detector with parity-folded upsampling convolutions, diffusion MLP.
#include "planner/learning/torch_nets.h"

#include <dlfcn.h>

#include <atomic>
#include <mutex>
#include <cmath>

#include "planner/perception/tsdf.h"

namespace twinpick::planner::learning::internal {

namespace {
std::atomic<int> g_conv_path{static_cast<int>(ConvPath::kOneDnn)};

// Fold matrix [2 parities, 3 coarse offsets, k fine taps]: tap d of the fine kernel reads coarse
// offset floor((p + d - k/2) / 2) for output parity p.
torch::Tensor FoldMatrix(int k) {
  auto A = torch::zeros({2, 3, k});
  const int h = k / 2;
  for (int p = 0; p < 2; ++p)
    for (int d = 0; d < k; ++d) {
      const int fine = p + d - h;
      const int coarse = static_cast<int>(std::floor(fine / 2.0));
      A[p][coarse + 1][d] = 1.0f;
    }
  return A;
}

// PyTorch's default initialisation: U(-1/sqrt(fan_in), 1/sqrt(fan_in)).
torch::Tensor UniformInit(std::vector<int64_t> shape, int64_t fan_in) {
  const double bound = 1.0 / std::sqrt(static_cast<double>(fan_in));
  return torch::empty(shape).uniform_(-bound, bound);
}
}  // namespace

void SetConvPath(ConvPath path) { g_conv_path = static_cast<int>(path); }
ConvPath GetConvPath() { return static_cast<ConvPath>(g_conv_path.load()); }

torch::Tensor Conv3d(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b, int stride, int pad) {
  if (GetConvPath() == ConvPath::kOneDnn)
    return at::mkldnn_convolution(x.contiguous(), w.contiguous(), b, {pad, pad, pad}, {stride, stride, stride},
                                  {1, 1, 1}, 1);
  return torch::conv3d(x, w, b, {stride, stride, stride}, {pad, pad, pad});
}

ParityKernel FoldParityKernel(const torch::Tensor& w, const torch::Tensor& b) {
  // W_fold[p, q, r, o, i, a, b, c] = sum_{d,e,f} A[p,a,d] A[q,b,e] A[r,c,f] w[o, i, d, e, f].
  const int64_t O = w.size(0), I = w.size(1), k = w.size(2);
  const torch::Tensor A = FoldMatrix(static_cast<int>(k)).to(w.dtype());
  torch::Tensor wf = torch::einsum("oidef,pad->oipaef", {w, A});
  wf = torch::einsum("oipaef,qbe->oipqabf", {wf, A});
  wf = torch::einsum("oipqabf,rcf->pqroiabc", {wf, A});
  return {wf.reshape({8 * O, I, 3, 3, 3}), b.repeat({8})};
}

torch::Tensor ApplyParityKernel(const torch::Tensor& x, const ParityKernel& kernel) {
  // One convolution with 8 x O outputs, then the parities interleaved into the fine grid.
  const int64_t O = kernel.w.size(0) / 8;
  const torch::Tensor y = Conv3d(x, kernel.w, kernel.b, 1, 1);
  const int64_t B = x.size(0), n0 = x.size(2), n1 = x.size(3), n2 = x.size(4);
  return y.view({B, 2, 2, 2, O, n0, n1, n2})
      .permute({0, 4, 5, 1, 6, 2, 7, 3})
      .reshape({B, O, 2 * n0, 2 * n1, 2 * n2});
}

torch::Tensor UpsampleConvParity(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  return ApplyParityKernel(x, FoldParityKernel(w, b));
}

torch::Tensor UpsampleConvReference(const torch::Tensor& x, const torch::Tensor& w, const torch::Tensor& b) {
  const torch::Tensor up = torch::upsample_nearest3d(x, std::vector<int64_t>{2 * x.size(2), 2 * x.size(3), 2 * x.size(4)});
  return torch::conv3d(up, w, b, 1, w.size(2) / 2);
}

torch::Tensor DetectorNetImpl::AddConv(const std::string& name, int in, int out, int k) {
  const int64_t fan_in = static_cast<int64_t>(in) * k * k * k;
  w_.push_back(register_parameter(name + "_w", UniformInit({out, in, k, k, k}, fan_in)));
  b_.push_back(register_parameter(name + "_b", UniformInit({out}, fan_in)));
  return w_.back();
}

DetectorNetImpl::DetectorNetImpl() {
  AddConv("enc1", 2, 16, 5);
  AddConv("enc2", 16, 32, 3);
  AddConv("enc3", 32, 64, 3);
  AddConv("dec1", 64, 64, 3);
  AddConv("dec2", 64, 32, 3);
  AddConv("dec3", 32, 16, 5);
  AddConv("embed", 64, kSceneEmbeddingSize, 5);
  AddConv("heads", 16, kHeadChannels, 1);
}

DetectorOutput DetectorNetImpl::forward(const torch::Tensor& volumes) {
  const torch::Tensor bottleneck = Encode(volumes);
  return {Heads(bottleneck), Embed(bottleneck)};
}

torch::Tensor DetectorNetImpl::Encode(const torch::Tensor& volumes) {
  // Encoder 40 -> 20 -> 10 -> 5.
  torch::Tensor x = torch::relu(Conv3d(volumes, w_[0], b_[0], 2, 2));
  x = torch::relu(Conv3d(x, w_[1], b_[1], 2, 1));
  return torch::relu(Conv3d(x, w_[2], b_[2], 2, 1));
}

torch::Tensor DetectorNetImpl::Heads(const torch::Tensor& bottleneck) {
  // Decoder 5 -> 10 -> 20 (nearest upsample + conv, parity-folded), then the 1x1 heads.
  torch::Tensor x = torch::relu(Conv3d(bottleneck, w_[3], b_[3], 1, 1));
  x = torch::relu(ApplyParityKernel(x, UpsampleKernel(4)));
  x = torch::relu(ApplyParityKernel(x, UpsampleKernel(5)));
  return torch::conv3d(x, w_[7], b_[7]);
}

ParityKernel DetectorNetImpl::UpsampleKernel(int conv) {
  if (torch::GradMode::is_enabled()) return FoldParityKernel(w_[conv], b_[conv]);
  const std::lock_guard<std::mutex> lock(kernel_mutex_);
  CachedKernel& c = kernels_[conv - 4];
  const torch::Tensor& w = w_[conv];
  const torch::Tensor& b = b_[conv];
  if (c.w_data != w.data_ptr() || c.w_version != w._version() || c.b_version != b._version()) {
    c.kernel = FoldParityKernel(w, b);
    c.w_data = w.data_ptr();
    c.w_version = w._version();
    c.b_version = b._version();
  }
  return c.kernel;
}

torch::Tensor DetectorNetImpl::Embed(const torch::Tensor& bottleneck) {
  // The k5 valid convolution over the 5^3 bottleneck is a linear map of the flattened volume (a GEMM
  // is much faster than LibTorch's 3D convolution backward here).
  return torch::addmm(b_[6], bottleneck.flatten(1), w_[6].view({w_[6].size(0), -1}).t());
}

std::vector<torch::Tensor> DetectorNetImpl::HeadParameters() { return {w_[7], b_[7]}; }

torch::Tensor UpsampleHeads(const torch::Tensor& logits20) {
  return at::upsample_trilinear3d(logits20, {2 * logits20.size(2), 2 * logits20.size(3), 2 * logits20.size(4)}, false);
}

DiffusionMlpImpl::DiffusionMlpImpl() {
  // Fixed random Fourier frequencies: a buffer (saved, never trained).
  fourier_w = register_buffer("fourier_w", torch::zeros({kFourierFeatures}));
  int in = kDiffusionInputSize;
  for (int i = 0; i < kDiffusionHiddenLayers; ++i) {
    layers.push_back(register_module("lin" + std::to_string(i), torch::nn::Linear(in, kDiffusionHidden)));
    in = kDiffusionHidden;
  }
  layers.push_back(register_module("lin" + std::to_string(kDiffusionHiddenLayers),
                                   torch::nn::Linear(in, kDiffusionOutputSize)));
}

torch::Tensor DiffusionMlpImpl::forward(const torch::Tensor& input) {
  torch::Tensor h = input;
  for (size_t i = 0; i + 1 < layers.size(); ++i) h = torch::silu(layers[i]->forward(h));
  return layers.back()->forward(h);
}

PoseCriticImpl::PoseCriticImpl() {
  int in = kCriticInputSize;
  for (int i = 0; i + 1 < kCriticLayers; ++i) {
    layers.push_back(register_module("lin" + std::to_string(i), torch::nn::Linear(in, kCriticHidden)));
    in = kCriticHidden;
  }
  layers.push_back(register_module("lin" + std::to_string(kCriticLayers - 1), torch::nn::Linear(in, 1)));
}

torch::Tensor PoseCriticImpl::forward(const torch::Tensor& features) {
  torch::Tensor h = features;
  for (size_t i = 0; i + 1 < layers.size(); ++i) h = torch::silu(layers[i]->forward(h));
  return layers.back()->forward(h).squeeze(1);
}

GraspModelImpl::GraspModelImpl() {
  detector = register_module("detector", DetectorNet());
  diffusion = register_module("diffusion", DiffusionMlp());
  critic = register_module("critic", PoseCritic());
}

GraspModel MakeModel(std::uint64_t seed) {
  torch::manual_seed(seed);
  GraspModel model;
  const std::vector<float> fw = MakeFourierWeights(seed);
  torch::NoGradGuard no_grad;
  model->diffusion->fourier_w.copy_(torch::from_blob(const_cast<float*>(fw.data()), {kFourierFeatures}, torch::kFloat));
  return model;
}

namespace {

// Each nn::Linear's weight (out x in) and bias as Eigen matrices. Torch is row-major: map as
// row-major, store column-major.
void ExportLinearLayers(std::vector<torch::nn::Linear>& layers, std::vector<Eigen::MatrixXf>* weights,
                        std::vector<Eigen::VectorXf>* biases) {
  torch::NoGradGuard no_grad;
  for (auto& layer : layers) {
    const torch::Tensor w = layer->weight.detach().contiguous().to(torch::kFloat);
    const torch::Tensor b = layer->bias.detach().contiguous().to(torch::kFloat);
    weights->push_back(Eigen::Map<const MatrixXfR>(w.data_ptr<float>(), w.size(0), w.size(1)));
    biases->push_back(Eigen::Map<const Eigen::VectorXf>(b.data_ptr<float>(), b.size(0)));
  }
}

}  // namespace

EigenDiffusionMlp ExportMlp(DiffusionMlp& mlp) {
  EigenDiffusionMlp out;
  ExportLinearLayers(mlp->layers, &out.weights, &out.biases);
  torch::NoGradGuard no_grad;
  const torch::Tensor fw = mlp->fourier_w.contiguous();
  out.fourier_w.assign(fw.data_ptr<float>(), fw.data_ptr<float>() + fw.numel());
  return out;
}

EigenCriticMlp ExportCritic(PoseCritic& critic) {
  EigenCriticMlp out;
  ExportLinearLayers(critic->layers, &out.weights, &out.biases);
  return out;
}

torch::Tensor DiffusionInput(const torch::Tensor& poses, const std::vector<int>& k, const torch::Tensor& fourier_w,
                             const torch::Tensor& condition) {
  // Time embedding per row (same function as the Eigen path), then [pose | time | condition].
  const int64_t n = poses.size(0);
  torch::Tensor time = torch::empty({n, kTimeEmbeddingSize});
  const std::vector<float> fw(fourier_w.data_ptr<float>(), fourier_w.data_ptr<float>() + fourier_w.numel());
  float* t = time.data_ptr<float>();
  for (int64_t r = 0; r < n; ++r) TimeEmbedding(fw, k[r], t + r * kTimeEmbeddingSize);
  return torch::cat({poses, time, condition}, 1);
}

torch::Tensor VolumesTensor(const std::vector<float>& scene, const std::vector<float>& target) {
  const int s = perception::kTsdfSide;
  torch::Tensor x = torch::empty({1, 2, s, s, s});
  std::copy(scene.begin(), scene.end(), x.data_ptr<float>());
  std::copy(target.begin(), target.end(), x.data_ptr<float>() + scene.size());
  return x;
}

void SetTorchThreads(int threads) {
  if (threads > 0 && torch::get_num_threads() != threads) torch::set_num_threads(threads);
  // LibTorch's BLAS (Debian's OpenBLAS, pthread build) keeps its own worker threads, which spin
  // (sched_yield) after every call beside the planner's threads: give it the same count. Looked up
  // at run time, so another BLAS provider simply has no such switch.
  // This code runs in a module opened with RTLD_LOCAL, so OpenBLAS is found by its soname.
  using SetBlasThreads = void (*)(int);
  static const auto set_blas_threads = [] {
    void* openblas = dlopen("libopenblas.so.0", RTLD_NOW | RTLD_NOLOAD);
    void* f = dlsym(openblas != nullptr ? openblas : RTLD_DEFAULT, "openblas_set_num_threads");
    return reinterpret_cast<SetBlasThreads>(f);
  }();
  if (threads > 0 && set_blas_threads != nullptr) set_blas_threads(threads);
}

}  // namespace twinpick::planner::learning::internal

namespace twinpick::planner::learning::internal {

void SetDefaultTorchThreadsOnce() {
  // One thread: on the shared 2-core machine two OpenMP threads wait on each other (docs/networks.md).
  static std::once_flag once;
  std::call_once(once, [] { SetTorchThreads(kDefaultInferenceThreads); });
}

}  // namespace twinpick::planner::learning::internal
