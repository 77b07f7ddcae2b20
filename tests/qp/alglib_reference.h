#pragma once
// The independent oracle: ALGLIB's dense QP solver (Debian libalglib-dev, BLEIC active-set
// algorithm with tight stopping tolerances) on the same QpProblem.
#include <cmath>

#include <Eigen/Core>
#include <libalglib/optimization.h>

#include "planner/qp/dense_qp.h"

namespace twinpick::planner::qp::testing {

struct AlglibSolution {
  int termination_type = 0;  // ALGLIB's code: > 0 converged, -3 infeasible
  Eigen::VectorXd x;
  double objective = 0.0;
};

inline AlglibSolution SolveWithAlglib(const QpProblem& p) {
  const int n = p.num_variables();
  const int m_eq = static_cast<int>(p.A_eq.rows()), m_in = static_cast<int>(p.C.rows());
  alglib::minqpstate state;
  alglib::minqpcreate(n, state);
  // Objective 1/2 x^T H x + g^T x.
  alglib::real_2d_array a;
  a.setlength(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) a[i][j] = p.H(i, j);
  alglib::minqpsetquadraticterm(state, a, false);
  alglib::real_1d_array b;
  b.setlength(n);
  for (int i = 0; i < n; ++i) b[i] = p.g[i];
  alglib::minqpsetlinearterm(state, b);
  // Bounds (ALGLIB's infinities for absent ones).
  alglib::real_1d_array lo, hi;
  lo.setlength(n);
  hi.setlength(n);
  for (int i = 0; i < n; ++i) {
    lo[i] = p.lb.size() == n && std::isfinite(p.lb[i]) ? p.lb[i] : alglib::fp_neginf;
    hi[i] = p.ub.size() == n && std::isfinite(p.ub[i]) ? p.ub[i] : alglib::fp_posinf;
  }
  alglib::minqpsetbc(state, lo, hi);
  // Linear constraints: rows [A_eq | b_eq] with type 0, [C | d] with type -1 (<=).
  if (m_eq + m_in > 0) {
    alglib::real_2d_array c;
    alglib::integer_1d_array ct;
    c.setlength(m_eq + m_in, n + 1);
    ct.setlength(m_eq + m_in);
    for (int i = 0; i < m_eq; ++i) {
      for (int j = 0; j < n; ++j) c[i][j] = p.A_eq(i, j);
      c[i][n] = p.b_eq[i];
      ct[i] = 0;
    }
    for (int i = 0; i < m_in; ++i) {
      for (int j = 0; j < n; ++j) c[m_eq + i][j] = p.C(i, j);
      c[m_eq + i][n] = p.d[i];
      ct[m_eq + i] = -1;
    }
    alglib::minqpsetlc(state, c, ct);
  }
  alglib::real_1d_array scale;
  scale.setlength(n);
  for (int i = 0; i < n; ++i) scale[i] = 1.0;
  alglib::minqpsetscale(state, scale);
  alglib::minqpsetalgobleic(state, 0.0, 0.0, 1e-14, 0);
  alglib::minqpoptimize(state);
  alglib::real_1d_array x;
  alglib::minqpreport report;
  alglib::minqpresults(state, x, report);
  AlglibSolution out;
  out.termination_type = static_cast<int>(report.terminationtype);
  out.x.resize(n);
  for (int i = 0; i < n; ++i) out.x[i] = x[i];
  out.objective = 0.5 * out.x.dot(p.H * out.x) + p.g.dot(out.x);
  return out;
}

}  // namespace twinpick::planner::qp::testing
