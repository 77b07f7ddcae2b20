// The MLP layer product, with an AVX2/FMA path picked once per process (see mat_vec.h).
#include "planner/learning/mat_vec.h"

#include <Eigen/Core>
#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TWINPICK_MAT_VEC_AVX2 1
#endif

namespace twinpick::planner::learning {
namespace {

#ifdef TWINPICK_MAT_VEC_AVX2

// AVX2/FMA: rows in blocks of 64 (eight independent 8-float accumulators, enough to hide the
// fused multiply-add's latency), every column's contribution fused in.
__attribute__((target("avx2,fma"))) void MatVecAvx2Kernel(const float* W, int rows, int cols, int ld,
                                                          const float* x, const float* b, float* y) {
  int i = 0;
  for (; i + 64 <= rows; i += 64) {
    __m256 a[8];
    for (int r = 0; r < 8; ++r) a[r] = b != nullptr ? _mm256_loadu_ps(b + i + 8 * r) : _mm256_setzero_ps();
    const float* col = W + i;
    for (int j = 0; j < cols; ++j, col += ld) {
      const __m256 xj = _mm256_set1_ps(x[j]);
      for (int r = 0; r < 8; ++r) a[r] = _mm256_fmadd_ps(_mm256_loadu_ps(col + 8 * r), xj, a[r]);
    }
    for (int r = 0; r < 8; ++r) _mm256_storeu_ps(y + i + 8 * r, a[r]);
  }
  for (; i + 8 <= rows; i += 8) {
    __m256 a = b != nullptr ? _mm256_loadu_ps(b + i) : _mm256_setzero_ps();
    const float* col = W + i;
    for (int j = 0; j < cols; ++j, col += ld) a = _mm256_fmadd_ps(_mm256_loadu_ps(col), _mm256_set1_ps(x[j]), a);
    _mm256_storeu_ps(y + i, a);
  }
  // Fewer than 8 rows left (the output layer's 6): masked lanes, the rest as above.
  if (i < rows) {
    const int left = rows - i;
    alignas(32) int mask_bits[8];
    for (int r = 0; r < 8; ++r) mask_bits[r] = r < left ? -1 : 0;
    const __m256i mask = _mm256_load_si256(reinterpret_cast<const __m256i*>(mask_bits));
    __m256 a = b != nullptr ? _mm256_maskload_ps(b + i, mask) : _mm256_setzero_ps();
    const float* col = W + i;
    for (int j = 0; j < cols; ++j, col += ld) a = _mm256_fmadd_ps(_mm256_maskload_ps(col, mask), _mm256_set1_ps(x[j]), a);
    _mm256_maskstore_ps(y + i, mask, a);
  }
}

// Whether this CPU runs the AVX2/FMA kernel (asked once).
bool HasAvx2Fma() {
  static const bool has = __builtin_cpu_supports("avx2") && __builtin_cpu_supports("fma");
  return has;
}
#endif  // TWINPICK_MAT_VEC_AVX2 (other CPUs: Eigen's product only)

}  // namespace

void MatVecAddPortable(const float* W, int rows, int cols, int ld, const float* x, const float* b, float* y) {
  const Eigen::Map<const Eigen::MatrixXf, 0, Eigen::OuterStride<>> Wm(W, rows, cols, Eigen::OuterStride<>(ld));
  const Eigen::Map<const Eigen::VectorXf> xm(x, cols);
  Eigen::Map<Eigen::VectorXf> ym(y, rows);
  if (b != nullptr) {
    ym = Wm * xm + Eigen::Map<const Eigen::VectorXf>(b, rows);
  } else {
    ym.noalias() = Wm * xm;
  }
}

bool MatVecAddAvx2(const float* W, int rows, int cols, int ld, const float* x, const float* b, float* y) {
#ifdef TWINPICK_MAT_VEC_AVX2
  if (!HasAvx2Fma()) return false;
  MatVecAvx2Kernel(W, rows, cols, ld, x, b, y);
  return true;
#else
  (void)W, (void)rows, (void)cols, (void)ld, (void)x, (void)b, (void)y;
  return false;
#endif
}

void MatVecAdd(const float* W, int rows, int cols, int ld, const float* x, const float* b, float* y) {
  if (!MatVecAddAvx2(W, rows, cols, ld, x, b, y)) MatVecAddPortable(W, rows, cols, ld, x, b, y);
}

}  // namespace twinpick::planner::learning
