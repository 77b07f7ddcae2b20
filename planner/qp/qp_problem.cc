// QpProblem validation and status names.
#include <cmath>
#include <sstream>

#include "planner/qp/dense_qp.h"

namespace twinpick::planner::qp {
namespace {

// True when every entry of a[0..len) is finite: x * 0 is 0 for finite x and NaN otherwise.
bool AllFinite(const double* a, Eigen::Index len) {
  double acc[4] = {0.0, 0.0, 0.0, 0.0};
  Eigen::Index i = 0;
  for (; i + 4 <= len; i += 4) {
    for (int k = 0; k < 4; ++k) acc[k] += a[i + k] * 0.0;
  }
  for (; i < len; ++i) acc[0] += a[i] * 0.0;
  return (acc[0] + acc[1] + acc[2] + acc[3]) == 0.0;
}

// Writes `text` to *why (when given) and returns false.
bool Fail(std::string* why, const std::string& text) {
  if (why != nullptr) *why = text;
  return false;
}

// A constraint block (rows x n matrix with its right-hand side) has consistent shapes and is finite.
bool CheckRows(const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs, int n, const char* m_name,
               const char* rhs_name, std::string* why) {
  if (M.rows() != rhs.size()) {
    std::ostringstream os;
    os << m_name << " has " << M.rows() << " rows but " << rhs_name << " has " << rhs.size() << " entries";
    return Fail(why, os.str());
  }
  if (M.rows() > 0 && M.cols() != n) {
    std::ostringstream os;
    os << m_name << " has " << M.cols() << " columns, expected n = " << n;
    return Fail(why, os.str());
  }
  if (!AllFinite(M.data(), M.size())) return Fail(why, std::string(m_name) + " has a non-finite entry");
  if (!AllFinite(rhs.data(), rhs.size())) return Fail(why, std::string(rhs_name) + " has a non-finite entry");
  return true;
}

}  // namespace

bool QpProblem::IsValid(std::string* why) const {
  const int n = num_variables();
  if (n < 1) return Fail(why, "g is empty: the problem has no variables");
  // Hessian: shape, finite, symmetric.
  if (H.rows() != n || H.cols() != n) {
    std::ostringstream os;
    os << "H is " << H.rows() << " x " << H.cols() << ", expected " << n << " x " << n;
    return Fail(why, os.str());
  }
  if (!AllFinite(H.data(), H.size())) return Fail(why, "H has a non-finite entry");
  if (!AllFinite(g.data(), g.size())) return Fail(why, "g has a non-finite entry");
  // Declared blocks: positive sizes summing to n, and H zero outside them.
  if (!hessian_blocks.empty()) {
    int sum = 0;
    for (int b : hessian_blocks) {
      if (b <= 0) return Fail(why, "hessian_blocks has a non-positive block size");
      sum += b;
    }
    if (sum != n) {
      std::ostringstream os;
      os << "hessian_blocks sum to " << sum << ", expected n = " << n;
      return Fail(why, os.str());
    }
    int start = 0;
    for (int b : hessian_blocks) {
      for (int j = start; j < start + b; ++j) {
        for (int i = start + b; i < n; ++i) {
          if (H(i, j) != 0.0 || H(j, i) != 0.0) {
            std::ostringstream os;
            os << "H(" << i << "," << j << ") = " << H(i, j) << " lies outside the declared hessian_blocks";
            return Fail(why, os.str());
          }
        }
      }
      start += b;
    }
  }
  // Symmetry within each block (the whole matrix when no blocks are declared).
  const double h_max = H.diagonal().cwiseAbs().maxCoeff();
  auto symmetric_block = [&](int s0, int len) {
    for (int j = s0; j < s0 + len; ++j) {
      for (int i = j + 1; i < s0 + len; ++i) {
        if (std::abs(H(i, j) - H(j, i)) > 1e-9 * h_max) {
          std::ostringstream os;
          os << "H is not symmetric: H(" << i << "," << j << ") = " << H(i, j) << " but H(" << j << ","
             << i << ") = " << H(j, i);
          return Fail(why, os.str());
        }
      }
    }
    return true;
  };
  if (hessian_blocks.empty()) {
    if (!symmetric_block(0, n)) return false;
  } else {
    int block_start = 0;
    for (int b : hessian_blocks) {
      if (!symmetric_block(block_start, b)) return false;
      block_start += b;
    }
  }
  // Linear constraints.
  if (!CheckRows(A_eq, b_eq, n, "A_eq", "b_eq", why)) return false;
  if (!CheckRows(C, d, n, "C", "d", why)) return false;
  // Bounds: empty or n entries, lb < +inf, ub > -inf, no NaN, lb <= ub.
  if (lb.size() != 0 && lb.size() != n) {
    std::ostringstream os;
    os << "lb has " << lb.size() << " entries, expected 0 or n = " << n;
    return Fail(why, os.str());
  }
  if (ub.size() != 0 && ub.size() != n) {
    std::ostringstream os;
    os << "ub has " << ub.size() << " entries, expected 0 or n = " << n;
    return Fail(why, os.str());
  }
  for (int i = 0; i < lb.size(); ++i) {
    if (std::isnan(lb[i]) || lb[i] == kInf) {
      std::ostringstream os;
      os << "lb[" << i << "] = " << lb[i] << " (allowed: finite or -inf)";
      return Fail(why, os.str());
    }
  }
  for (int i = 0; i < ub.size(); ++i) {
    if (std::isnan(ub[i]) || ub[i] == -kInf) {
      std::ostringstream os;
      os << "ub[" << i << "] = " << ub[i] << " (allowed: finite or +inf)";
      return Fail(why, os.str());
    }
  }
  if (lb.size() == n && ub.size() == n) {
    for (int i = 0; i < n; ++i) {
      if (lb[i] > ub[i]) {
        std::ostringstream os;
        os << "lb[" << i << "] = " << lb[i] << " > ub[" << i << "] = " << ub[i];
        return Fail(why, os.str());
      }
    }
  }
  return true;
}

const char* ToString(QpStatus status) {
  switch (status) {
    case QpStatus::kOptimal: return "optimal";
    case QpStatus::kInfeasible: return "infeasible";
    case QpStatus::kIterationLimit: return "iteration_limit";
    case QpStatus::kInvalidProblem: return "invalid_problem";
  }
  return "unknown";
}

}  // namespace twinpick::planner::qp
