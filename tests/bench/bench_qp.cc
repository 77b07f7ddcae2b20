// Benchmarks of the dense QP solver (Goldfarb-Idnani) on differential-IK-like problems:
// n = 14 / 34 / 56 (2 / 4+twist / 8 configurations of 7 joints), 6 coupling equality rows
// between consecutive configurations, bounds on every variable, 8 collision rows per
// configuration; the block-diagonal path against the same problems solved as dense, and a
// lighter shape with only 6 equality rows in all.
// Figures: docs/qp.md.  Run: build/tests/twinpick_bench --benchmark_filter=Qp
//   --benchmark_repetitions=5 --benchmark_report_aggregates_only=true
#include <benchmark/benchmark.h>

#include <vector>

#include "planner/qp/dense_qp.h"
#include "tests/qp/qp_generator.h"

namespace twinpick {
namespace {

using planner::qp::DenseQpSolver;
using planner::qp::QpProblem;
using planner::qp::QpResult;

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

void RunQp(benchmark::State& state, bool declare_blocks, int coupled_pairs) {
  const int n = static_cast<int>(state.range(0));
  const std::vector<QpProblem> problems = BenchProblems(n, declare_blocks, coupled_pairs);
  DenseQpSolver solver;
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

// Every consecutive pair coupled (6 (k-1) equality rows), blocks declared or not.
void BM_QpIkLikeBlockDiagonal(benchmark::State& state) { RunQp(state, true, -1); }
void BM_QpIkLikeDense(benchmark::State& state) { RunQp(state, false, -1); }
// Only the first pair coupled: 6 equality rows in all (the FACTS section 6 problem shape).
void BM_QpIkLikeSixEqualities(benchmark::State& state) { RunQp(state, true, 1); }

BENCHMARK(BM_QpIkLikeBlockDiagonal)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpIkLikeDense)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);
BENCHMARK(BM_QpIkLikeSixEqualities)->Arg(14)->Arg(34)->Arg(56)->Unit(benchmark::kMicrosecond);

}  // namespace
}  // namespace twinpick
