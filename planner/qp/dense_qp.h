#pragma once
// A dense convex QP solver (Goldfarb-Idnani dual active-set), written for differential-IK
// problems: tens of variables, a few equality rows, bounds and collision inequalities, and a
// Hessian that is block-diagonal with one block per stacked robot configuration.
//
//   minimise   1/2 x^T H x + g^T x
//   subject to A_eq x  = b_eq
//              C    x <= d
//              lb <= x <= ub          (entries may be -inf / +inf)
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace twinpick::planner::qp {

struct QpProblem {
  Eigen::MatrixXd H;       // n x n, symmetric positive definite
  Eigen::VectorXd g;       // n
  Eigen::MatrixXd A_eq;    // m_eq x n (m_eq may be 0)
  Eigen::VectorXd b_eq;    // m_eq
  Eigen::MatrixXd C;       // m_in x n (m_in may be 0)
  Eigen::VectorXd d;       // m_in
  Eigen::VectorXd lb;      // n, or empty for no lower bounds
  Eigen::VectorXd ub;      // n, or empty for no upper bounds
  // Optional: H is block-diagonal with these consecutive block sizes (sum = n); the solver
  // then factorises block by block. Empty = treat H as dense.
  std::vector<int> hessian_blocks;
  int num_variables() const { return static_cast<int>(g.size()); }
  // Shapes consistent, finite, lb <= ub, blocks summing to n; message says what is wrong.
  bool IsValid(std::string* why) const;
  // IsValid without reading the entries of H and A_eq (their shapes are checked): what
  // DenseQpSolver::Resolve checks, its caller promising them the previous (checked) solve's.
  bool IsValidBesideFixedParts(std::string* why) const;
};

enum class QpStatus {
  kOptimal,         // KKT conditions hold to the tolerance
  kInfeasible,      // no point satisfies the constraints
  kIterationLimit,  // max_iterations reached
  kInvalidProblem,  // IsValid failed or H is not positive definite
};
const char* ToString(QpStatus status);

struct QpOptions {
  int max_iterations = 1000;
  double feasibility_tolerance = 1e-10;  // constraint violation accepted as satisfied
};

// Constraint numbering of the active set: [0, m_eq) equalities, [m_eq, m_eq + m_in)
// inequalities C x <= d, then m_eq + m_in + i for lb_i, m_eq + m_in + n + i for ub_i.
struct QpResult {
  QpStatus status = QpStatus::kInvalidProblem;
  std::string message;
  Eigen::VectorXd x;          // n
  Eigen::VectorXd y_eq;       // m_eq multipliers of the equalities (sign free)
  Eigen::VectorXd z_in;       // m_in multipliers of C x <= d (>= 0)
  Eigen::VectorXd z_lb;       // n multipliers of lb <= x (>= 0)
  Eigen::VectorXd z_ub;       // n multipliers of x <= ub (>= 0)
  std::vector<int> active_set;
  int iterations = 0;
  double objective = 0.0;
};
// Sign convention of the multipliers (stationarity):
//   H x + g + A_eq^T y_eq + C^T z_in - z_lb + z_ub = 0

// Reusable solver: keeps its workspace between calls (no allocation once sizes repeat).
class DenseQpSolver {
 public:
  QpResult Solve(const QpProblem& problem, const QpOptions& options = {});
  // Solve for a problem whose H, hessian_blocks and A_eq are exactly the previous call's (the
  // caller's promise; g, b_eq, C, d, lb and ub may change, C may gain or lose rows): starts from the
  // equalities' factorisation left in the workspace instead of computing it again (with tens of
  // equality rows, most of a solve). The same optimum as Solve up to rounding. Falls back to Solve
  // when there is nothing to start from (first call, other sizes, no equalities, an earlier
  // failure while adding them).
  QpResult Resolve(const QpProblem& problem, const QpOptions& options = {});

 private:
  struct Workspace;
  std::shared_ptr<Workspace> workspace_;
};

inline constexpr double kInf = std::numeric_limits<double>::infinity();

namespace detail {
// Tests only: whether the Givens rotation chains may use the CPU's 4-double AVX registers (the
// default, where the CPU has AVX2) or only the 2-double SSE2 code; both give the same bits.
void SetAvxRotations(bool allowed);
}  // namespace detail

}  // namespace twinpick::planner::qp
