// DenseQpSolver::Resolve: a solve of the previous problem's H and A_eq with other right-hand sides
// or collision rows starts from the equalities' factorisation and reaches a fresh solve's optimum.
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include <gtest/gtest.h>

#include "planner/qp/dense_qp.h"
#include "tests/qp/qp_generator.h"
#include "tests/qp/qp_kkt.h"

namespace twinpick::planner::qp {
namespace {

// The seeded IK-like problem of size n with the given step scale (more active rows when larger).
QpProblem Problem(int n, int seed, double step_scale) {
  testing::IkLikeSpec spec;
  spec.blocks = testing::BlocksForSize(n);
  spec.step_scale = step_scale;
  spec.tight_fraction = 0.5;
  return testing::MakeIkLikeProblem(spec, 7000 + seed).problem;
}

// Resolve of `next` after Solve of `first` against a fresh solver's Solve of `next`.
void ExpectResolveMatchesFreshSolve(const QpProblem& first, const QpProblem& next) {
  DenseQpSolver reused;
  reused.Solve(first);
  const QpResult again = reused.Resolve(next);
  DenseQpSolver fresh;
  const QpResult expected = fresh.Solve(next);
  ASSERT_EQ(again.status, expected.status) << again.message << " / " << expected.message;
  if (expected.status != QpStatus::kOptimal) return;
  EXPECT_LE((again.x - expected.x).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + expected.x.cwiseAbs().maxCoeff()));
  EXPECT_LE(testing::ComputeKkt(next, again).Max(), 1e-8);
  EXPECT_EQ(again.active_set, expected.active_set);
}

TEST(DenseQpResolve, OtherRightHandSidesReachTheFreshOptimum) {
  for (int n : {14, 34, 56}) {
    for (int seed = 0; seed < 10; ++seed) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", seed " + std::to_string(seed));
      const QpProblem first = Problem(n, seed, seed % 2 ? 3.0 : 1.0);
      // Smaller equality corrections (the denoising step's retries).
      QpProblem smaller = first;
      smaller.b_eq *= 0.25;
      ExpectResolveMatchesFreshSolve(first, smaller);
      // Another linear term.
      QpProblem other_g = first;
      other_g.g *= -0.5;
      ExpectResolveMatchesFreshSolve(first, other_g);
    }
  }
}

TEST(DenseQpResolve, MoreCollisionRowsReachTheFreshOptimum) {
  for (int n : {14, 34, 56}) {
    for (int seed = 0; seed < 10; ++seed) {
      SCOPED_TRACE("n = " + std::to_string(n) + ", seed " + std::to_string(seed));
      const QpProblem full = Problem(n, 100 + seed, 3.0);
      ASSERT_GE(full.C.rows(), 4);
      // The first solve sees half the rows (a narrow collision query), the second all of them.
      QpProblem half = full;
      const int m = static_cast<int>(full.C.rows()) / 2;
      half.C = full.C.topRows(m);
      half.d = full.d.head(m);
      ExpectResolveMatchesFreshSolve(half, full);
      ExpectResolveMatchesFreshSolve(full, half);
    }
  }
}

TEST(DenseQpResolve, ResolveAfterAnInfeasibleSolveStillStartsRight) {
  // The first solve fails in its inequality phase (a row contradicting a bound); the second,
  // without that row, must reach the fresh optimum from the factorisation left behind.
  const QpProblem ok = Problem(34, 3, 1.0);
  QpProblem bad = ok;
  const int m = static_cast<int>(bad.C.rows());
  bad.C.conservativeResize(m + 2, Eigen::NoChange);
  bad.d.conservativeResize(m + 2);
  bad.C.row(m).setZero();
  bad.C(m, 0) = 1.0;
  bad.d[m] = -1.0;  // x_0 <= -1
  bad.C.row(m + 1).setZero();
  bad.C(m + 1, 0) = -1.0;
  bad.d[m + 1] = -1.0;  // x_0 >= 1
  DenseQpSolver check;
  ASSERT_EQ(check.Solve(bad).status, QpStatus::kInfeasible);
  ExpectResolveMatchesFreshSolve(bad, ok);
}

TEST(DenseQpResolve, WithNothingToStartFromItIsSolve) {
  const QpProblem a = Problem(14, 1, 1.0), b = Problem(56, 2, 1.0);
  // First call: no factorisation yet; other sizes: not the previous problem's.
  for (const QpProblem* p : {&a, &b}) {
    DenseQpSolver solver, fresh;
    if (p == &b) solver.Solve(a);
    const QpResult r = solver.Resolve(*p), e = fresh.Solve(*p);
    ASSERT_EQ(r.status, QpStatus::kOptimal);
    EXPECT_EQ(r.x, e.x);  // bitwise: the same path
    EXPECT_EQ(r.iterations, e.iterations);
  }
  // An invalid problem is reported as by Solve.
  DenseQpSolver solver;
  solver.Solve(a);
  QpProblem broken = a;
  broken.b_eq[0] = std::nan("");
  const QpResult r = solver.Resolve(broken);
  EXPECT_EQ(r.status, QpStatus::kInvalidProblem);
  EXPECT_NE(r.message.find("b_eq"), std::string::npos) << r.message;
}

TEST(DenseQpResolve, ChecksThePartsThatMayChangeAndTrustsHAndAeqEntries) {
  const QpProblem a = Problem(56, 3, 1.0);
  ASSERT_GT(a.C.rows(), 0);
  // A non-finite g, b_eq, C, d, lb or ub: Resolve reports it, naming the part.
  const std::vector<std::pair<std::string, std::function<void(QpProblem&)>>> breaks = {
      {"g", [](QpProblem& p) { p.g[3] = std::nan(""); }},
      {"b_eq", [](QpProblem& p) { p.b_eq[1] = std::nan(""); }},
      {"C", [](QpProblem& p) { p.C(0, 2) = std::nan(""); }},
      {"d", [](QpProblem& p) { p.d[0] = std::nan(""); }},
      {"lb", [](QpProblem& p) { p.lb[4] = std::nan(""); }},
      {"ub", [](QpProblem& p) { p.ub[5] = std::nan(""); }},
  };
  for (const auto& [part, do_break] : breaks) {
    DenseQpSolver solver;
    ASSERT_EQ(solver.Solve(a).status, QpStatus::kOptimal);
    QpProblem broken = a;
    do_break(broken);
    const QpResult r = solver.Resolve(broken);
    EXPECT_EQ(r.status, QpStatus::kInvalidProblem) << part;
    EXPECT_NE(r.message.find(part), std::string::npos) << part << ": " << r.message;
  }
  // The entries of H and A_eq are the caller's promise (checked by the Solve before): the reduced
  // check does not read them, the full one does; their shapes are checked by both.
  QpProblem promised = a;
  promised.H(0, 0) = std::nan("");
  promised.A_eq(0, 0) = std::nan("");
  std::string why;
  EXPECT_TRUE(promised.IsValidBesideFixedParts(&why)) << why;
  EXPECT_FALSE(promised.IsValid(&why));
  QpProblem wrong_shape = a;
  wrong_shape.A_eq.conservativeResize(Eigen::NoChange, a.num_variables() - 1);
  EXPECT_FALSE(wrong_shape.IsValidBesideFixedParts(&why));
  EXPECT_NE(why.find("A_eq"), std::string::npos) << why;
}

TEST(DenseQpResolve, RedundantEqualitiesAreCheckedAgainstTheNewRightHandSide) {
  // A copy of equality row 0: consistent in the first problem, contradicting it in the second.
  QpProblem p = Problem(14, 5, 1.0);
  const int m = static_cast<int>(p.A_eq.rows());
  p.A_eq.conservativeResize(m + 1, Eigen::NoChange);
  p.b_eq.conservativeResize(m + 1);
  p.A_eq.row(m) = p.A_eq.row(0);
  p.b_eq[m] = p.b_eq[0];
  QpProblem contradicting = p;
  contradicting.b_eq[m] += 0.1;
  ExpectResolveMatchesFreshSolve(p, contradicting);
  DenseQpSolver fresh;
  EXPECT_EQ(fresh.Solve(contradicting).status, QpStatus::kInfeasible);
  // And consistent again after the failure.
  QpProblem scaled = p;
  scaled.b_eq *= 0.5;
  ExpectResolveMatchesFreshSolve(contradicting, scaled);
}

}  // namespace
}  // namespace twinpick::planner::qp
