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
// With check_entries false only the shapes and the right-hand side are checked.
bool CheckRows(const Eigen::MatrixXd& M, const Eigen::VectorXd& rhs, int n, const char* m_name,
               const char* rhs_name, bool check_entries, std::string* why) {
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
  if (check_entries && !AllFinite(M.data(), M.size())) return Fail(why, std::string(m_name) + " has a non-finite entry");
  if (!AllFinite(rhs.data(), rhs.size())) return Fail(why, std::string(rhs_name) + " has a non-finite entry");
  return true;
}

// The first i in [from, to) with col[i] != 0, or -1.
int FirstNonzero(const double* col, int from, int to) {
  for (int i = from; i < to; ++i)
    if (col[i] != 0.0) return i;
  return -1;
}

// H's entries: finite, zero outside the declared blocks, symmetric within each block (the whole
// matrix when no blocks are declared). The shapes and blocks are checked before.
bool HessianEntriesValid(const QpProblem& q, std::string* why) {
  const int n = q.num_variables();
  if (!AllFinite(q.H.data(), q.H.size())) return Fail(why, "H has a non-finite entry");
  // The declared blocks, or one block of n.
  const int whole = n;
  const int* blocks = q.hessian_blocks.empty() ? &whole : q.hessian_blocks.data();
  const int num_blocks = q.hessian_blocks.empty() ? 1 : static_cast<int>(q.hessian_blocks.size());
  // Zero outside the blocks: each column's entries above and below its block (contiguous).
  int start = 0;
  for (int k = 0; k < num_blocks; ++k) {
    const int b = blocks[k];
    for (int j = start; j < start + b; ++j) {
      const double* col = q.H.col(j).data();
      int i = FirstNonzero(col, 0, start);
      if (i < 0) i = FirstNonzero(col, start + b, n);
      if (i >= 0) {
        std::ostringstream os;
        os << "H(" << i << "," << j << ") = " << q.H(i, j) << " lies outside the declared hessian_blocks";
        return Fail(why, os.str());
      }
    }
    start += b;
  }
  const double h_max = q.H.diagonal().cwiseAbs().maxCoeff();
  start = 0;
  for (int k = 0; k < num_blocks; ++k) {
    const int b = blocks[k];
    for (int j = start; j < start + b; ++j) {
      for (int i = j + 1; i < start + b; ++i) {
        if (std::abs(q.H(i, j) - q.H(j, i)) > 1e-9 * h_max) {
          std::ostringstream os;
          os << "H is not symmetric: H(" << i << "," << j << ") = " << q.H(i, j) << " but H(" << j << "," << i
             << ") = " << q.H(j, i);
          return Fail(why, os.str());
        }
      }
    }
    start += b;
  }
  return true;
}

// IsValid; with check_fixed false the entries of H and A_eq are not read (their shapes are).
bool CheckProblem(const QpProblem& q, bool check_fixed, std::string* why) {
  const int n = q.num_variables();
  if (n < 1) return Fail(why, "g is empty: the problem has no variables");
  // Hessian: shape, declared blocks (positive sizes summing to n), entries.
  if (q.H.rows() != n || q.H.cols() != n) {
    std::ostringstream os;
    os << "H is " << q.H.rows() << " x " << q.H.cols() << ", expected " << n << " x " << n;
    return Fail(why, os.str());
  }
  if (!AllFinite(q.g.data(), q.g.size())) return Fail(why, "g has a non-finite entry");
  if (!q.hessian_blocks.empty()) {
    int sum = 0;
    for (int b : q.hessian_blocks) {
      if (b <= 0) return Fail(why, "hessian_blocks has a non-positive block size");
      sum += b;
    }
    if (sum != n) {
      std::ostringstream os;
      os << "hessian_blocks sum to " << sum << ", expected n = " << n;
      return Fail(why, os.str());
    }
  }
  if (check_fixed && !HessianEntriesValid(q, why)) return false;
  // Linear constraints.
  if (!CheckRows(q.A_eq, q.b_eq, n, "A_eq", "b_eq", check_fixed, why)) return false;
  if (!CheckRows(q.C, q.d, n, "C", "d", true, why)) return false;
  // Bounds: empty or n entries, lb < +inf, ub > -inf, no NaN, lb <= ub.
  if (q.lb.size() != 0 && q.lb.size() != n) {
    std::ostringstream os;
    os << "lb has " << q.lb.size() << " entries, expected 0 or n = " << n;
    return Fail(why, os.str());
  }
  if (q.ub.size() != 0 && q.ub.size() != n) {
    std::ostringstream os;
    os << "ub has " << q.ub.size() << " entries, expected 0 or n = " << n;
    return Fail(why, os.str());
  }
  for (int i = 0; i < q.lb.size(); ++i) {
    if (std::isnan(q.lb[i]) || q.lb[i] == kInf) {
      std::ostringstream os;
      os << "lb[" << i << "] = " << q.lb[i] << " (allowed: finite or -inf)";
      return Fail(why, os.str());
    }
  }
  for (int i = 0; i < q.ub.size(); ++i) {
    if (std::isnan(q.ub[i]) || q.ub[i] == -kInf) {
      std::ostringstream os;
      os << "ub[" << i << "] = " << q.ub[i] << " (allowed: finite or +inf)";
      return Fail(why, os.str());
    }
  }
  if (q.lb.size() == n && q.ub.size() == n) {
    for (int i = 0; i < n; ++i) {
      if (q.lb[i] > q.ub[i]) {
        std::ostringstream os;
        os << "lb[" << i << "] = " << q.lb[i] << " > ub[" << i << "] = " << q.ub[i];
        return Fail(why, os.str());
      }
    }
  }
  return true;
}

}  // namespace

bool QpProblem::IsValid(std::string* why) const { return CheckProblem(*this, true, why); }

bool QpProblem::IsValidBesideFixedParts(std::string* why) const { return CheckProblem(*this, false, why); }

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
