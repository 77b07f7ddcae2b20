#include "twin/render/depth_noise.h"

#include <algorithm>
#include <array>
#include <cfloat>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <random>
#include <string>
#include <vector>

#include <opencv2/imgproc.hpp>

#include "common/input_error.h"
#include "twin/scene_random.h"

namespace twinpick::render {
namespace {

constexpr const char* kSource = "depth noise";
constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxRadiusPx = 16;       // edge_radius_px and mask_boundary_px
constexpr double kMaxLateralPx = 8.0;  // lateral_px (offsets are clamped to +-8 px)

// ---- Models -------------------------------------------------------------------------------

// Structured light, Kinect v1 class. Sources per field: docs/depth_noise.md.
DepthNoiseModel KinectModel() {
  DepthNoiseModel m;
  m.name = "kinect";
  m.axial_a_m = 0.0012;       // Nguyen, Izadi, Lovell 2012, eq. for 10..60 deg
  m.axial_b_per_m = 0.0019;
  m.axial_z0_m = 0.4;
  m.axial_angle_gain = 10.0;  // fitted to the paper's angular term at z = 0.8 m
  m.lateral_px = 0.8;         // Nguyen et al. 2012
  m.baseline_m = 0.075;       // IR camera - projector (Konolige, Mihelich)
  m.disparity_step_px = 1.0 / 8.0;
  m.occlusion_shadow = true;  // projector shadow
  m.edge_jump_m = 0.01;       // edges, dropouts, flying pixels: project choices (see docs)
  m.edge_radius_px = 1;
  m.edge_dropout = 0.5;
  m.random_dropout = 0.005;
  m.flying_pixel = 0.0;
  m.mask_boundary_px = 3;     // FACTS 9: a network's mask is 1-3 px off
  return m;
}

// Active stereo, RealSense D435 class. Sources per field: docs/depth_noise.md.
DepthNoiseModel D435Model() {
  DepthNoiseModel m;
  m.name = "d435";
  m.axial_a_m = 0.0;          // stereo: sigma_z = z^2 sigma_d / (f b), 1.5 mm at 0.5 m
  m.axial_b_per_m = 0.006;
  m.axial_z0_m = 0.0;
  m.axial_angle_gain = 4.0;   // project choice, as lateral_px (no datasheet figure)
  m.lateral_px = 0.5;
  m.baseline_m = 0.050;       // D435 imager baseline
  m.disparity_step_px = 1.0 / 32.0;  // D400 sub-pixel step (Intel white paper)
  m.occlusion_shadow = true;  // right-imager shadow left of near edges
  m.edge_jump_m = 0.01;       // edges, dropouts, flying pixels: project choices (see docs)
  m.edge_radius_px = 1;
  m.edge_dropout = 0.25;
  m.random_dropout = 0.01;
  m.flying_pixel = 0.25;
  m.mask_boundary_px = 3;
  return m;
}

// ---- Validation ---------------------------------------------------------------------------

// OpenCV type names for messages.
std::string TypeName(int type) {
  switch (type) {
    case CV_8UC1: return "CV_8UC1";
    case CV_8UC3: return "CV_8UC3";
    case CV_16UC1: return "CV_16UC1";
    case CV_16SC1: return "CV_16SC1";
    case CV_32SC1: return "CV_32SC1";
    case CV_32FC1: return "CV_32FC1";
    case CV_64FC1: return "CV_64FC1";
    default: return "type " + std::to_string(type);
  }
}

// A number as %g.
std::string Num(double x) {
  char text[32];
  std::snprintf(text, sizeof(text), "%g", x);
  return text;
}

// value in [lo, hi] (or (0, hi] when lo_open), finite; otherwise InputError naming field.
void CheckRange(const std::string& field, double value, double lo, double hi, bool lo_open = false) {
  const bool above_lo = lo_open ? value > lo : value >= lo;
  if (!(std::isfinite(value) && above_lo && value <= hi)) {
    throw twinpick::InputError(kSource, field,
                           Num(value) + " is outside " + (lo_open ? "(" : "[") + Num(lo) + ", " + Num(hi) + "]");
  }
}

// Every parameter in its documented range; a shadow needs a baseline.
void ValidateModel(const DepthNoiseModel& m) {
  CheckRange("model.axial_a_m", m.axial_a_m, 0.0, 1.0);
  CheckRange("model.axial_b_per_m", m.axial_b_per_m, 0.0, 1.0);
  CheckRange("model.axial_z0_m", m.axial_z0_m, 0.0, 100.0);
  CheckRange("model.axial_angle_gain", m.axial_angle_gain, 0.0, 1000.0);
  CheckRange("model.lateral_px", m.lateral_px, 0.0, kMaxLateralPx);
  CheckRange("model.baseline_m", m.baseline_m, 0.0, 10.0);
  CheckRange("model.disparity_step_px", m.disparity_step_px, 0.0, 100.0);
  CheckRange("model.edge_jump_m", m.edge_jump_m, 0.0, 100.0);
  CheckRange("model.edge_radius_px", m.edge_radius_px, 0, kMaxRadiusPx);
  CheckRange("model.edge_dropout", m.edge_dropout, 0.0, 1.0);
  CheckRange("model.flying_pixel", m.flying_pixel, 0.0, 1.0 - m.edge_dropout);
  CheckRange("model.random_dropout", m.random_dropout, 0.0, 1.0);
  CheckRange("model.mask_boundary_px", m.mask_boundary_px, 0, kMaxRadiusPx);
  if (m.occlusion_shadow && !(m.baseline_m > 0.0)) {
    throw twinpick::InputError(kSource, "model.occlusion_shadow", "needs baseline_m > 0");
  }
}

// Types, sizes and focal length, then every depth finite and >= 0 (before anything changes).
void ValidateInput(double fx_px, const cv::Mat* depth_m, const cv::Mat* mask) {
  if (depth_m == nullptr || depth_m->empty()) {
    throw twinpick::InputError(kSource, "depth_m", "empty; expected an H x W CV_32FC1 image");
  }
  if (depth_m->type() != CV_32FC1) {
    throw twinpick::InputError(kSource, "depth_m", "type " + TypeName(depth_m->type()) + "; expected CV_32FC1");
  }
  if (depth_m->dims != 2) throw twinpick::InputError(kSource, "depth_m", "must be a 2-D image");
  if (mask != nullptr && !mask->empty()) {
    if (mask->type() != CV_16UC1) {
      throw twinpick::InputError(kSource, "mask", "type " + TypeName(mask->type()) + "; expected CV_16UC1");
    }
    if (mask->rows != depth_m->rows || mask->cols != depth_m->cols) {
      throw twinpick::InputError(kSource, "mask",
                             "size " + std::to_string(mask->cols) + " x " + std::to_string(mask->rows) +
                                 "; expected the depth image's " + std::to_string(depth_m->cols) + " x " +
                                 std::to_string(depth_m->rows));
    }
  }
  CheckRange("fx_px", fx_px, 0.0, 1e5, /*lo_open=*/true);
  for (int v = 0; v < depth_m->rows; ++v) {
    const float* row = depth_m->ptr<float>(v);
    for (int u = 0; u < depth_m->cols; ++u) {
      if (!(std::isfinite(row[u]) && row[u] >= 0.0f)) {
        throw twinpick::InputError(kSource, "depth_m",
                               "value " + std::to_string(row[u]) + " at (u, v) = (" + std::to_string(u) + ", " +
                                   std::to_string(v) + "); allowed: 0 (no return) or finite > 0 m");
      }
    }
  }
}

// ---- Random numbers -----------------------------------------------------------------------

// Inverse standard normal CDF (Acklam's rational approximation, |rel. error| < 1.2e-9).
double InverseNormalCdf(double p) {
  static constexpr double a[] = {-3.969683028665376e+01, 2.209460984245205e+02, -2.759285104469687e+02,
                                 1.383577518672690e+02,  -3.066479806614716e+01, 2.506628277459239e+00};
  static constexpr double b[] = {-5.447609879822406e+01, 1.615858368580409e+02, -1.556989798598866e+02,
                                 6.680131188771972e+01,  -1.328068155288572e+01};
  static constexpr double c[] = {-7.784894002430293e-03, -3.223964580411365e-01, -2.400758277161838e+00,
                                 -2.549732539343734e+00, 4.374664141464968e+00,  2.938163982698783e+00};
  static constexpr double d[] = {7.784695709041462e-03, 3.224671290700398e-01, 2.445134137142996e+00,
                                 3.754408661907416e+00};
  const double p_low = 0.02425;
  if (p < p_low) {
    const double q = std::sqrt(-2.0 * std::log(p));
    return (((((c[0] * q + c[1]) * q + c[2]) * q + c[3]) * q + c[4]) * q + c[5]) /
           ((((d[0] * q + d[1]) * q + d[2]) * q + d[3]) * q + 1.0);
  }
  if (p > 1.0 - p_low) return -InverseNormalCdf(1.0 - p);
  const double q = p - 0.5;
  const double r = q * q;
  return (((((a[0] * r + a[1]) * r + a[2]) * r + a[3]) * r + a[4]) * r + a[5]) * q /
         (((((b[0] * r + b[1]) * r + b[2]) * r + b[3]) * r + b[4]) * r + 1.0);
}

// Standard normal quantiles at the midpoints (k + 0.5) / N, k < N: a draw is the linear
// interpolation at a 20-bit uniform (tails clipped at +-3.54 sigma; std 0.997).
constexpr int kGaussTableSize = 4096;
const std::array<float, kGaussTableSize>& GaussTable() {
  static const std::array<float, kGaussTableSize> table = [] {
    std::array<float, kGaussTableSize> t{};
    for (int k = 0; k < kGaussTableSize; ++k) {
      t[k] = static_cast<float>(InverseNormalCdf((k + 0.5) / kGaussTableSize));
    }
    return t;
  }();
  return table;
}

// N(0, 1) from 20 uniform bits: table position bits / 2^20 * N - 0.5, in 1/256 steps.
inline float Gauss(const std::array<float, kGaussTableSize>& table, std::uint32_t bits20) {
  const int t = static_cast<int>(bits20) - 128;  // position * 256
  if (t <= 0) return table[0];
  const int k = t >> 8;
  if (k >= kGaussTableSize - 1) return table[kGaussTableSize - 1];
  const float f = static_cast<float>(t & 255) * (1.0f / 256.0f);
  return table[k] + f * (table[k + 1] - table[k]);
}

// Rounded N(0, sigma) pixel offsets for a 12-bit uniform, clamped to +-8 px.
std::array<std::int8_t, kGaussTableSize> LateralOffsets(double sigma_px) {
  const auto& table = GaussTable();
  std::array<std::int8_t, kGaussTableSize> offsets{};
  for (int k = 0; k < kGaussTableSize; ++k) {
    const double px = std::clamp(std::round(sigma_px * table[k]), -kMaxLateralPx, kMaxLateralPx);
    offsets[k] = static_cast<std::int8_t>(px);
  }
  return offsets;
}

using twin::SplitMix64;  // per-object mask draws

// ---- Analysis of the clean frame ----------------------------------------------------------

// Per-pixel facts about the exact depth, all H x W, and the other per-call buffers. One per
// thread, reused from call to call (cv::Mat::create keeps a buffer of the same size and type):
// a fresh 1.2 MB image per buffer and call costs more in page faults than the noise itself.
struct CleanAnalysis {
  cv::Mat clean_m;     // CV_32FC1: copy of the input depth
  cv::Mat angle_gain;  // CV_32FC1, >= 1: axial-noise gain of the surface's angle to the axis
  cv::Mat axial_sigma_m;  // CV_32FC1: the axial Gaussian's sigma at the exact depth [m]
  cv::Mat edge;        // CV_8UC1, 1: a valid neighbour within edge_radius_px differs by > edge_jump_m
  cv::Mat z_near_m;    // CV_32FC1: nearest valid depth within edge_radius_px (flying pixels)
  cv::Mat z_far_m;     // CV_32FC1: farthest depth within edge_radius_px
  cv::Mat z_valid_m;   // CV_32FC1: scratch, depth with no-return pixels at FLT_MAX
  cv::Mat no_return;   // CV_8UC1: scratch, depth == 0
  cv::Mat shadow;      // CV_8UC1, 1: not seen from the second view (empty: no shadow)
  cv::Mat mask_original;  // CV_16UC1: copy of the input mask
};

CleanAnalysis& ThreadScratch() {
  thread_local CleanAnalysis scratch;
  return scratch;
}

// Angle gain from central (or one-sided) depth differences that do not cross a jump. With
// g = f dz/d(pixel) [m] and (x, y) the normalised pixel coordinates (square pixels, principal
// point at the image centre), the back-projected surface's normal is (-g_u, -g_v, z + g_u x +
// g_v y), so tan^2(theta) = (g_u^2 + g_v^2) / n_z^2. Gain 1 up to 60 deg, then
// 1 + gain ((theta - 60 deg) / 30 deg)^2.
void AngleGain(const cv::Mat& z_m, double fx_px, double gain, double jump_m, cv::Mat* gain_out) {
  gain_out->create(z_m.size(), CV_32FC1);
  gain_out->setTo(1.0f);
  if (gain <= 0.0) return;
  const float max_step_m = jump_m > 0.0 ? static_cast<float>(jump_m) : FLT_MAX;
  const int W = z_m.cols, H = z_m.rows;
  const float cx_px = 0.5f * (W - 1), cy_px = 0.5f * (H - 1), fx = static_cast<float>(fx_px), inv_fx = 1.0f / fx;
  // The row with a zero pad each side (0 = no neighbour), a zero row above the first and
  // below the last; tan^2 - 3 per pixel of the row (> 0: beyond 60 deg).
  std::vector<float> mid(W + 2, 0.0f), excess_tan(W);
  const std::vector<float> none(W, 0.0f);
  // One derivative [m/px] from the neighbours a (before) and b (after): central when both
  // are valid and near, one-sided when one is, 0 when none (branch-free arithmetic).
  auto derivative = [max_step_m](float z, float a, float b) {
    const float use_a = static_cast<float>((a > 0.0f) & (std::abs(z - a) <= max_step_m));
    const float use_b = static_cast<float>((b > 0.0f) & (std::abs(b - z) <= max_step_m));
    return (use_b * (b - z) + use_a * (z - a)) * (1.0f - 0.5f * use_a * use_b);
  };
  for (int v = 0; v < H; ++v) {
    const float* row = z_m.ptr<float>(v);
    std::copy(row, row + W, mid.begin() + 1);
    const float* above = v > 0 ? z_m.ptr<float>(v - 1) : none.data();
    const float* below = v + 1 < H ? z_m.ptr<float>(v + 1) : none.data();
    const float y = (v - cy_px) * inv_fx;
    const float* m = mid.data() + 1;
    float* excess = excess_tan.data();
    for (int u = 0; u < W; ++u) {
      const float z = m[u];
      const float g_u = fx * derivative(z, m[u - 1], m[u + 1]);
      const float g_v = fx * derivative(z, above[u], below[u]);
      const float n_z = z + g_u * (static_cast<float>(u) - cx_px) * inv_fx + g_v * y;
      excess[u] = g_u * g_u + g_v * g_v - 3.0f * n_z * n_z;
    }
    // The few steep pixels: theta and the gain.
    float* out_row = gain_out->ptr<float>(v);
    for (int u = 0; u < W; ++u) {
      if (!(excess_tan[u] > 0.0f && m[u] > 0.0f)) continue;
      const float g_u = fx * derivative(m[u], m[u - 1], m[u + 1]);
      const float g_v = fx * derivative(m[u], above[u], below[u]);
      const float n_z = m[u] + g_u * (static_cast<float>(u) - cx_px) * inv_fx + g_v * y;
      const double theta = std::atan2(std::sqrt(double(g_u) * g_u + double(g_v) * g_v), std::abs(double(n_z)));
      const double excess = (theta - kPi / 3.0) / (kPi / 6.0);
      out_row[u] = static_cast<float>(1.0 + gain * excess * excess);
    }
  }
}

// Discontinuities and the near/far depths within the radius (min/max filters; 0 is no return).
void EdgesAndRange(const cv::Mat& z_m, const DepthNoiseModel& m, CleanAnalysis* a) {
  a->edge.create(z_m.size(), CV_8UC1);
  a->edge.setTo(0);
  if (m.edge_radius_px <= 0 || !(m.edge_jump_m > 0.0)) return;
  const cv::Mat window = cv::getStructuringElement(cv::MORPH_RECT, cv::Size(2 * m.edge_radius_px + 1, 2 * m.edge_radius_px + 1));
  // Far: max over the window (zeros never win unless all are zero).
  cv::dilate(z_m, a->z_far_m, window, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  // Near: min over valid depths only (zeros -> FLT_MAX first).
  z_m.copyTo(a->z_valid_m);
  cv::compare(z_m, 0.0, a->no_return, cv::CMP_LE);
  a->z_valid_m.setTo(FLT_MAX, a->no_return);
  cv::erode(a->z_valid_m, a->z_near_m, window, cv::Point(-1, -1), 1, cv::BORDER_REPLICATE);
  const float jump = static_cast<float>(m.edge_jump_m);
  for (int v = 0; v < z_m.rows; ++v) {
    const float* z = z_m.ptr<float>(v);
    const float* near = a->z_near_m.ptr<float>(v);
    const float* far = a->z_far_m.ptr<float>(v);
    std::uint8_t* e = a->edge.ptr<std::uint8_t>(v);
    for (int u = 0; u < z_m.cols; ++u) {
      e[u] = z[u] > 0.0f && (far[u] - z[u] > jump || z[u] - near[u] > jump) ? 1 : 0;
    }
  }
}

// Occlusion from the second view at +x_C (baseline b): pixel u lands at u - fx b / z there; it
// is hidden when a pixel to its right lands left of it (right-to-left scan, running minimum).
void OcclusionShadow(const cv::Mat& z_m, double fx_px, double baseline_m, cv::Mat* shadow_out) {
  shadow_out->create(z_m.size(), CV_8UC1);
  shadow_out->setTo(0);
  cv::Mat& shadow = *shadow_out;
  const double fb = fx_px * baseline_m;
  for (int v = 0; v < z_m.rows; ++v) {
    const float* z = z_m.ptr<float>(v);
    std::uint8_t* s = shadow.ptr<std::uint8_t>(v);
    double min_x_px = DBL_MAX;
    for (int u = z_m.cols - 1; u >= 0; --u) {
      if (z[u] <= 0.0f) continue;
      const double x_px = u - fb / z[u];
      if (min_x_px < x_px) {
        s[u] = 1;
      } else {
        min_x_px = x_px;
      }
    }
  }
}

// The axial Gaussian: sigma_z(z) = a + b (z - z0)^2 times the angle gain; with quantisation
// (inv_K = step / (fx b), 0 = off) its variance less the rounding's (z^2 inv_K)^2 / 12.
struct AxialTerms {
  float a_m = 0.0f, b_per_m = 0.0f, z0_m = 0.0f, inv_K = 0.0f;
};

inline float AxialVariance(const AxialTerms& t, float z, float gain) {
  const float dz = z - t.z0_m;
  const float sigma_m = (t.a_m + t.b_per_m * dz * dz) * gain;
  const float q_m = z * z * t.inv_K;
  return std::max(0.0f, sigma_m * sigma_m - q_m * q_m * (1.0f / 12.0f));
}

// The axial sigma of every pixel of the exact frame (branch-free pass, then OpenCV's sqrt).
void AxialSigma(const AxialTerms& t, const cv::Mat& z_m, const cv::Mat& gain, cv::Mat* sigma_m) {
  sigma_m->create(z_m.size(), CV_32FC1);
  const int n = z_m.rows * z_m.cols;
  const float* z = z_m.ptr<float>(0);
  const float* g = gain.ptr<float>(0);
  float* out = sigma_m->ptr<float>(0);
  for (int i = 0; i < n; ++i) out[i] = AxialVariance(t, z[i], g[i]);
  cv::sqrt(*sigma_m, *sigma_m);
}

// ---- The depth pass -----------------------------------------------------------------------

// Lateral -> occlusion/random/edge dropouts and flying pixels -> axial Gaussian -> disparity
// quantisation, one pixel at a time from the clean copy. One mt19937_64 draw per pixel in
// row-major order, whatever happens to the pixel, so the draws at a pixel depend on (seed,
// pixel) only. Its bits: 0-11 and 12-23 the lateral offsets (u, v), 24-43 the Gaussian, 44-63
// the event uniform (random dropout, then, renormalised, edge dropout / flying pixel).
void NoisyDepth(const DepthNoiseModel& m, const AxialTerms& axial, std::uint64_t seed, double fx_px,
                const cv::Mat& clean_m, const CleanAnalysis& a, cv::Mat* out_m) {
  const auto& gauss = GaussTable();
  const auto lateral = LateralOffsets(m.lateral_px);
  const bool quantise = m.baseline_m > 0.0 && m.disparity_step_px > 0.0;
  const bool edges = !a.edge.empty() && m.edge_radius_px > 0 && m.edge_jump_m > 0.0;
  // Quantisation: k = K / z steps of disparity, K = fx b / step; the depth step is z^2 / K.
  const float K = quantise ? static_cast<float>(fx_px * m.baseline_m / m.disparity_step_px) : 0.0f;
  // The depth levels K / k for the k of depths >= 5 cm (the same floats as the division).
  std::vector<float> level_m(quantise ? static_cast<std::size_t>(std::min(65536.0f, K / 0.05f + 2.0f)) : 0);
  for (std::size_t k = 1; k < level_m.size(); ++k) level_m[k] = K / static_cast<float>(k);
  // Event thresholds on the 20-bit uniform e: e < random -> dropped; otherwise, at an edge,
  // e' = (e - random) / (1 - random) < edge_dropout -> dropped, < + flying_pixel -> flying.
  constexpr double kEventScale = 1048576.0;  // 2^20
  const auto random_code = static_cast<std::uint32_t>(std::ceil(m.random_dropout * kEventScale));
  const double rest = std::max(1e-12, 1.0 - m.random_dropout);
  const auto edge_code = static_cast<std::uint32_t>(std::ceil((m.random_dropout + m.edge_dropout * rest) * kEventScale));
  const double fly_end = m.random_dropout + (m.edge_dropout + m.flying_pixel) * rest;
  const auto fly_code = static_cast<std::uint32_t>(std::ceil(fly_end * kEventScale));
  const float fly_scale = static_cast<float>(1.0 / std::max(1.0, double(fly_code) - double(edge_code)));
  const int W = clean_m.cols, H = clean_m.rows;
  // Continuous H x W buffers (made by copyTo / create), indexed v * W + u.
  const float* clean = clean_m.ptr<float>(0);
  const float* sigma = a.axial_sigma_m.ptr<float>(0);
  std::mt19937_64 rng(seed);
  for (int v = 0; v < H; ++v) {
    float* out = out_m->ptr<float>(v);
    const std::uint8_t* shadow = a.shadow.empty() ? nullptr : a.shadow.ptr<std::uint8_t>(v);
    const std::uint8_t* edge = a.edge.ptr<std::uint8_t>(v);
    for (int u = 0; u < W; ++u) {
      const std::uint64_t r = rng();
      out[u] = 0.0f;
      if (shadow != nullptr && shadow[u]) continue;
      // Lateral: the depth of a neighbour displaced by rounded N(0, lateral_px) per axis.
      const int su = std::clamp(u + lateral[r & 0xFFF], 0, W - 1);
      const int sv = std::clamp(v + lateral[(r >> 12) & 0xFFF], 0, H - 1);
      float z = clean[sv * W + su];
      if (z <= 0.0f) continue;
      float sigma_m = sigma[sv * W + su];
      // Random dropouts anywhere; dropouts and flying pixels at discontinuities.
      const auto e = static_cast<std::uint32_t>(r >> 44);
      if (e < random_code) continue;
      if (edges && edge[u] && e < fly_code) {
        if (e < edge_code) continue;
        const float near = a.z_near_m.at<float>(v, u), far = a.z_far_m.at<float>(v, u);
        z = near + static_cast<float>(e - edge_code) * fly_scale * (far - near);
        sigma_m = std::sqrt(AxialVariance(axial, z, a.angle_gain.at<float>(v, u)));
      }
      // Axial: sigma_z(z) * angle gain, less the variance the quantisation adds.
      z += sigma_m * Gauss(gauss, static_cast<std::uint32_t>((r >> 24) & 0xFFFFF));
      if (z <= 0.0f) continue;
      // Disparity quantisation: K / z steps rounded to the nearest integer (0: no return).
      if (quantise) {
        const float k = K / z + 0.5f;
        if (k < 1.0f) continue;
        if (k < static_cast<float>(level_m.size())) {
          z = level_m[static_cast<int>(k)];
        } else if (k < 1e9f) {
          z = K / static_cast<float>(static_cast<int>(k));
        }
      }
      out[u] = z;
    }
  }
}

// ---- The mask pass ------------------------------------------------------------------------

// Bounding box of one label: [u0, u1] x [v0, v1].
struct LabelBox {
  int u0 = INT32_MAX, v0 = INT32_MAX, u1 = -1, v1 = -1;
};

// Per object (label > 0): erode or dilate by r in [1, max_px], drawn from SplitMix64(seed,
// label). Erosions first (to 0), then dilations from the original mask in ascending label order.
void NoisyMask(int max_px, std::uint64_t seed, cv::Mat* original_scratch, cv::Mat* mask) {
  // Boxes of every label present, one pass.
  std::vector<LabelBox> boxes;
  std::vector<int> labels;
  for (int v = 0; v < mask->rows; ++v) {
    const std::uint16_t* row = mask->ptr<std::uint16_t>(v);
    for (int u = 0; u < mask->cols; ++u) {
      if (row[u] == 0) continue;
      if (row[u] >= boxes.size()) boxes.resize(row[u] + 1);
      LabelBox& b = boxes[row[u]];
      if (b.u1 < 0) labels.push_back(row[u]);
      b.u0 = std::min(b.u0, u), b.u1 = std::max(b.u1, u);
      b.v0 = std::min(b.v0, v), b.v1 = std::max(b.v1, v);
    }
  }
  std::sort(labels.begin(), labels.end());
  mask->copyTo(*original_scratch);
  const cv::Mat& original = *original_scratch;
  struct Dilation {
    cv::Rect roi;
    cv::Mat added;  // CV_8UC1 in roi: pixels the object grows onto
    int label;
  };
  std::vector<Dilation> dilations;
  for (int label : labels) {
    // The object's draw: radius and direction.
    const std::uint64_t draw = SplitMix64(seed ^ (0x6d61736bULL << 32) ^ static_cast<std::uint64_t>(label));
    int r = 1 + static_cast<int>(draw % static_cast<std::uint64_t>(max_px));
    const bool dilate = ((draw >> 40) & 1) != 0;
    const LabelBox& b = boxes[label];
    const cv::Rect roi = cv::Rect(cv::Point(b.u0 - r, b.v0 - r), cv::Point(b.u1 + r + 1, b.v1 + r + 1)) &
                         cv::Rect(0, 0, mask->cols, mask->rows);
    const cv::Mat inside = original(roi) == label;
    if (dilate) {
      cv::Mat grown;
      cv::dilate(inside, grown, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
      dilations.push_back({roi, grown & ~inside, label});
      continue;
    }
    // Erosion (the image border is not a boundary); shrink r until something is left.
    for (; r >= 1; --r) {
      cv::Mat shrunk;
      cv::erode(inside, shrunk, cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * r + 1, 2 * r + 1)));
      if (cv::countNonZero(shrunk) == 0) continue;
      cv::Mat target = (*mask)(roi);
      target.setTo(0, inside & ~shrunk);
      break;
    }
  }
  for (const Dilation& d : dilations) {
    cv::Mat target = (*mask)(d.roi);
    target.setTo(d.label, d.added);
  }
}

}  // namespace

const std::vector<std::string>& DepthNoiseNames() {
  static const std::vector<std::string> names = {"none", "kinect", "d435"};
  return names;
}

DepthNoiseModel DepthNoiseByName(const std::string& name) {
  if (name == "none") return DepthNoiseModel{};
  if (name == "kinect") return KinectModel();
  if (name == "d435") return D435Model();
  throw twinpick::InputError("--depth-noise", "model", "unknown '" + name + "'; use none, kinect or d435");
}

void ApplyDepthNoise(const DepthNoiseModel& model, std::uint64_t seed, double fx_px, cv::Mat* depth_m,
                     cv::Mat* mask) {
  if (model.IsNone()) return;
  // Everything checked before anything changes.
  ValidateModel(model);
  ValidateInput(fx_px, depth_m, mask);
  // Facts of the exact frame, then the noisy depth from a clean copy.
  CleanAnalysis& analysis = ThreadScratch();
  depth_m->copyTo(analysis.clean_m);
  const cv::Mat& clean_m = analysis.clean_m;
  AngleGain(clean_m, fx_px, model.axial_angle_gain, model.edge_jump_m, &analysis.angle_gain);
  EdgesAndRange(clean_m, model, &analysis);
  if (model.occlusion_shadow) {
    OcclusionShadow(clean_m, fx_px, model.baseline_m, &analysis.shadow);
  } else {
    analysis.shadow.release();
  }
  // The axial sigma of every exact pixel, then the per-pixel pass.
  AxialTerms axial;
  axial.a_m = static_cast<float>(model.axial_a_m);
  axial.b_per_m = static_cast<float>(model.axial_b_per_m);
  axial.z0_m = static_cast<float>(model.axial_z0_m);
  if (model.baseline_m > 0.0 && model.disparity_step_px > 0.0) {
    axial.inv_K = static_cast<float>(model.disparity_step_px / (fx_px * model.baseline_m));
  }
  AxialSigma(axial, clean_m, analysis.angle_gain, &analysis.axial_sigma_m);
  NoisyDepth(model, axial, seed, fx_px, clean_m, analysis, depth_m);
  // The mask's boundary, from its own stream.
  if (mask != nullptr && !mask->empty() && model.mask_boundary_px > 0) {
    NoisyMask(model.mask_boundary_px, SplitMix64(seed), &analysis.mask_original, mask);
  }
}

}  // namespace twinpick::render
