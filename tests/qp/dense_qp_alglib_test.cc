// Agreement of the dense QP solver with ALGLIB (an independent Debian solver) on 200 seeded
// IK-like problems: the same minimiser (1e-6) and the same optimal value (1e-8 relative).
#include <gtest/gtest.h>

#include <algorithm>
#include <cstdio>

#include "planner/qp/dense_qp.h"
#include "tests/qp/alglib_reference.h"
#include "tests/qp/qp_generator.h"

namespace twinpick::planner::qp {
namespace {

TEST(DenseQpAlglib, MatchesAlglibOnIkLikeProblems) {
  DenseQpSolver solver;
  int compared = 0;
  // 60 problems at n = 7, 14, 34 and 20 at n = 56 (ALGLIB is slow there).
  for (int n : {7, 14, 34, 56}) {
    const int count = n == 56 ? 20 : 60;
    double worst_dx = 0.0, worst_df = 0.0;
    for (int i = 0; i < count; ++i) {
      testing::IkLikeSpec spec;
      spec.blocks = testing::BlocksForSize(n);
      spec.step_scale = (i % 2 == 0) ? 0.5 : 2.0;
      const auto gen = testing::MakeIkLikeProblem(spec, 424242ull + 97 * n + i);
      const QpResult r = solver.Solve(gen.problem);
      ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
      const testing::AlglibSolution ref = testing::SolveWithAlglib(gen.problem);
      ASSERT_GT(ref.termination_type, 0) << "ALGLIB failed, n=" << n << " i=" << i;
      const double dx = (r.x - ref.x).cwiseAbs().maxCoeff() / (1.0 + ref.x.cwiseAbs().maxCoeff());
      const double df = std::abs(r.objective - ref.objective) / (1.0 + std::abs(ref.objective));
      EXPECT_LE(dx, 1e-6) << "n=" << n << " i=" << i;
      EXPECT_LE(df, 1e-8) << "n=" << n << " i=" << i;
      worst_dx = std::max(worst_dx, dx);
      worst_df = std::max(worst_df, df);
      ++compared;
    }
    std::printf("[ ALGLIB n=%2d ] worst |dx|/(1+|x|) %.1e, worst |df|/(1+|f|) %.1e\n", n, worst_dx, worst_df);
  }
  EXPECT_EQ(compared, 200);
}

}  // namespace
}  // namespace twinpick::planner::qp
