#pragma once
// y = W x + b for the diffusion MLP's layers (float, W column-major with leading dimension ld).
// On a CPU with AVX2 and FMA the product runs in 8-float lanes with fused multiply-adds; elsewhere
// it is Eigen's product. The two paths round differently (by a few float ulps), so a network's
// outputs, like its OpenBLAS-backed detector's, depend on the CPU's instruction set; on one
// machine they are the same for every run and thread count.
namespace twinpick::planner::learning {

// rows, cols >= 1; W[i + j * ld] is W(i, j); b may be null (no bias).
void MatVecAdd(const float* W, int rows, int cols, int ld, const float* x, const float* b, float* y);

// The two paths by name, for the tests: Eigen's, and the AVX2 one (false: this CPU, or a non-x86
// build, has no AVX2/FMA).
void MatVecAddPortable(const float* W, int rows, int cols, int ld, const float* x, const float* b, float* y);
bool MatVecAddAvx2(const float* W, int rows, int cols, int ld, const float* x, const float* b, float* y);

}  // namespace twinpick::planner::learning
