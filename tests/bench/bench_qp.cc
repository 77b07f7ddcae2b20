// Benchmarks of the dense QP solver (Goldfarb-Idnani), two families at n = 14 / 34 / 56:
//  - BM_QpIkLike*: the stress generator of tests/qp (6 coupling rows between every
//    consecutive pair of configurations, tight bounds, 30 % of collision rows tight at the
//    built-in feasible point): the final working set is nearly a vertex;
//  - BM_QpRealisticIk: the FACTS section 6 shape (per configuration 7 joints, a 6-row
//    pose-tracking objective J^T W J + damping with a target twist, joint-position bounds
//    that are mostly inactive, 8 collision rows of which a few are active; 6 equality rows
//    in all coupling the first and last configuration, as the place coupling does).
// Figures: docs/qp.md.  Run: build/tests/twinpick_bench --benchmark_filter=Qp
//   --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <cmath>
#include <cstdint>
#include <random>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "planner/qp/dense_qp.h"
#include "tests/qp/qp_generator.h"

namespace twinpick {
namespace {

using planner::qp::DenseQpSolver;
using planner::qp::QpProblem;
using planner::qp::QpResult;
using planner::qp::kInf;

// A fixed set of seeded problems of size n (the benchmark cycles through them).
std::vector<QpProblem> BenchProblems(int n, bool declare_blocks, int coupled_pairs) {
  std::vector<QpProblem> out;
  for (int i = 0; i < 32; ++i) {
    planner::qp::testing::IkLikeSpec spec;
    spec.blocks = planner::qp::testing::BlocksForSize(n);
    spec.step_scale = (i % 2 == 0) ? 0.5 : 2.0;
    spec.coupled_pairs = coupled_pairs;
    QpProblem p = planner::qp::testing::MakeIkLikeProblem(spec, 5000 + 31 * n + i).problem;
    if (!declare_blocks) p.hessian_blocks.clear();
    out.push_back(std::move(p));
  }
  return out;
}


// One realistic differential-IK QP over the joint steps dq (rad) of k configurations of 7
// joints (plus, at n = 34, a 6-dof place twist xi): minimise per configuration
// |J_b dq_b - e_b|_W^2 + damping |dq_b|^2; joint-position limits q_min <= q + dq <= q_max;
// 8 collision rows  -n^T J_p dq <= (distance - margin) / gain ; and 6 equality rows
// J_first dq_first - J_last dq_last (- xi) = 0 keeping the hand-object transform.
QpProblem MakeRealisticIkProblem(int n, std::uint64_t seed) {
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> uni(-1.0, 1.0);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  const int configs = n / 7;
  const int twist = n - 7 * configs;  // 6 at n = 34, else 0
  QpProblem p;
  p.H = Eigen::MatrixXd::Zero(n, n);
  p.g = Eigen::VectorXd::Zero(n);
  p.hessian_blocks.assign(configs, 7);
  if (twist > 0) p.hessian_blocks.push_back(twist);
  // Arm-like Jacobians: angular rows O(1), linear rows O(lever arm 0.1-0.8 m).
  std::vector<Eigen::MatrixXd> jac(configs);
  for (int b = 0; b < configs; ++b) {
    Eigen::MatrixXd Jb(6, 7);
    for (int j = 0; j < 7; ++j) {
      const double lever_m = 0.1 + 0.7 * unit(rng) * (7 - j) / 7.0;
      for (int i = 0; i < 3; ++i) Jb(i, j) = uni(rng);
      for (int i = 3; i < 6; ++i) Jb(i, j) = lever_m * uni(rng);
    }
    jac[b] = Jb;
    Eigen::VectorXd w(6), e(6);
    for (int i = 0; i < 6; ++i) w[i] = i < 3 ? 0.2 : 1.0;                 // rotation vs translation weight
    for (int i = 0; i < 6; ++i) e[i] = (i < 3 ? 0.05 : 0.02) * uni(rng);  // target twist (rad, m)
    Eigen::MatrixXd Hb = Jb.transpose() * w.asDiagonal() * Jb;
    Hb = 0.5 * (Hb + Hb.transpose()).eval();
    Hb.diagonal().array() += 1e-2;                                          // damping
    p.H.block(7 * b, 7 * b, 7, 7) = Hb;
    p.g.segment(7 * b, 7) = -Jb.transpose() * w.asDiagonal() * e;
  }
  if (twist > 0) {
    // Place twist cost (xi_o - xi)^T Q (xi_o - xi), Q[yaw] = 0 (upright, any yaw) + damping.
    const int s0 = 7 * configs;
    for (int i = 0; i < twist; ++i) {
      const double qi = (i == 2) ? 0.0 : 1.0;
      const double xi_o = 0.02 * uni(rng);
      p.H(s0 + i, s0 + i) = qi + 1e-2;
      p.g[s0 + i] = -qi * xi_o;
    }
  }
  // Unconstrained step, used to place the few active collision rows.
  Eigen::VectorXd x_free = Eigen::VectorXd::Zero(n);
  for (int b = 0; b < static_cast<int>(p.hessian_blocks.size()); ++b) {
    const int s0 = 7 * b, nb = p.hessian_blocks[b];
    x_free.segment(s0, nb) = -p.H.block(s0, s0, nb, nb).ldlt().solve(p.g.segment(s0, nb));
  }
  // 6 coupling rows in all: first vs last configuration (and the twist at n = 34).
  p.A_eq = Eigen::MatrixXd::Zero(6, n);
  p.A_eq.block(0, 0, 6, 7) = jac.front();
  p.A_eq.block(0, 7 * (configs - 1), 6, 7) = -jac.back();
  if (twist > 0) p.A_eq.block(0, 7 * configs, 6, twist) = -Eigen::MatrixXd::Identity(6, twist);
  p.b_eq = Eigen::VectorXd::Zero(6);
  // Joint-position bounds on the step: mostly far (0.1-1 rad), one joint in ~10 near its limit.
  p.lb = Eigen::VectorXd::Constant(n, -kInf);
  p.ub = Eigen::VectorXd::Constant(n, kInf);
  for (int i = 0; i < 7 * configs; ++i) {
    const bool near = unit(rng) < 0.1;
    p.lb[i] = -(near ? 0.002 + 0.01 * unit(rng) : 0.1 + 0.9 * unit(rng));
    p.ub[i] = near && unit(rng) < 0.5 ? 0.002 + 0.01 * unit(rng) : 0.1 + 0.9 * unit(rng);
  }
  // 8 collision rows per configuration (distance gradient through a point Jacobian); two of
  // them are cut by the free step, the rest have clearance.
  p.C = Eigen::MatrixXd::Zero(8 * configs, n);
  p.d = Eigen::VectorXd::Zero(8 * configs);
  for (int b = 0; b < configs; ++b) {
    for (int k = 0; k < 8; ++k) {
      const int row = 8 * b + k;
      Eigen::RowVectorXd c(7);
      for (int j = 0; j < 7; ++j) c[j] = 0.3 * uni(rng);
      const double along = c.dot(x_free.segment(7 * b, 7));
      if (k < 2 && along < 0.0) c = -c;  // make the step approach the obstacle
      p.C.block(row, 7 * b, 1, 7) = c;
      const double approach = c.dot(x_free.segment(7 * b, 7));
      p.d[row] = k < 2 ? 0.4 * std::abs(approach) + 1e-4 : std::abs(approach) + 0.002 + 0.02 * unit(rng);
    }
  }
  return p;
}

void RunProblems(benchmark::State& state, const std::vector<QpProblem>& problems) {  DenseQpSolver solver;
  double active = 0.0, iterations = 0.0;
  for (const QpProblem& p : problems) {
    const QpResult r = solver.Solve(p);
    if (r.status != planner::qp::QpStatus::kOptimal) state.SkipWithError(r.message.c_str());
    active += static_cast<double>(r.active_set.size());
    iterations += r.iterations;
  }
  std::size_t k = 0;
  for (auto _ : state) {
    QpResult r = solver.Solve(problems[k]);
    benchmark::DoNotOptimize(r.x.data());
    k = (k + 1) % problems.size();
  }
  state.counters["active"] = active / static_cast<double>(problems.size());
  state.counters["iterations"] = iterations / static_cast<double>(problems.size());
  state.counters["eq_rows"] = static_cast<double>(problems[0].b_eq.size());
}

void RunQp(benchmark::State& state, bool declare_blocks, int coupled_pairs) {
  RunProblems(state, BenchProblems(static_cast<int>(state.range(0)), declare_blocks, coupled_pairs));
}

// The FACTS section 6 shape, 32 seeded problems per size.
void BM_QpRealisticIk(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  std::vector<QpProblem> problems;
  for (int i = 0; i < 32; ++i) problems.push_back(MakeRealisticIkProblem(n, 9000 + 37 * n + i));
  RunProblems(state, problems);
}

// Every consecutive pair coupled (6 (k-1) equality rows), blocks declared or not.
void BM_QpIkLikeBlockDiagonal(benchmark::State& state) { RunQp(state, true, -1); }
void BM_QpIkLikeDense(benchmark::State& state) { RunQp(state, false, -1); }
// Only the first pair coupled: 6 equality rows in all (the FACTS section 6 problem shape).
void BM_QpIkLikeSixEqualities(benchmark::State& state) { RunQp(state, true, 1); }

BENCHMARK(BM_QpRealisticIk)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpIkLikeBlockDiagonal)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpIkLikeDense)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpIkLikeSixEqualities)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace twinpick
