// Dense QP solver on hand-made cases: multiplier signs, closed-form equality-only solutions,
// feasible unconstrained minimum, infeasible and invalid problems, iteration limit, warm reuse.
#include <gtest/gtest.h>

#include <Eigen/Cholesky>
#include <Eigen/LU>

#include "planner/qp/dense_qp.h"
#include "tests/qp/qp_generator.h"
#include "tests/qp/qp_kkt.h"

namespace twinpick::planner::qp {
namespace {

// min 1/2 x^2 + g x over one variable, no constraints yet.
QpProblem Scalar(double g) {
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(1, 1);
  p.g = Eigen::VectorXd::Constant(1, g);
  return p;
}

TEST(DenseQpCases, MultiplierSignsFollowTheHeaderConvention) {
  DenseQpSolver solver;
  // x <= 0.5 as an upper bound: x = 0.5, H x + g + z_ub = 0 -> z_ub = 0.5.
  QpProblem p = Scalar(-1.0);
  p.lb = Eigen::VectorXd::Constant(1, -kInf);
  p.ub = Eigen::VectorXd::Constant(1, 0.5);
  QpResult r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.5, 1e-14);
  EXPECT_NEAR(r.z_ub[0], 0.5, 1e-14);
  EXPECT_EQ(r.z_lb[0], 0.0);
  EXPECT_EQ(r.active_set, std::vector<int>({1}));  // m_eq + m_in + n + 0
  // The same as a row C x <= d: z_in = 0.5, id m_eq + 0.
  p = Scalar(-1.0);
  p.C = Eigen::MatrixXd::Constant(1, 1, 1.0);
  p.d = Eigen::VectorXd::Constant(1, 0.5);
  r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.z_in[0], 0.5, 1e-14);
  EXPECT_EQ(r.active_set, std::vector<int>({0}));
  // x >= 0 as a lower bound with g = +1: x = 0, H x + g - z_lb = 0 -> z_lb = 1.
  p = Scalar(1.0);
  p.lb = Eigen::VectorXd::Zero(1);
  r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.0, 1e-14);
  EXPECT_NEAR(r.z_lb[0], 1.0, 1e-14);
  EXPECT_EQ(r.active_set, std::vector<int>({0}));
  // x = 0.5 as an equality: H x + g + y = 0 -> y = 0.5.
  p = Scalar(-1.0);
  p.A_eq = Eigen::MatrixXd::Constant(1, 1, 2.0);
  p.b_eq = Eigen::VectorXd::Constant(1, 1.0);
  r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_NEAR(r.x[0], 0.5, 1e-14);
  EXPECT_NEAR(r.y_eq[0], 0.25, 1e-14);  // 0.5 - 1 + 2 y = 0
  EXPECT_NEAR(r.objective, 0.125 - 0.5, 1e-14);
}

TEST(DenseQpCases, EqualityOnlyProblemsMatchTheClosedFormKktSolve) {
  DenseQpSolver solver;
  for (int seed = 0; seed < 20; ++seed) {
    testing::IkLikeSpec spec;
    spec.blocks = testing::BlocksForSize(seed % 2 == 0 ? 14 : 34);
    spec.collision_rows_per_block = 0;
    spec.bounds = false;
    const QpProblem p = testing::MakeIkLikeProblem(spec, 900 + seed).problem;
    const int n = p.num_variables(), m = static_cast<int>(p.b_eq.size());
    // [H A^T; A 0] [x; y] = [-g; b].
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
    K.topLeftCorner(n, n) = p.H;
    K.topRightCorner(n, m) = p.A_eq.transpose();
    K.bottomLeftCorner(m, n) = p.A_eq;
    Eigen::VectorXd rhs(n + m);
    rhs << -p.g, p.b_eq;
    const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
    const QpResult r = solver.Solve(p);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_LE((r.x - sol.head(n)).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + sol.head(n).cwiseAbs().maxCoeff()));
    EXPECT_LE((r.y_eq - sol.tail(m)).cwiseAbs().maxCoeff(), 1e-8 * (1.0 + sol.tail(m).cwiseAbs().maxCoeff()));
    EXPECT_EQ(static_cast<int>(r.active_set.size()), m);
  }
}

TEST(DenseQpCases, RedundantEqualityRowsAreSkipped) {
  testing::IkLikeSpec spec;
  QpProblem p = testing::MakeIkLikeProblem(spec, 5).problem;
  // Append a copy of row 0 and the sum of rows 1 and 2 (consistent, dependent).
  const int m = static_cast<int>(p.A_eq.rows());
  p.A_eq.conservativeResize(m + 2, Eigen::NoChange);
  p.b_eq.conservativeResize(m + 2);
  p.A_eq.row(m) = p.A_eq.row(0);
  p.b_eq[m] = p.b_eq[0];
  p.A_eq.row(m + 1) = p.A_eq.row(1) + p.A_eq.row(2);
  p.b_eq[m + 1] = p.b_eq[1] + p.b_eq[2];
  DenseQpSolver solver;
  const QpResult r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal) << r.message;
  EXPECT_LE(testing::ComputeKkt(p, r).Max(), 1e-8);
}

TEST(DenseQpCases, FeasibleUnconstrainedMinimumHasNoActiveInequality) {
  testing::IkLikeSpec spec;
  spec.blocks = {7, 7, 7};
  spec.coupling_rows = 0;
  QpProblem p = testing::MakeIkLikeProblem(spec, 11).problem;
  const Eigen::VectorXd x_free = -p.H.llt().solve(p.g);
  // Loosen every inequality and bound so that the free minimum is strictly inside.
  p.d = p.C * x_free + Eigen::VectorXd::Constant(p.d.size(), 0.1);
  p.lb = x_free - Eigen::VectorXd::Constant(p.g.size(), 1.0);
  p.ub = x_free + Eigen::VectorXd::Constant(p.g.size(), 1.0);
  DenseQpSolver solver;
  const QpResult r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  EXPECT_TRUE(r.active_set.empty());
  EXPECT_EQ(r.iterations, 0);
  EXPECT_LE((r.x - x_free).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_EQ(r.z_in.cwiseAbs().maxCoeff(), 0.0);
}

TEST(DenseQpCases, BoxQpWithDiagonalHessianIsTheClampedMinimum) {
  QpProblem p;
  const int n = 9;
  p.H = Eigen::MatrixXd::Zero(n, n);
  p.g.resize(n);
  p.lb.resize(n);
  p.ub.resize(n);
  for (int i = 0; i < n; ++i) {
    p.H(i, i) = 1.0 + i;
    p.g[i] = (i % 3 - 1) * 5.0 + 0.3 * i;
    p.lb[i] = i == 4 ? -kInf : -1.0;
    p.ub[i] = i == 5 ? kInf : 1.0;
  }
  p.hessian_blocks = std::vector<int>(n, 1);
  DenseQpSolver solver;
  const QpResult r = solver.Solve(p);
  ASSERT_EQ(r.status, QpStatus::kOptimal);
  for (int i = 0; i < n; ++i) {
    EXPECT_NEAR(r.x[i], std::clamp(-p.g[i] / p.H(i, i), p.lb[i], p.ub[i]), 1e-14) << i;
  }
}

TEST(DenseQpCases, InfeasibleProblemsAreReported) {
  DenseQpSolver solver;
  // Bound x0 >= 1 against the row x0 + x1 <= 0 with x1 <= -... (x1 in [0, 1]).
  QpProblem p;
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.lb = Eigen::Vector2d(1.0, 0.0);
  p.ub = Eigen::Vector2d(2.0, 1.0);
  p.C = Eigen::RowVector2d(1.0, 1.0);
  p.d = Eigen::VectorXd::Constant(1, 0.5);
  EXPECT_EQ(solver.Solve(p).status, QpStatus::kInfeasible);
  // Two contradictory rows: x0 + x1 <= -1 and x0 + x1 >= 1.
  p = QpProblem();
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.C.resize(2, 2);
  p.C << 1, 1, -1, -1;
  p.d = Eigen::Vector2d(-1.0, -1.0);
  EXPECT_EQ(solver.Solve(p).status, QpStatus::kInfeasible);
  // Inconsistent equalities: x0 + x1 = 1 and 2 x0 + 2 x1 = 3.
  p = QpProblem();
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.A_eq.resize(2, 2);
  p.A_eq << 1, 1, 2, 2;
  p.b_eq = Eigen::Vector2d(1.0, 3.0);
  QpResult r = solver.Solve(p);
  EXPECT_EQ(r.status, QpStatus::kInfeasible);
  EXPECT_FALSE(r.message.empty());
  // Equality outside the bounds: x0 = 5 with x0 <= 1.
  p = QpProblem();
  p.H = Eigen::MatrixXd::Identity(2, 2);
  p.g = Eigen::VectorXd::Zero(2);
  p.A_eq = Eigen::RowVector2d(1.0, 0.0);
  p.b_eq = Eigen::VectorXd::Constant(1, 5.0);
  p.ub = Eigen::Vector2d(1.0, 1.0);
  EXPECT_EQ(solver.Solve(p).status, QpStatus::kInfeasible);
  // IK-like problems with one extra row below the minimum of c^T x over the box.
  for (int seed = 0; seed < 20; ++seed) {
    testing::IkLikeSpec spec;
    spec.blocks = testing::BlocksForSize(seed % 2 == 0 ? 14 : 56);
    QpProblem q = testing::MakeIkLikeProblem(spec, 300 + seed).problem;
    const int n = q.num_variables(), m = static_cast<int>(q.C.rows());
    Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
    for (int i = 0; i < n; i += 3) c[i] = 1.0 + 0.1 * i;
    double box_min = 0.0;
    for (int i = 0; i < n; ++i) box_min += c[i] > 0 ? c[i] * q.lb[i] : c[i] * q.ub[i];
    q.C.conservativeResize(m + 1, Eigen::NoChange);
    q.d.conservativeResize(m + 1);
    q.C.row(m) = c;
    q.d[m] = box_min - 0.01;
    EXPECT_EQ(solver.Solve(q).status, QpStatus::kInfeasible) << seed;
  }
}

TEST(DenseQpCases, InvalidProblemsAreReported) {
  DenseQpSolver solver;
  testing::IkLikeSpec spec;
  const QpProblem good = testing::MakeIkLikeProblem(spec, 1).problem;
  ASSERT_EQ(solver.Solve(good).status, QpStatus::kOptimal);
  auto expect_invalid = [&](const QpProblem& p, const char* what) {
    std::string why;
    EXPECT_FALSE(p.IsValid(&why)) << what;
    EXPECT_FALSE(why.empty()) << what;
    const QpResult r = solver.Solve(p);
    EXPECT_EQ(r.status, QpStatus::kInvalidProblem) << what;
    EXPECT_FALSE(r.message.empty()) << what;
  };
  std::string why;
  EXPECT_TRUE(good.IsValid(&why)) << why;
  QpProblem p = good;
  p.H.conservativeResize(14, 13);
  expect_invalid(p, "H not square");
  p = good;
  p.g[3] = std::nan("");
  expect_invalid(p, "NaN in g");
  p = good;
  p.C(2, 1) = kInf;
  expect_invalid(p, "inf in C");
  p = good;
  p.b_eq.conservativeResize(p.b_eq.size() - 1);
  expect_invalid(p, "b_eq too short");
  p = good;
  p.lb[2] = p.ub[2] + 0.1;
  expect_invalid(p, "lb > ub");
  p = good;
  p.ub.resize(3);
  expect_invalid(p, "ub wrong size");
  p = good;
  p.hessian_blocks = {7, 6};
  expect_invalid(p, "blocks do not sum to n");
  p = good;
  p.H(9, 2) = p.H(2, 9) = 0.1;
  expect_invalid(p, "H nonzero outside the blocks");
  p = good;
  p.H(9, 2) = 0.1;  // below the first block only
  expect_invalid(p, "H nonzero below a block");
  p = good;
  p.H(2, 9) = 0.1;  // above the second block only
  expect_invalid(p, "H nonzero above a block");
  p = good;
  p.H(1, 0) += 0.5;
  expect_invalid(p, "H not symmetric");
  p = QpProblem();
  expect_invalid(p, "no variables");
  // Not positive definite: IsValid passes, the Cholesky factorisation rejects it.
  p = good;
  p.H.block(7, 7, 7, 7) = -Eigen::MatrixXd::Identity(7, 7);
  EXPECT_TRUE(p.IsValid(nullptr));
  QpResult r = solver.Solve(p);
  EXPECT_EQ(r.status, QpStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("positive definite"), std::string::npos) << r.message;
  p = good;
  p.H.block(0, 0, 7, 7) = Eigen::VectorXd::Ones(7) * Eigen::RowVectorXd::Ones(7);  // rank one
  EXPECT_EQ(solver.Solve(p).status, QpStatus::kInvalidProblem);
  // The solver still works after the rejections.
  EXPECT_EQ(solver.Solve(good).status, QpStatus::kOptimal);
}

TEST(DenseQpCases, IterationLimitIsReported) {
  testing::IkLikeSpec spec;
  spec.blocks = testing::BlocksForSize(34);
  spec.step_scale = 3.0;
  const QpProblem p = testing::MakeIkLikeProblem(spec, 2).problem;
  DenseQpSolver solver;
  const QpResult full = solver.Solve(p);
  ASSERT_EQ(full.status, QpStatus::kOptimal);
  ASSERT_GT(full.iterations, 5);
  QpOptions o;
  o.max_iterations = full.iterations - 1;
  const QpResult cut = solver.Solve(p, o);
  EXPECT_EQ(cut.status, QpStatus::kIterationLimit);
  EXPECT_EQ(cut.iterations, o.max_iterations);
  o.max_iterations = full.iterations;
  EXPECT_EQ(solver.Solve(p, o).status, QpStatus::kOptimal);
}

TEST(DenseQpCases, WarmReuseGivesIdenticalResults) {
  DenseQpSolver reused;
  std::vector<QpProblem> problems;
  for (int n : {14, 56, 14, 34, 7, 56}) {
    testing::IkLikeSpec spec;
    spec.blocks = testing::BlocksForSize(n);
    problems.push_back(testing::MakeIkLikeProblem(spec, 40 + n).problem);
  }
  for (int round = 0; round < 2; ++round) {
    for (const QpProblem& p : problems) {
      DenseQpSolver fresh;
      const QpResult a = fresh.Solve(p);
      const QpResult b = reused.Solve(p);
      ASSERT_EQ(a.status, QpStatus::kOptimal);
      EXPECT_EQ(a.status, b.status);
      EXPECT_EQ(a.x, b.x);  // bitwise
      EXPECT_EQ(a.y_eq, b.y_eq);
      EXPECT_EQ(a.z_in, b.z_in);
      EXPECT_EQ(a.z_lb, b.z_lb);
      EXPECT_EQ(a.z_ub, b.z_ub);
      EXPECT_EQ(a.active_set, b.active_set);
      EXPECT_EQ(a.iterations, b.iterations);
    }
  }
}

TEST(DenseQpCases, AvxAndSse2RotationsGiveTheSameBits) {
  // One to eight configurations, blocks and equalities as in the IK and denoising problems: the
  // rotation chains' two code paths agree bit for bit.
  for (int n : {7, 14, 21, 34, 42, 56}) {
    for (std::uint64_t seed = 1; seed <= 8; ++seed) {
      testing::IkLikeSpec spec;
      spec.blocks = testing::BlocksForSize(n);
      const QpProblem p = testing::MakeIkLikeProblem(spec, 500 + 10 * n + seed).problem;
      DenseQpSolver s1, s2;
      detail::SetAvxRotations(false);
      const QpResult a = s1.Solve(p);
      detail::SetAvxRotations(true);
      const QpResult b = s2.Solve(p);
      ASSERT_EQ(a.status, QpStatus::kOptimal) << "n " << n << " seed " << seed;
      EXPECT_EQ(a.x, b.x) << "n " << n << " seed " << seed;  // bitwise
      EXPECT_EQ(a.y_eq, b.y_eq);
      EXPECT_EQ(a.z_in, b.z_in);
      EXPECT_EQ(a.active_set, b.active_set);
      EXPECT_EQ(a.iterations, b.iterations);
    }
  }
}

TEST(DenseQpCases, StatusNames) {
  EXPECT_STREQ(ToString(QpStatus::kOptimal), "optimal");
  EXPECT_STREQ(ToString(QpStatus::kInfeasible), "infeasible");
  EXPECT_STREQ(ToString(QpStatus::kIterationLimit), "iteration_limit");
  EXPECT_STREQ(ToString(QpStatus::kInvalidProblem), "invalid_problem");
}

}  // namespace
}  // namespace twinpick::planner::qp
