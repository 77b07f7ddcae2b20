// Goldfarb-Idnani dual active-set method (Math. Programming 27, 1983) for the QpProblem.
//
// Internally every constraint is written n_k^T x >= b_k:
//   equality k:        n =  A_eq.row(k),  b =  b_eq(k)        (kept active once added)
//   C x <= d, row i:   n = -C.row(i),     b = -d(i)
//   lb_i <= x_i:       n =  e_i,          b =  lb_i
//   x_i <= ub_i:       n = -e_i,          b = -ub_i
// With multipliers u >= 0 of these rows, H x + g = sum_k u_k n_k, which gives the header's
// convention y_eq = -u_eq, z_in = u_in, z_lb = u_lb, z_ub = u_ub.
//
// The factorisation is the paper's: H = L L^T, J = L^-T Q with J^T N_A = [R; 0] for the
// working-set normals N_A (R upper triangular, q x q). J starts as L^-T (block by block),
// adding a constraint compresses d = J^T n_p with Givens rotations of J's columns, dropping
// one restores R's triangle with Givens rotations of R's rows and J's columns.
#include <algorithm>
#include <atomic>
#include <cmath>
#include <cstring>

#if defined(__x86_64__)
#include <immintrin.h>
#endif

#include "planner/qp/dense_qp.h"

namespace twinpick::planner::qp {
namespace {

// |d2| / |d| below this: the new normal lies in the span of the working set (z = 0).
constexpr double kDependenceTol = 1e-10;
// r_j above this times max|r|: the multiplier j decreases along the dual step.
constexpr double kRatioTol = 1e-14;
// A Cholesky pivot below this times max|H_ii| means H is not (numerically) positive definite.
constexpr double kPivotTol = 1e-14;
// Final polish / re-check rounds before giving up on numerical drift.
constexpr int kMaxPolishRounds = 3;

}  // namespace

namespace detail {

// Reusable storage of one solve; sizes change only when the problem's sizes change.
struct GiWorkspace {
  int n = 0, m_eq = 0, m_in = 0;
  Eigen::MatrixXd L;      // n x n, lower Cholesky factor (block-diagonal part only)
  Eigen::MatrixXd J;      // n x n, J = L^-T Q
  Eigen::MatrixXd R;      // n x n, upper triangle q x q used
  Eigen::MatrixXd Ct;     // n x m_in, C transposed (contiguous rows of C)
  Eigen::VectorXd x;      // n, primal iterate
  Eigen::VectorXd d;      // n, J^T n_p
  Eigen::VectorXd r;      // n, dual step direction R^-1 d1
  Eigen::VectorXd u;      // n, multipliers of the working set (position order)
  Eigen::VectorXd row;    // n, scratch copy of one equality row
  Eigen::VectorXd w;      // n, J^T g (polish)
  Eigen::VectorXd y;      // n, J^-1 x (polish)
  Eigen::VectorXd norm_eq, norm_in;  // row norms of A_eq and C
  Eigen::VectorXd v_in;              // m_in, cached normalised slacks (d_i - c_i^T x) / |c_i|
  int dirty_lo = 0, dirty_hi = 0;    // entries [lo, hi) of x changed since v_in was refreshed
  Eigen::VectorXd rot_c, rot_s;      // n, cosines and sines of one rotation chain
  std::vector<int> block_start;      // blocks + 1 offsets
  std::vector<int> j_lo, j_hi;       // n, rows [lo, hi) of column j of J that may be nonzero
  std::vector<int> eq_lo, eq_hi;     // m_eq, nonzero columns [lo, hi) of A_eq's rows
  std::vector<int> in_lo, in_hi;     // m_in, nonzero columns [lo, hi) of C's rows
  std::vector<int> nz;               // n, columns of J2 where d is nonzero (Compress)
  std::vector<int> active;           // n, constraint ids of the working set (position order)
  std::vector<char> in_working;      // m_eq + m_in + 2n, 1 when the constraint is in the working set
  int q = 0;                         // working-set size
  int num_eq_active = 0;             // equalities in the working set (they come first)
  // The equalities' factorisation of the last solve is intact (J's first num_eq_active columns,
  // R's leading triangle; later steps only rotate the columns after them), so a solve of the
  // same H and A_eq can start from it. dependent_eq: the equalities skipped as redundant.
  bool equalities_ready = false;
  std::vector<int> dependent_eq;

  void Resize(int n_new, int m_eq_new, int m_in_new) {
    n = n_new;
    m_eq = m_eq_new;
    m_in = m_in_new;
    L.resize(n, n);
    J.resize(n, n);
    R.resize(n, n);
    Ct.resize(n, m_in);
    x.resize(n);
    d.resize(n);
    r.resize(n);
    u.resize(n);
    row.resize(n);
    w.resize(n);
    y.resize(n);
    rot_c.resize(n);
    rot_s.resize(n);
    norm_eq.resize(m_eq);
    norm_in.resize(m_in);
    v_in.resize(m_in);
    j_lo.resize(n);
    j_hi.resize(n);
    eq_lo.resize(m_eq);
    eq_hi.resize(m_eq);
    in_lo.resize(m_in);
    in_hi.resize(m_in);
    active.resize(n);
    nz.resize(n);
    in_working.resize(m_eq + m_in + 2 * n);
    equalities_ready = false;
  }
  // Only the inequality rows' storage (the factorisation is kept).
  void ResizeInequalities(int m_in_new) {
    m_in = m_in_new;
    Ct.resize(n, m_in);
    norm_in.resize(m_in);
    v_in.resize(m_in);
    in_lo.resize(m_in);
    in_hi.resize(m_in);
    in_working.resize(m_eq + m_in + 2 * n);
  }
};

}  // namespace detail

// The solver's workspace is the detail struct (kept out of the header).
struct DenseQpSolver::Workspace {
  detail::GiWorkspace data;
};

namespace {

using Workspace = detail::GiWorkspace;

// The first and one-past-last nonzero index of a strided row (lo = hi = 0 for a zero row).
template <typename Row>
void NonzeroRange(const Row& v, int* lo, int* hi) {
  const int len = static_cast<int>(v.size());
  int a = 0;
  while (a < len && v[a] == 0.0) ++a;
  int b = len;
  while (b > a && v[b - 1] == 0.0) --b;
  if (a == b) a = b = 0;
  *lo = a;
  *hi = b;
}

// Two doubles as one value (GCC/Clang vector extension: one SSE2 register).
typedef double V2 __attribute__((vector_size(16)));

inline V2 Load2(const double* p) {
  V2 v;
  std::memcpy(&v, p, sizeof(v));
  return v;
}
inline void Store2(double* p, V2 v) { std::memcpy(p, &v, sizeof(v)); }

// a[0..len) . b[0..len), two lanes at a time.
inline double Dot(const double* a, const double* b, int len) {
  V2 acc0 = {0.0, 0.0}, acc1 = {0.0, 0.0};
  int i = 0;
  for (; i + 4 <= len; i += 4) {
    acc0 += Load2(a + i) * Load2(b + i);
    acc1 += Load2(a + i + 2) * Load2(b + i + 2);
  }
  for (; i + 2 <= len; i += 2) acc0 += Load2(a + i) * Load2(b + i);
  acc0 += acc1;
  double v = acc0[0] + acc0[1];
  if (i < len) v += a[i] * b[i];
  return v;
}

#if defined(__x86_64__)
// The ascending and the sparse rotation chain below (the sparse one also for contiguous columns:
// the same operations as the descending chain) for rows [lo, lo + 8 k), eight rows at a time in two
// 4-double AVX registers: the same multiplies, adds and subtracts per element as the two-lane code
// (no fused multiply-add), so the same bits, twice the rows per dependent step. Return the first
// row left to the two-lane code.
__attribute__((target("avx2"))) int AscendingChainAvx(double* M, int ld, int lo, int hi, int first, int last,
                                                       const double* c, const double* s) {
  int i = lo;
  for (; i + 8 <= hi; i += 8) {
    const double* bottom = M + static_cast<std::ptrdiff_t>(first) * ld + i;
    __m256d a0 = _mm256_loadu_pd(bottom), a1 = _mm256_loadu_pd(bottom + 4);
    for (int j = first; j < last; ++j) {
      double* ca = M + static_cast<std::ptrdiff_t>(j) * ld + i;
      const __m256d b0 = _mm256_loadu_pd(ca + ld), b1 = _mm256_loadu_pd(ca + ld + 4);
      const __m256d cj = _mm256_set1_pd(c[j]), sj = _mm256_set1_pd(s[j]);
      _mm256_storeu_pd(ca, _mm256_add_pd(_mm256_mul_pd(cj, a0), _mm256_mul_pd(sj, b0)));
      _mm256_storeu_pd(ca + 4, _mm256_add_pd(_mm256_mul_pd(cj, a1), _mm256_mul_pd(sj, b1)));
      a0 = _mm256_sub_pd(_mm256_mul_pd(cj, b0), _mm256_mul_pd(sj, a0));
      a1 = _mm256_sub_pd(_mm256_mul_pd(cj, b1), _mm256_mul_pd(sj, a1));
    }
    double* out = M + static_cast<std::ptrdiff_t>(last) * ld + i;
    _mm256_storeu_pd(out, a0);
    _mm256_storeu_pd(out + 4, a1);
  }
  return i;
}

__attribute__((target("avx2"))) int SparseChainAvx(double* M, int ld, int lo, int hi, const int* idx, int m,
                                                    const double* c, const double* s) {
  int i = lo;
  for (; i + 8 <= hi; i += 8) {
    const double* top = M + static_cast<std::ptrdiff_t>(idx[m - 1]) * ld + i;
    __m256d b0 = _mm256_loadu_pd(top), b1 = _mm256_loadu_pd(top + 4);
    for (int t = m - 1; t > 0; --t) {
      double* ca = M + static_cast<std::ptrdiff_t>(idx[t - 1]) * ld + i;
      double* cb = M + static_cast<std::ptrdiff_t>(idx[t]) * ld + i;
      const __m256d ct = _mm256_set1_pd(c[t]), st = _mm256_set1_pd(s[t]);
      const __m256d a0 = _mm256_loadu_pd(ca), a1 = _mm256_loadu_pd(ca + 4);
      _mm256_storeu_pd(cb, _mm256_sub_pd(_mm256_mul_pd(ct, b0), _mm256_mul_pd(st, a0)));
      _mm256_storeu_pd(cb + 4, _mm256_sub_pd(_mm256_mul_pd(ct, b1), _mm256_mul_pd(st, a1)));
      b0 = _mm256_add_pd(_mm256_mul_pd(ct, a0), _mm256_mul_pd(st, b0));
      b1 = _mm256_add_pd(_mm256_mul_pd(ct, a1), _mm256_mul_pd(st, b1));
    }
    double* out = M + static_cast<std::ptrdiff_t>(idx[0]) * ld + i;
    _mm256_storeu_pd(out, b0);
    _mm256_storeu_pd(out + 4, b1);
  }
  return i;
}

std::atomic<bool> g_avx_rotations_allowed{true};

// Whether this CPU runs the AVX kernels (asked once), unless a test turned them off.
bool HasAvx2() {
  static const bool has = __builtin_cpu_supports("avx2");
  return has && g_avx_rotations_allowed.load(std::memory_order_relaxed);
}
#endif

// Applies the chain of rotations j = last..first+1 (descending) to columns of the
// column-major matrix M (leading dimension ld) over rows [lo, hi): rotation j mixes columns
// j-1 and j as (c a + s b, c b - s a). Rows are processed four at a time with the carried
// column kept in registers, so each element is loaded and stored once for the whole chain.
void ApplyDescendingChain(double* M, int ld, int lo, int hi, int first, int last, const double* c,
                          const double* s) {
  int i = lo;
  for (; i + 4 <= hi; i += 4) {
    const double* top = M + static_cast<std::ptrdiff_t>(last) * ld + i;
    V2 b0 = Load2(top), b1 = Load2(top + 2);
    for (int j = last; j > first; --j) {
      double* ca = M + static_cast<std::ptrdiff_t>(j - 1) * ld + i;
      const double cj = c[j], sj = s[j];
      const V2 a0 = Load2(ca), a1 = Load2(ca + 2);
      Store2(ca + ld, cj * b0 - sj * a0);
      Store2(ca + ld + 2, cj * b1 - sj * a1);
      b0 = cj * a0 + sj * b0;
      b1 = cj * a1 + sj * b1;
    }
    double* out = M + static_cast<std::ptrdiff_t>(first) * ld + i;
    Store2(out, b0);
    Store2(out + 2, b1);
  }
  for (; i < hi; ++i) {
    double b = M[static_cast<std::ptrdiff_t>(last) * ld + i];
    for (int j = last; j > first; --j) {
      const double a = M[static_cast<std::ptrdiff_t>(j - 1) * ld + i];
      M[static_cast<std::ptrdiff_t>(j) * ld + i] = c[j] * b - s[j] * a;
      b = c[j] * a + s[j] * b;
    }
    M[static_cast<std::ptrdiff_t>(first) * ld + i] = b;
  }
}

// Applies the chain of rotations j = first..last-1 (ascending) to columns of M over rows
// [lo, hi): rotation j mixes columns j and j+1 as (c a + s b, c b - s a).
void ApplyAscendingChain(double* M, int ld, int lo, int hi, int first, int last, const double* c,
                         const double* s) {
  int i = lo;
#if defined(__x86_64__)
  if (HasAvx2()) i = AscendingChainAvx(M, ld, lo, hi, first, last, c, s);
#endif
  for (; i + 4 <= hi; i += 4) {
    const double* bottom = M + static_cast<std::ptrdiff_t>(first) * ld + i;
    V2 a0 = Load2(bottom), a1 = Load2(bottom + 2);
    for (int j = first; j < last; ++j) {
      double* ca = M + static_cast<std::ptrdiff_t>(j) * ld + i;
      const V2 b0 = Load2(ca + ld), b1 = Load2(ca + ld + 2);
      const double cj = c[j], sj = s[j];
      Store2(ca, cj * a0 + sj * b0);
      Store2(ca + 2, cj * a1 + sj * b1);
      a0 = cj * b0 - sj * a0;
      a1 = cj * b1 - sj * a1;
    }
    double* out = M + static_cast<std::ptrdiff_t>(last) * ld + i;
    Store2(out, a0);
    Store2(out + 2, a1);
  }
  for (; i < hi; ++i) {
    double a = M[static_cast<std::ptrdiff_t>(first) * ld + i];
    for (int j = first; j < last; ++j) {
      const double b = M[static_cast<std::ptrdiff_t>(j + 1) * ld + i];
      M[static_cast<std::ptrdiff_t>(j) * ld + i] = c[j] * a + s[j] * b;
      a = c[j] * b - s[j] * a;
    }
    M[static_cast<std::ptrdiff_t>(last) * ld + i] = a;
  }
}

// Applies the chain of rotations t = m-1..1 (descending) to the columns idx[0..m) of M over
// rows [lo, hi): rotation t mixes columns idx[t-1] (a) and idx[t] (b) as (c a + s b, c b - s a)
// with c[t], s[t]. Rows go four at a time with the carried column kept in registers, so
// each element is loaded and stored once for the whole chain.
void ApplySparseChain(double* M, int ld, int lo, int hi, const int* idx, int m, const double* c,
                      const double* s) {
  int i = lo;
  for (; i + 4 <= hi; i += 4) {
    const double* top = M + static_cast<std::ptrdiff_t>(idx[m - 1]) * ld + i;
    V2 b0 = Load2(top), b1 = Load2(top + 2);
    for (int t = m - 1; t > 0; --t) {
      double* ca = M + static_cast<std::ptrdiff_t>(idx[t - 1]) * ld + i;
      double* cb = M + static_cast<std::ptrdiff_t>(idx[t]) * ld + i;
      const double ct = c[t], st = s[t];
      const V2 a0 = Load2(ca), a1 = Load2(ca + 2);
      Store2(cb, ct * b0 - st * a0);
      Store2(cb + 2, ct * b1 - st * a1);
      b0 = ct * a0 + st * b0;
      b1 = ct * a1 + st * b1;
    }
    double* out = M + static_cast<std::ptrdiff_t>(idx[0]) * ld + i;
    Store2(out, b0);
    Store2(out + 2, b1);
  }
  for (; i < hi; ++i) {
    double b = M[static_cast<std::ptrdiff_t>(idx[m - 1]) * ld + i];
    for (int t = m - 1; t > 0; --t) {
      const double a = M[static_cast<std::ptrdiff_t>(idx[t - 1]) * ld + i];
      M[static_cast<std::ptrdiff_t>(idx[t]) * ld + i] = c[t] * b - s[t] * a;
      b = c[t] * a + s[t] * b;
    }
    M[static_cast<std::ptrdiff_t>(idx[0]) * ld + i] = b;
  }
}

// One solve: the Goldfarb-Idnani iteration over a prepared workspace.
class GoldfarbIdnani {
 public:
  GoldfarbIdnani(const QpProblem& p, const QpOptions& o, Workspace& ws)
      : p_(p), o_(o), ws_(ws), n_(p.num_variables()), m_eq_(static_cast<int>(p.b_eq.size())),
        m_in_(static_cast<int>(p.d.size())) {}

  QpResult Run();
  // Run for the previous solve's H and A_eq: starts from their factorisation in the workspace.
  QpResult Rerun();

 private:
  // Adds the inequalities and bounds (the dual active-set iteration) to the working set.
  QpResult InequalityPhase();
  // The inequality rows' supports, norms and cached slacks; clears the working-set marks.
  void PrepareInequalityRows();
  // Setup: block Cholesky, J = L^-T, x = -H^-1 g, constraint row data. False: H not PD.
  bool Factorise();
  void PrepareRows();
  // n_k^T x - b_k of constraint k (>= 0 when satisfied).
  double Slack(int k) const;
  // Row norm of constraint k's normal.
  double Norm(int k) const;
  // d = J^T n_k.
  void Direction(int k);
  // Zeroes d[q+1..n) by rotating J's columns; d[q] then carries |d2| (sign kept).
  void Compress();
  // r[from..q) = (R^-1 d)[from..q).
  void DualDirection(int from);
  // Adds constraint k with d already compressed; u_new is its multiplier.
  void Add(int k, double u_new);
  // Drops the working-set entry at position pos (an inequality).
  void Drop(int pos);
  // The most violated inactive inequality or bound; -1 when none exceeds the tolerance.
  // Refreshes the cached slacks of the rows that touch the changed entries of x.
  int MostViolated();
  // Marks x[lo, hi) as changed.
  void Touch(int lo, int hi) {
    ws_.dirty_lo = std::min(ws_.dirty_lo, lo);
    ws_.dirty_hi = std::max(ws_.dirty_hi, hi);
  }
  double ViolationTolerance(int k) const;
  // Recomputes x and u exactly from the working set's factorisation.
  void Polish();
  QpResult Finish(QpStatus status, const char* message);

  const QpProblem& p_;
  const QpOptions& o_;
  Workspace& ws_;
  const int n_, m_eq_, m_in_;
  int iterations_ = 0;
};

bool GoldfarbIdnani::Factorise() {
  Workspace& w = ws_;
  const Eigen::MatrixXd& H = p_.H;
  // Block layout: the declared blocks, or one dense block.
  w.block_start.clear();
  w.block_start.push_back(0);
  if (p_.hessian_blocks.empty()) {
    w.block_start.push_back(n_);
  } else {
    for (int b : p_.hessian_blocks) w.block_start.push_back(w.block_start.back() + b);
  }
  const double h_diag_max = H.diagonal().cwiseAbs().maxCoeff();
  const double pivot_min = kPivotTol * std::max(h_diag_max, 1e-300);
  w.J.setZero();
  for (std::size_t blk = 0; blk + 1 < w.block_start.size(); ++blk) {
    const int s0 = w.block_start[blk], s1 = w.block_start[blk + 1];
    // Cholesky of the block, column by column (lower triangle of H read).
    for (int j = s0; j < s1; ++j) {
      double djj = H(j, j);
      for (int k = s0; k < j; ++k) djj -= w.L(j, k) * w.L(j, k);
      if (!(djj > pivot_min)) return false;
      const double ljj = std::sqrt(djj);
      w.L(j, j) = ljj;
      for (int i = j + 1; i < s1; ++i) {
        double v = H(i, j);
        for (int k = s0; k < j; ++k) v -= w.L(i, k) * w.L(j, k);
        w.L(i, j) = v / ljj;
      }
    }
    // J block = L_b^-T (upper triangular): column j solves L^T x = e_j.
    for (int j = s0; j < s1; ++j) {
      w.J(j, j) = 1.0 / w.L(j, j);
      for (int i = j - 1; i >= s0; --i) {
        double v = 0.0;
        for (int k = i + 1; k <= j; ++k) v += w.L(k, i) * w.J(k, j);
        w.J(i, j) = -v / w.L(i, i);
      }
      w.j_lo[j] = s0;
      w.j_hi[j] = j + 1;
    }
    // Unconstrained minimum on the block: x = -J J^T g.
    for (int j = s0; j < s1; ++j) {
      w.d[j] = w.J.col(j).segment(s0, j + 1 - s0).dot(p_.g.segment(s0, j + 1 - s0));
    }
    for (int i = s0; i < s1; ++i) {
      w.x[i] = -w.J.row(i).segment(i, s1 - i).dot(w.d.segment(i, s1 - i));
    }
  }
  return true;
}

void GoldfarbIdnani::PrepareRows() {
  Workspace& w = ws_;
  for (int k = 0; k < m_eq_; ++k) {
    NonzeroRange(p_.A_eq.row(k), &w.eq_lo[k], &w.eq_hi[k]);
    w.norm_eq[k] = p_.A_eq.row(k).norm();
  }
  PrepareInequalityRows();
  w.q = 0;
  w.num_eq_active = 0;
}

void GoldfarbIdnani::PrepareInequalityRows() {
  Workspace& w = ws_;
  if (m_in_ > 0) w.Ct = p_.C.transpose();
  for (int i = 0; i < m_in_; ++i) {
    NonzeroRange(w.Ct.col(i), &w.in_lo[i], &w.in_hi[i]);
    w.norm_in[i] = w.Ct.col(i).norm();
  }
  std::fill(w.in_working.begin(), w.in_working.end(), 0);
  w.dirty_lo = 0;
  w.dirty_hi = n_;
}

double GoldfarbIdnani::Slack(int k) const {
  const Workspace& w = ws_;
  if (k < m_eq_) {
    const int lo = w.eq_lo[k], len = w.eq_hi[k] - lo;
    return p_.A_eq.row(k).segment(lo, len).dot(w.x.segment(lo, len)) - p_.b_eq[k];
  }
  k -= m_eq_;
  if (k < m_in_) {
    const int lo = w.in_lo[k];
    return p_.d[k] - Dot(w.Ct.col(k).data() + lo, w.x.data() + lo, w.in_hi[k] - lo);
  }
  k -= m_in_;
  if (k < n_) return w.x[k] - p_.lb[k];
  k -= n_;
  return p_.ub[k] - w.x[k];
}

double GoldfarbIdnani::Norm(int k) const {
  if (k < m_eq_) return ws_.norm_eq[k];
  if (k < m_eq_ + m_in_) return ws_.norm_in[k - m_eq_];
  return 1.0;
}

double GoldfarbIdnani::ViolationTolerance(int k) const {
  const double x_scale = std::max(1.0, ws_.x.cwiseAbs().maxCoeff());
  return o_.feasibility_tolerance * std::max(Norm(k), 1e-300) * x_scale;
}

void GoldfarbIdnani::Direction(int k) {
  Workspace& w = ws_;
  const double* nrow = nullptr;
  int lo = 0, hi = 0;
  double sign = 1.0;
  if (k < m_eq_) {
    // Contiguous copy of the equality row's support.
    lo = w.eq_lo[k];
    hi = w.eq_hi[k];
    for (int i = lo; i < hi; ++i) w.row[i] = p_.A_eq(k, i);
    nrow = w.row.data();
  } else if (k < m_eq_ + m_in_) {
    const int i = k - m_eq_;
    lo = w.in_lo[i];
    hi = w.in_hi[i];
    nrow = w.Ct.col(i).data();
    sign = -1.0;
  } else {
    // Bounds: d = +-J.row(i).
    const int kb = k - m_eq_ - m_in_;
    const int i = kb < n_ ? kb : kb - n_;
    const double s = kb < n_ ? 1.0 : -1.0;
    for (int j = 0; j < n_; ++j) w.d[j] = s * w.J(i, j);
    return;
  }
  const int len = hi - lo;
  if (len == 0) {
    w.d.setZero();
    return;
  }
  // One product with the rows of J in the normal's support (measured faster here than a
  // per-column product restricted to J's row ranges, even when J is still sparse).
  const Eigen::Map<const Eigen::VectorXd> nseg(nrow + lo, len);
  w.d.noalias() = w.J.middleRows(lo, len).transpose() * nseg;
  if (sign < 0.0) w.d = -w.d;
}

void GoldfarbIdnani::Compress() {
  Workspace& w = ws_;
  const int q = w.q;
  // Columns of J2 (positions q..n) where d is nonzero; only these are rotated. The order of
  // J2's columns is free (any orthogonal change of J2 keeps J^T N_A = [R; 0]), so the combined
  // column is then swapped into position q.
  int m = 0;
  for (int j = q; j < n_; ++j) {
    if (w.d[j] != 0.0) w.nz[m++] = j;
  }
  if (m == 0) return;
  const int* idx = w.nz.data();
  if (m > 1) {
    // Rotations from d alone, bottom up; d[idx[0]] ends up carrying |d2|.
    double b = w.d[idx[m - 1]];
    int lo = w.j_lo[idx[m - 1]], hi = w.j_hi[idx[m - 1]];
    for (int t = m - 1; t > 0; --t) {
      const int ja = idx[t - 1];
      const double a = w.d[ja];
      const double h = std::sqrt(a * a + b * b);
      w.rot_c[t] = a / h;
      w.rot_s[t] = b / h;
      w.d[idx[t]] = 0.0;
      b = h;
      lo = std::min(lo, w.j_lo[ja]);
      hi = std::max(hi, w.j_hi[ja]);
    }
    w.d[idx[0]] = b;
    // Rows eight at a time in AVX registers where the CPU has them, the rest two at a time.
    int row = lo;
#if defined(__x86_64__)
    if (HasAvx2()) row = SparseChainAvx(w.J.data(), n_, lo, hi, idx, m, w.rot_c.data(), w.rot_s.data());
#endif
    if (idx[m - 1] - idx[0] == m - 1) {
      // Contiguous columns: the cheaper addressing of the plain chain (rotation t sits at
      // index idx[0] + t there).
      ApplyDescendingChain(w.J.data(), n_, row, hi, idx[0], idx[m - 1], w.rot_c.data() - idx[0],
                           w.rot_s.data() - idx[0]);
    } else {
      ApplySparseChain(w.J.data(), n_, row, hi, idx, m, w.rot_c.data(), w.rot_s.data());
    }
    for (int t = 0; t < m; ++t) {
      w.j_lo[idx[t]] = lo;
      w.j_hi[idx[t]] = hi;
    }
  }
  // Move the combined column to position q (a column swap; d[q] was zero when idx[0] > q).
  const int f = idx[0];
  if (f != q) {
    const int lo = std::min(w.j_lo[f], w.j_lo[q]), hi = std::max(w.j_hi[f], w.j_hi[q]);
    for (int i = lo; i < hi; ++i) std::swap(w.J(i, f), w.J(i, q));
    std::swap(w.j_lo[f], w.j_lo[q]);
    std::swap(w.j_hi[f], w.j_hi[q]);
    std::swap(w.d[f], w.d[q]);
  }
}

void GoldfarbIdnani::DualDirection(int from) {
  Workspace& w = ws_;
  // Back substitution over positions [from, q), column oriented; entries below `from` are
  // not needed (equality multipliers are recomputed by Polish).
  const int q = w.q;
  for (int i = from; i < q; ++i) w.r[i] = w.d[i];
  double* r = w.r.data();
  for (int i = q - 1; i >= from; --i) {
    const double* col = w.R.col(i).data();
    const double ri = r[i] / col[i];
    r[i] = ri;
    for (int k = from; k < i; ++k) r[k] -= ri * col[k];
  }
}

void GoldfarbIdnani::Add(int k, double u_new) {
  Workspace& w = ws_;
  const int q = w.q;
  // Positive diagonal of R: flip column q of J if needed (z = J_q d_q is unchanged).
  if (w.d[q] < 0.0) {
    w.d[q] = -w.d[q];
    w.J.col(q).segment(w.j_lo[q], w.j_hi[q] - w.j_lo[q]) *= -1.0;
  }
  for (int i = 0; i <= q; ++i) w.R(i, q) = w.d[i];
  w.active[q] = k;
  w.u[q] = u_new;
  w.in_working[k] = 1;
  ++w.q;
  if (k < m_eq_) ++w.num_eq_active;
}

void GoldfarbIdnani::Drop(int pos) {
  Workspace& w = ws_;
  const int q = w.q;
  w.in_working[w.active[pos]] = 0;
  // Shift the later entries left; R becomes upper Hessenberg from column pos on.
  for (int i = pos; i < q - 1; ++i) {
    w.active[i] = w.active[i + 1];
    w.u[i] = w.u[i + 1];
    for (int k = 0; k <= i + 1; ++k) w.R(k, i) = w.R(k, i + 1);
  }
  // Restore the triangle: rotate rows (i, i+1) of R (h >= 0 keeps the diagonal positive) ...
  int lo = w.j_lo[pos], hi = w.j_hi[pos];
  for (int i = pos; i < q - 1; ++i) {
    const double a = w.R(i, i), b = w.R(i + 1, i);
    const double h = std::sqrt(a * a + b * b);
    const double c = a / h, s = b / h;
    w.rot_c[i] = c;
    w.rot_s[i] = s;
    w.R(i, i) = h;
    w.R(i + 1, i) = 0.0;
    for (int col = i + 1; col < q - 1; ++col) {
      const double ra = w.R(i, col), rb = w.R(i + 1, col);
      w.R(i, col) = c * ra + s * rb;
      w.R(i + 1, col) = c * rb - s * ra;
    }
    lo = std::min(lo, w.j_lo[i + 1]);
    hi = std::max(hi, w.j_hi[i + 1]);
  }
  // ... and the same rotations of columns (i, i+1) of J in one pass.
  if (pos < q - 1) {
    ApplyAscendingChain(w.J.data(), n_, lo, hi, pos, q - 1, w.rot_c.data(), w.rot_s.data());
    for (int j = pos; j < q; ++j) {
      w.j_lo[j] = lo;
      w.j_hi[j] = hi;
    }
  }
  --w.q;
}

int GoldfarbIdnani::MostViolated() {
  Workspace& w = ws_;
  const double x_scale = std::max(1.0, w.x.cwiseAbs().maxCoeff());
  const double tol = o_.feasibility_tolerance * x_scale;
  // Rows whose support meets the changed part of x get their slack recomputed, in the same
  // pass that picks the most violated row.
  const int dlo = w.dirty_lo, dhi = w.dirty_hi;
  w.dirty_lo = n_;
  w.dirty_hi = 0;
  int best = -1;
  double best_v = -tol;  // normalised slack must be below -tol to count
  for (int i = 0; i < m_in_; ++i) {
    const int lo = w.in_lo[i], hi = w.in_hi[i];
    if (w.norm_in[i] == 0.0) continue;
    if (hi > dlo && lo < dhi) {
      const double slack = p_.d[i] - Dot(w.Ct.col(i).data() + lo, w.x.data() + lo, hi - lo);
      w.v_in[i] = slack / w.norm_in[i];
    }
    const double v = w.v_in[i];
    if (v < best_v && !w.in_working[m_eq_ + i]) {
      best_v = v;
      best = m_eq_ + i;
    }
  }
  const int kb = m_eq_ + m_in_;
  if (p_.lb.size() == n_) {
    for (int i = 0; i < n_; ++i) {
      const double v = w.x[i] - p_.lb[i];
      if (v < best_v && !w.in_working[kb + i]) {
        best_v = v;
        best = kb + i;
      }
    }
  }
  if (p_.ub.size() == n_) {
    for (int i = 0; i < n_; ++i) {
      const double v = p_.ub[i] - w.x[i];
      if (v < best_v && !w.in_working[kb + n_ + i]) {
        best_v = v;
        best = kb + n_ + i;
      }
    }
  }
  return best;
}

void GoldfarbIdnani::Polish() {
  Workspace& w = ws_;
  const int q = w.q;
  // w = J^T g;  y1 = R^-T b_A;  y2 = -w2;  x = J y;  u = R^-1 (y1 + w1).
  w.w.noalias() = w.J.transpose() * p_.g;
  // Right-hand sides b_k of the working set, in the n^T x >= b form.
  for (int i = 0; i < q; ++i) {
    const int k = w.active[i];
    double b;
    if (k < m_eq_) {
      b = p_.b_eq[k];
    } else if (k < m_eq_ + m_in_) {
      b = -p_.d[k - m_eq_];
    } else if (k < m_eq_ + m_in_ + n_) {
      b = p_.lb[k - m_eq_ - m_in_];
    } else {
      b = -p_.ub[k - m_eq_ - m_in_ - n_];
    }
    w.y[i] = (b - w.R.col(i).head(i).dot(w.y.head(i))) / w.R(i, i);
  }
  for (int i = q; i < n_; ++i) w.y[i] = -w.w[i];
  w.x.noalias() = w.J * w.y;
  Touch(0, n_);
  for (int i = 0; i < q; ++i) w.d[i] = w.y[i] + w.w[i];
  DualDirection(0);
  for (int i = 0; i < q; ++i) w.u[i] = w.r[i];
  for (int i = w.num_eq_active; i < q; ++i) w.u[i] = std::max(w.u[i], 0.0);
}

QpResult GoldfarbIdnani::Finish(QpStatus status, const char* message) {
  const Workspace& w = ws_;
  QpResult res;
  res.status = status;
  res.message = message;
  res.iterations = iterations_;
  res.x = w.x;
  res.y_eq = Eigen::VectorXd::Zero(m_eq_);
  res.z_in = Eigen::VectorXd::Zero(m_in_);
  res.z_lb = Eigen::VectorXd::Zero(n_);
  res.z_ub = Eigen::VectorXd::Zero(n_);
  res.active_set.reserve(w.q);
  for (int i = 0; i < w.q; ++i) {
    const int k = w.active[i];
    const double u = w.u[i];
    if (k < m_eq_) {
      res.y_eq[k] = -u;
    } else if (k < m_eq_ + m_in_) {
      res.z_in[k - m_eq_] = u;
    } else if (k < m_eq_ + m_in_ + n_) {
      res.z_lb[k - m_eq_ - m_in_] = u;
    } else {
      res.z_ub[k - m_eq_ - m_in_ - n_] = u;
    }
    res.active_set.push_back(k);
  }
  std::sort(res.active_set.begin(), res.active_set.end());
  // Objective 1/2 x^T H x + g^T x, block by block.
  double f = p_.g.dot(w.x);
  for (std::size_t blk = 0; blk + 1 < w.block_start.size(); ++blk) {
    const int s0 = w.block_start[blk], len = w.block_start[blk + 1] - s0;
    for (int j = s0; j < s0 + len; ++j) {
      f += 0.5 * w.x[j] * p_.H.col(j).segment(s0, len).dot(w.x.segment(s0, len));
    }
  }
  res.objective = f;
  return res;
}

QpResult GoldfarbIdnani::Run() {
  Workspace& w = ws_;
  w.equalities_ready = false;
  w.dependent_eq.clear();
  if (!Factorise()) {
    QpResult res;
    res.status = QpStatus::kInvalidProblem;
    res.message = "H is not positive definite (Cholesky pivot too small)";
    return res;
  }
  PrepareRows();

  // Equalities first, in order; never dropped. Only equalities are active here, so every step
  // is a full step.
  for (int k = 0; k < m_eq_; ++k) {
    if (iterations_ >= o_.max_iterations) return Finish(QpStatus::kIterationLimit, "max_iterations reached");
    ++iterations_;
    Direction(k);
    Compress();
    const double d_norm = w.d.norm();
    const double s = Slack(k);
    if (w.q >= n_ || std::abs(w.d[w.q]) <= kDependenceTol * d_norm) {
      // Linearly dependent on earlier equalities: redundant or inconsistent.
      if (std::abs(s) <= ViolationTolerance(k)) {
        w.dependent_eq.push_back(k);
        continue;
      }
      return Finish(QpStatus::kInfeasible, "equality constraints are inconsistent");
    }
    // Full step; the equality multipliers are not tracked here (Polish recomputes them).
    const double dq = w.d[w.q];
    const double t = -s / (dq * dq);
    const int lo = w.j_lo[w.q], hi = w.j_hi[w.q];
    w.x.segment(lo, hi - lo) += (t * dq) * w.J.col(w.q).segment(lo, hi - lo);
    Touch(lo, hi);
    Add(k, t);
  }
  w.equalities_ready = true;
  return InequalityPhase();
}

QpResult GoldfarbIdnani::Rerun() {
  Workspace& w = ws_;
  PrepareInequalityRows();
  // The working set is the equalities again; x is their constrained minimum for this g and b_eq.
  w.q = w.num_eq_active;
  for (int i = 0; i < w.q; ++i) w.in_working[w.active[i]] = 1;
  Polish();
  for (const int k : w.dependent_eq) {
    if (std::abs(Slack(k)) > ViolationTolerance(k)) {
      w.equalities_ready = false;  // a fresh solve decides again
      return Finish(QpStatus::kInfeasible, "equality constraints are inconsistent");
    }
  }
  return InequalityPhase();
}

QpResult GoldfarbIdnani::InequalityPhase() {
  Workspace& w = ws_;
  // Inequalities and bounds: add the most violated, dropping those whose multiplier vanishes.
  int polish_rounds = 0;
  for (;;) {
    const int p = MostViolated();
    if (p < 0) {
      // Polish x and u from the factorisation, then re-check feasibility.
      if (polish_rounds >= kMaxPolishRounds) break;
      ++polish_rounds;
      Polish();
      if (MostViolated() < 0) break;
      continue;
    }
    double u_p = 0.0;
    for (;;) {
      if (iterations_ >= o_.max_iterations) return Finish(QpStatus::kIterationLimit, "max_iterations reached");
      ++iterations_;
      Direction(p);
      Compress();
      const double d_norm = w.d.norm();
      const bool dependent = w.q >= n_ || std::abs(w.d[w.q]) <= kDependenceTol * d_norm;
      DualDirection(w.num_eq_active);
      // Partial step: the first working-set inequality whose multiplier reaches zero.
      double r_max = 0.0;
      for (int i = w.num_eq_active; i < w.q; ++i) r_max = std::max(r_max, std::abs(w.r[i]));
      double t1 = kInf;
      int drop = -1;
      for (int i = w.num_eq_active; i < w.q; ++i) {
        if (w.r[i] > kRatioTol * r_max) {
          const double ratio = w.u[i] / w.r[i];
          if (ratio < t1) {
            t1 = ratio;
            drop = i;
          }
        }
      }
      // Full step: makes constraint p active.
      const double s = Slack(p);
      const double dq = dependent ? 0.0 : w.d[w.q];
      const double t2 = dependent ? kInf : -s / (dq * dq);
      const double t = std::min(t1, t2);
      if (t == kInf) return Finish(QpStatus::kInfeasible, "no point satisfies the constraints (dual step unbounded)");
      // Dual step (and the primal step when the normal is independent).
      for (int i = w.num_eq_active; i < w.q; ++i) w.u[i] = std::max(w.u[i] - t * w.r[i], 0.0);
      u_p += t;
      if (!dependent) {
        const int lo = w.j_lo[w.q], hi = w.j_hi[w.q];
        w.x.segment(lo, hi - lo) += (t * dq) * w.J.col(w.q).segment(lo, hi - lo);
        Touch(lo, hi);
      }
      if (t2 <= t1) {
        Add(p, u_p);
        break;
      }
      w.u[drop] = 0.0;
      Drop(drop);
    }
  }
  return Finish(QpStatus::kOptimal, "optimal");
}

}  // namespace

namespace {

// The problem and options checked before any solve (all of the problem, or with fixed_parts_known
// all but the entries of H and A_eq): false with *res filled when they are invalid.
bool ValidInputs(const QpProblem& problem, const QpOptions& options, bool fixed_parts_known, QpResult* res) {
  std::string why;
  if (!(fixed_parts_known ? problem.IsValidBesideFixedParts(&why) : problem.IsValid(&why))) {
    res->status = QpStatus::kInvalidProblem;
    res->message = why;
    return false;
  }
  if (options.max_iterations < 0 || !(options.feasibility_tolerance >= 0.0)) {
    res->status = QpStatus::kInvalidProblem;
    res->message = "QpOptions: max_iterations must be >= 0 and feasibility_tolerance >= 0";
    return false;
  }
  return true;
}

}  // namespace

QpResult DenseQpSolver::Solve(const QpProblem& problem, const QpOptions& options) {
  QpResult invalid;
  if (!ValidInputs(problem, options, false, &invalid)) return invalid;
  if (!workspace_) workspace_ = std::make_shared<Workspace>();
  detail::GiWorkspace& ws = workspace_->data;
  const int n = problem.num_variables();
  const int m_eq = static_cast<int>(problem.b_eq.size()), m_in = static_cast<int>(problem.d.size());
  if (ws.n != n || ws.m_eq != m_eq || ws.m_in != m_in) ws.Resize(n, m_eq, m_in);
  return GoldfarbIdnani(problem, options, ws).Run();
}

QpResult DenseQpSolver::Resolve(const QpProblem& problem, const QpOptions& options) {
  const int n = problem.num_variables();
  const int m_eq = static_cast<int>(problem.b_eq.size()), m_in = static_cast<int>(problem.d.size());
  if (!workspace_ || m_eq == 0 || !workspace_->data.equalities_ready || workspace_->data.n != n ||
      workspace_->data.m_eq != m_eq)
    return Solve(problem, options);
  // H and A_eq are the previous solve's (checked there): only the parts that may change.
  QpResult invalid;
  if (!ValidInputs(problem, options, true, &invalid)) return invalid;
  detail::GiWorkspace& ws = workspace_->data;
  if (ws.m_in != m_in) ws.ResizeInequalities(m_in);
  return GoldfarbIdnani(problem, options, ws).Rerun();
}

namespace detail {
void SetAvxRotations(bool allowed) {
#if defined(__x86_64__)
  g_avx_rotations_allowed.store(allowed);
#else
  (void)allowed;
#endif
}
}  // namespace detail

}  // namespace twinpick::planner::qp
