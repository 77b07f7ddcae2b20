// KKT certificate of the dense QP solver on 1000 seeded IK-like problems (n = 7, 14, 34, 56),
// and agreement of the block-diagonal path with the dense (undeclared blocks) path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "planner/qp/dense_qp.h"
#include "tests/qp/qp_generator.h"
#include "tests/qp/qp_kkt.h"

namespace twinpick::planner::qp {
namespace {

using testing::ComputeKkt;
using testing::IkLikeSpec;
using testing::KktResiduals;
using testing::MakeIkLikeProblem;

// The spec of problem `i` of size n: step sizes and tight-row shares vary with i.
IkLikeSpec SpecFor(int n, int i) {
  IkLikeSpec spec;
  spec.blocks = testing::BlocksForSize(n);
  const double scales[] = {0.1, 0.3, 1.0, 3.0, 10.0};
  spec.step_scale = scales[i % 5];
  spec.tight_fraction = (i % 3) * 0.25;
  spec.damping = (i % 2 == 0) ? 1e-3 : 1e-2;
  return spec;
}

TEST(DenseQpKkt, RandomIkLikeProblemsSatisfyKktConditions) {
  DenseQpSolver solver;
  int solved = 0;
  for (int n : {7, 14, 34, 56}) {
    KktResiduals worst;
    int max_active_inequalities = 0;
    for (int i = 0; i < 250; ++i) {
      const auto gen = MakeIkLikeProblem(SpecFor(n, i), 1000003ull * n + i);
      const QpProblem& p = gen.problem;
      const QpResult r = solver.Solve(p);
      ASSERT_EQ(r.status, QpStatus::kOptimal) << "n=" << n << " i=" << i << ": " << r.message;
      const KktResiduals k = ComputeKkt(p, r);
      EXPECT_LE(k.primal, 1e-8) << "n=" << n << " i=" << i;
      EXPECT_LE(k.dual, 1e-8) << "n=" << n << " i=" << i;
      EXPECT_LE(k.complementarity, 1e-8) << "n=" << n << " i=" << i;
      EXPECT_LE(k.stationarity, 1e-8) << "n=" << n << " i=" << i;
      // The reported objective is the objective at x.
      const double f = 0.5 * r.x.dot(p.H * r.x) + p.g.dot(r.x);
      EXPECT_NEAR(r.objective, f, 1e-12 * (1.0 + std::abs(f)));
      // Multipliers are nonzero only on the reported active set.
      const int m_eq = static_cast<int>(p.b_eq.size()), m_in = static_cast<int>(p.d.size());
      std::vector<char> active(m_eq + m_in + 2 * n, 0);
      for (int id : r.active_set) active.at(id) = 1;
      for (int j = 0; j < m_in; ++j) {
        if (!active[m_eq + j]) {
          EXPECT_EQ(r.z_in[j], 0.0);
        }
      }
      for (int j = 0; j < n; ++j) {
        if (!active[m_eq + m_in + j]) {
          EXPECT_EQ(r.z_lb[j], 0.0);
        }
        if (!active[m_eq + m_in + n + j]) {
          EXPECT_EQ(r.z_ub[j], 0.0);
        }
      }
      max_active_inequalities =
          std::max(max_active_inequalities, static_cast<int>(r.active_set.size()) - m_eq);
      worst.primal = std::max(worst.primal, k.primal);
      worst.dual = std::max(worst.dual, k.dual);
      worst.complementarity = std::max(worst.complementarity, k.complementarity);
      worst.stationarity = std::max(worst.stationarity, k.stationarity);
      ++solved;
    }
    // The problems exercise the inequality machinery (not just the equality phase).
    EXPECT_GE(max_active_inequalities, 3) << "n=" << n;
    std::printf("[ KKT n=%2d ] worst primal %.1e dual %.1e complementarity %.1e stationarity %.1e\n", n,
                worst.primal, worst.dual, worst.complementarity, worst.stationarity);
  }
  EXPECT_EQ(solved, 1000);
}

TEST(DenseQpKkt, BlockDiagonalPathMatchesDensePath) {
  DenseQpSolver block_solver, dense_solver;
  for (int n : {14, 34, 56}) {
    for (int i = 0; i < 20; ++i) {
      const auto gen = MakeIkLikeProblem(SpecFor(n, i), 77 + i);
      QpProblem dense = gen.problem;
      dense.hessian_blocks.clear();
      const QpResult rb = block_solver.Solve(gen.problem);
      const QpResult rd = dense_solver.Solve(dense);
      ASSERT_EQ(rb.status, QpStatus::kOptimal);
      ASSERT_EQ(rd.status, QpStatus::kOptimal);
      EXPECT_LE((rb.x - rd.x).cwiseAbs().maxCoeff(), 1e-9) << "n=" << n << " i=" << i;
      EXPECT_EQ(rb.active_set, rd.active_set) << "n=" << n << " i=" << i;
      EXPECT_NEAR(rb.objective, rd.objective, 1e-10 * (1.0 + std::abs(rd.objective)));
    }
  }
}

}  // namespace
}  // namespace twinpick::planner::qp
