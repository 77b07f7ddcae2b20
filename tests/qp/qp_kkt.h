#pragma once
// KKT certificate of a QP result, computed independently of the solver from the problem data:
// primal feasibility, dual feasibility, complementarity and stationarity, each scaled.
#include <algorithm>
#include <cmath>

#include <Eigen/Core>

#include "planner/qp/dense_qp.h"

namespace twinpick::planner::qp::testing {

struct KktResiduals {
  double primal = 0.0;           // max violation / (|row| * (1 + |x|_inf))
  double dual = 0.0;             // max(-z) / (1 + |z|_inf) over inequality and bound multipliers
  double complementarity = 0.0;  // max |z_i * slack_i| / (|row| * (1 + |x|_inf) * (1 + |z|_inf))
  double stationarity = 0.0;     // |H x + g + A^T y + C^T z - z_lb + z_ub|_inf / (1 + largest term)
  double Max() const { return std::max({primal, dual, complementarity, stationarity}); }
};

inline KktResiduals ComputeKkt(const QpProblem& p, const QpResult& r) {
  KktResiduals k;
  const int n = p.num_variables();
  const Eigen::VectorXd& x = r.x;
  const double x_scale = 1.0 + x.cwiseAbs().maxCoeff();
  double z_max = 0.0;
  if (r.y_eq.size() > 0) z_max = std::max(z_max, r.y_eq.cwiseAbs().maxCoeff());
  if (r.z_in.size() > 0) z_max = std::max(z_max, r.z_in.cwiseAbs().maxCoeff());
  z_max = std::max({z_max, r.z_lb.cwiseAbs().maxCoeff(), r.z_ub.cwiseAbs().maxCoeff()});
  const double z_scale = 1.0 + z_max;
  // Equalities.
  for (int i = 0; i < p.A_eq.rows(); ++i) {
    const double row = std::max(p.A_eq.row(i).norm(), 1e-300);
    k.primal = std::max(k.primal, std::abs(p.A_eq.row(i).dot(x) - p.b_eq[i]) / (row * x_scale));
  }
  // Inequalities C x <= d.
  for (int i = 0; i < p.C.rows(); ++i) {
    const double row = std::max(p.C.row(i).norm(), 1e-300);
    const double slack = p.d[i] - p.C.row(i).dot(x);
    k.primal = std::max(k.primal, std::max(0.0, -slack) / (row * x_scale));
    k.dual = std::max(k.dual, std::max(0.0, -r.z_in[i]) / z_scale);
    k.complementarity = std::max(k.complementarity, std::abs(r.z_in[i] * slack) / (row * x_scale * z_scale));
  }
  // Bounds.
  for (int i = 0; i < n; ++i) {
    const double slack_lb = p.lb.size() == n ? x[i] - p.lb[i] : kInf;
    const double slack_ub = p.ub.size() == n ? p.ub[i] - x[i] : kInf;
    k.primal = std::max({k.primal, std::max(0.0, -slack_lb) / x_scale, std::max(0.0, -slack_ub) / x_scale});
    k.dual = std::max({k.dual, std::max(0.0, -r.z_lb[i]) / z_scale, std::max(0.0, -r.z_ub[i]) / z_scale});
    // A multiplier on an absent (infinite) bound must be zero.
    const double c_lb = std::isinf(slack_lb) ? (r.z_lb[i] != 0.0 ? 1.0 : 0.0) : std::abs(r.z_lb[i] * slack_lb) / (x_scale * z_scale);
    const double c_ub = std::isinf(slack_ub) ? (r.z_ub[i] != 0.0 ? 1.0 : 0.0) : std::abs(r.z_ub[i] * slack_ub) / (x_scale * z_scale);
    k.complementarity = std::max({k.complementarity, c_lb, c_ub});
  }
  // Stationarity.
  const Eigen::VectorXd Hx = p.H * x;
  Eigen::VectorXd res = Hx + p.g - r.z_lb + r.z_ub;
  double term = std::max({Hx.cwiseAbs().maxCoeff(), p.g.cwiseAbs().maxCoeff(), r.z_lb.cwiseAbs().maxCoeff(),
                          r.z_ub.cwiseAbs().maxCoeff()});
  if (p.A_eq.rows() > 0) {
    const Eigen::VectorXd t = p.A_eq.transpose() * r.y_eq;
    res += t;
    term = std::max(term, t.cwiseAbs().maxCoeff());
  }
  if (p.C.rows() > 0) {
    const Eigen::VectorXd t = p.C.transpose() * r.z_in;
    res += t;
    term = std::max(term, t.cwiseAbs().maxCoeff());
  }
  k.stationarity = res.cwiseAbs().maxCoeff() / (1.0 + term);
  return k;
}

}  // namespace twinpick::planner::qp::testing
