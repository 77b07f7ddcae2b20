// The MLP layer product: both paths (Eigen's, AVX2/FMA where the CPU has it) against a double-
// precision reference, on the network's shapes and on odd ones (blocks of 32 and 8, leftover rows).
#include <gtest/gtest.h>

#include <random>
#include <vector>

#include "planner/learning/mat_vec.h"

namespace twinpick::planner::learning {
namespace {

struct Shape {
  int rows, cols, ld;
  bool bias;
};

TEST(MatVec, BothPathsMatchADoubleReference) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<float> u(-1.0f, 1.0f);
  int avx2_runs = 0;
  for (const Shape& s : {Shape{256, 27, 256, true}, Shape{256, 256, 256, true}, Shape{6, 256, 6, true},
                         Shape{45, 37, 50, false}, Shape{7, 9, 7, true}, Shape{1, 1, 1, false}}) {
    SCOPED_TRACE(std::to_string(s.rows) + " x " + std::to_string(s.cols) + ", ld " + std::to_string(s.ld));
    std::vector<float> W(static_cast<size_t>(s.ld) * s.cols), x(s.cols), b(s.rows);
    for (float& w : W) w = u(rng);
    for (float& v : x) v = u(rng);
    for (float& v : b) v = u(rng);
    // Entries between rows and ld must not be read as part of the matrix.
    for (int j = 0; j < s.cols; ++j)
      for (int i = s.rows; i < s.ld; ++i) W[i + static_cast<size_t>(j) * s.ld] = 1e30f;
    std::vector<double> reference(s.rows);
    double scale = 1.0;
    for (int i = 0; i < s.rows; ++i) {
      double acc = s.bias ? b[i] : 0.0;
      for (int j = 0; j < s.cols; ++j) acc += static_cast<double>(W[i + static_cast<size_t>(j) * s.ld]) * x[j];
      reference[i] = acc;
      scale += std::abs(acc);
    }
    const float tol = 1e-5f * static_cast<float>(scale);
    std::vector<float> portable(s.rows), avx2(s.rows), dispatched(s.rows);
    const float* bias = s.bias ? b.data() : nullptr;
    MatVecAddPortable(W.data(), s.rows, s.cols, s.ld, x.data(), bias, portable.data());
    const bool has_avx2 = MatVecAddAvx2(W.data(), s.rows, s.cols, s.ld, x.data(), bias, avx2.data());
    MatVecAdd(W.data(), s.rows, s.cols, s.ld, x.data(), bias, dispatched.data());
    for (int i = 0; i < s.rows; ++i) {
      EXPECT_NEAR(portable[i], reference[i], tol) << "row " << i;
      if (has_avx2) {
        EXPECT_NEAR(avx2[i], reference[i], tol) << "row " << i;
      }
      EXPECT_EQ(dispatched[i], has_avx2 ? avx2[i] : portable[i]) << "row " << i;  // the path it picked
    }
    avx2_runs += has_avx2;
  }
  if (avx2_runs == 0) std::printf("this CPU has no AVX2/FMA: only the portable path was checked\n");
}

}  // namespace
}  // namespace twinpick::planner::learning
