#pragma once
// Seeded generator of differential-IK-like QPs (shared by tests/qp and tests/bench/bench_qp.cc):
// one 7-joint configuration per Hessian block (H_b = J_b^T W J_b + damping I, J_b a random 6x7
// "Jacobian"), 6 coupling equality rows between consecutive configurations, bounds on every
// variable, collision-like rows touching one configuration each. Feasible by construction: a
// point x_f is drawn first and every right-hand side leaves it feasible.
#include <algorithm>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Core>

#include "planner/qp/dense_qp.h"

namespace twinpick::planner::qp::testing {

struct IkLikeSpec {
  std::vector<int> blocks{7, 7};   // Hessian block sizes (configurations)
  int coupling_rows = 6;           // equality rows per consecutive pair of blocks
  int coupled_pairs = -1;          // how many consecutive pairs are coupled (-1: all)
  int collision_rows_per_block = 8;
  double damping = 1e-3;           // added to each block's diagonal
  double step_scale = 1.0;         // size of the target twists (larger: more constraints active)
  bool bounds = true;
  double tight_fraction = 0.3;     // share of collision rows that are active at x_f
  double feasible_scale = 0.03;    // |x_f|_inf: distance of the built-in feasible point from 0
  double bound_half_width = 0.1;   // bounds [-w, w] (widened to contain x_f), w scaled by U(0.5, 1.5)
};

// The generated problem together with the feasible point used to build it.
struct IkLikeProblem {
  QpProblem problem;
  Eigen::VectorXd x_feasible;
};

inline IkLikeProblem MakeIkLikeProblem(const IkLikeSpec& spec, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto rand_matrix = [&](int r, int c) {
    Eigen::MatrixXd M(r, c);
    for (int j = 0; j < c; ++j)
      for (int i = 0; i < r; ++i) M(i, j) = uni(rng);
    return M;
  };
  int n = 0;
  std::vector<int> start;
  for (int b : spec.blocks) {
    start.push_back(n);
    n += b;
  }
  const int num_blocks = static_cast<int>(spec.blocks.size());
  IkLikeProblem out;
  QpProblem& p = out.problem;
  p.hessian_blocks = spec.blocks;
  // Feasible point first (joint steps of a few centiradians).
  Eigen::VectorXd x_f(n);
  for (int i = 0; i < n; ++i) x_f[i] = spec.feasible_scale * uni(rng);
  out.x_feasible = x_f;
  // Objective: weighted task errors per block, H = J^T W J + damping I, g = -J^T W e.
  p.H = Eigen::MatrixXd::Zero(n, n);
  p.g = Eigen::VectorXd::Zero(n);
  for (int b = 0; b < num_blocks; ++b) {
    const int nb = spec.blocks[b];
    const Eigen::MatrixXd Jb = rand_matrix(6, nb);
    Eigen::VectorXd w(6);
    for (int i = 0; i < 6; ++i) w[i] = 0.3 + unit(rng);
    Eigen::VectorXd e(6);
    for (int i = 0; i < 6; ++i) e[i] = spec.step_scale * 0.3 * uni(rng);
    Eigen::MatrixXd Hb = Jb.transpose() * w.asDiagonal() * Jb;
    Hb = 0.5 * (Hb + Hb.transpose()).eval();
    Hb.diagonal().array() += spec.damping;
    p.H.block(start[b], start[b], nb, nb) = Hb;
    p.g.segment(start[b], nb) = -Jb.transpose() * w.asDiagonal() * e;
  }
  // Coupling equalities between consecutive blocks: [J_a, -J_b] x = [J_a, -J_b] x_f.
  const int pairs = spec.coupled_pairs < 0 ? std::max(0, num_blocks - 1)
                                           : std::min(spec.coupled_pairs, std::max(0, num_blocks - 1));
  const int m_eq = spec.coupling_rows * pairs;
  p.A_eq = Eigen::MatrixXd::Zero(m_eq, n);
  for (int b = 0; b < pairs; ++b) {
    const int r0 = b * spec.coupling_rows;
    p.A_eq.block(r0, start[b], spec.coupling_rows, spec.blocks[b]) = rand_matrix(spec.coupling_rows, spec.blocks[b]);
    p.A_eq.block(r0, start[b + 1], spec.coupling_rows, spec.blocks[b + 1]) =
        -rand_matrix(spec.coupling_rows, spec.blocks[b + 1]);
  }
  p.b_eq = p.A_eq * x_f;
  // Collision-like rows on one block each: c^T x <= c^T x_f + margin (some with zero margin).
  const int m_in = spec.collision_rows_per_block * num_blocks;
  p.C = Eigen::MatrixXd::Zero(m_in, n);
  p.d = Eigen::VectorXd::Zero(m_in);
  for (int b = 0; b < num_blocks; ++b) {
    for (int k = 0; k < spec.collision_rows_per_block; ++k) {
      const int row = b * spec.collision_rows_per_block + k;
      p.C.block(row, start[b], 1, spec.blocks[b]) = rand_matrix(1, spec.blocks[b]);
      const double margin = unit(rng) < spec.tight_fraction ? 0.0 : 0.05 * unit(rng);
      p.d[row] = p.C.row(row).dot(x_f) + margin;
    }
  }
  // Bounds around 0 (a per-step joint limit), containing x_f.
  if (spec.bounds) {
    p.lb.resize(n);
    p.ub.resize(n);
    for (int i = 0; i < n; ++i) {
      p.lb[i] = std::min(-spec.bound_half_width * (0.5 + unit(rng)), x_f[i] - 0.005);
      p.ub[i] = std::max(spec.bound_half_width * (0.5 + unit(rng)), x_f[i] + 0.005);
    }
  }
  return out;
}

// Block sizes of the problem sizes used in tests and benchmarks: n = 7, 14, 34, 56.
inline std::vector<int> BlocksForSize(int n) {
  if (n == 34) return {7, 7, 7, 7, 6};  // four configurations and a 6-dof twist variable
  return std::vector<int>(n / 7, 7);
}

}  // namespace twinpick::planner::qp::testing
