// Analytic signed distances of a capsule to a capsule/sphere, a box and a half-space.
#include <algorithm>
#include <array>
#include <cmath>
#include <utility>

#include "planner/kinematics/collision_model.h"

namespace twinpick::planner::kinematics {
namespace {

constexpr double kTiny = 1e-12;

// A unit vector perpendicular to v (v need not be normalised; falls back to z).
Eigen::Vector3d AnyPerpendicular(const Eigen::Vector3d& v) {
  const Eigen::Vector3d u = std::abs(v.x()) < 0.9 * v.norm() ? Eigen::Vector3d::UnitX() : Eigen::Vector3d::UnitY();
  const Eigen::Vector3d n = v.cross(u);
  return n.norm() > kTiny ? n.normalized() : Eigen::Vector3d::UnitZ();
}

}  // namespace

PrimitiveDistance CapsuleCapsuleDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double r,
                                         const Eigen::Vector3d& c_W, const Eigen::Vector3d& d_W, double r_other) {
  // Closest points of segments a-b (s) and c-d (t): minimise |a + s d1 - c - t d2|^2 on [0,1]^2.
  const Eigen::Vector3d d1 = b_W - a_W, d2 = d_W - c_W, w = a_W - c_W;
  const double aa = d1.squaredNorm(), ee = d2.squaredNorm(), f = d2.dot(w);
  double s = 0.0, t = 0.0;
  if (aa <= kTiny && ee <= kTiny) {
    s = t = 0.0;
  } else if (aa <= kTiny) {
    t = std::clamp(f / ee, 0.0, 1.0);
  } else {
    const double c = d1.dot(w);
    if (ee <= kTiny) {
      s = std::clamp(-c / aa, 0.0, 1.0);
    } else {
      const double b = d1.dot(d2), denom = aa * ee - b * b;
      s = denom > kTiny * aa * ee ? std::clamp((b * f - c * ee) / denom, 0.0, 1.0) : 0.0;
      t = (b * s + f) / ee;
      if (t < 0.0) {
        t = 0.0;
        s = std::clamp(-c / aa, 0.0, 1.0);
      } else if (t > 1.0) {
        t = 1.0;
        s = std::clamp((b - c) / aa, 0.0, 1.0);
      }
    }
  }
  const Eigen::Vector3d p = a_W + s * d1, q = c_W + t * d2, delta = p - q;
  const double len = delta.norm();
  PrimitiveDistance out;
  // Normal from the other capsule to this one; crossing axes take the common perpendicular.
  if (len > kTiny) {
    out.normal_W = delta / len;
  } else {
    const Eigen::Vector3d x = d1.cross(d2);
    out.normal_W = x.norm() > kTiny ? x.normalized() : AnyPerpendicular(aa > kTiny ? d1 : d2);
  }
  out.distance_m = len - r - r_other;
  out.p_capsule_W = p - r * out.normal_W;
  out.p_other_W = q + r_other * out.normal_W;
  return out;
}

PrimitiveDistance CapsuleBoxDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double r,
                                     const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& half_m) {
  // Work in the box frame: p(t) = p0 + t d, t in [0, 1].
  const Eigen::Matrix3d& R = X_WB.linear();
  const Eigen::Vector3d p0 = R.transpose() * (a_W - X_WB.translation());
  const Eigen::Vector3d d = R.transpose() * (b_W - a_W);
  // Outside distance: f(t) = sum of squared excess beyond the faces, convex and piecewise
  // quadratic between the t where a coordinate crosses a face; minimise it per piece.
  std::array<double, 8> knots;
  int nk = 0;
  knots[nk++] = 0.0;
  knots[nk++] = 1.0;
  for (int i = 0; i < 3; ++i) {
    if (std::abs(d[i]) <= kTiny) continue;
    for (double face : {-half_m[i], half_m[i]}) {
      const double t = (face - p0[i]) / d[i];
      if (t > 0.0 && t < 1.0) knots[nk++] = t;
    }
  }
  for (int k = 1; k < nk; ++k) {  // insertion sort of at most 8 knots
    for (int j = k; j > 0 && knots[j - 1] > knots[j]; --j) std::swap(knots[j - 1], knots[j]);
  }
  const auto excess2 = [&](double t) {
    double f = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = p0[i] + t * d[i];
      const double e = x > half_m[i] ? x - half_m[i] : (x < -half_m[i] ? -half_m[i] - x : 0.0);
      f += e * e;
    }
    return f;
  };
  double best_t = 0.0, best_f = excess2(0.0);
  for (int k = 0; k + 1 < nk; ++k) {
    const double t0 = knots[k], t1 = knots[k + 1];
    if (t1 - t0 <= 0.0) continue;
    // On this piece each axis is above, below or inside: a quadratic sum_i (x_i(t) - face_i)^2.
    const double tm = 0.5 * (t0 + t1);
    double num = 0.0, den = 0.0;
    for (int i = 0; i < 3; ++i) {
      const double x = p0[i] + tm * d[i];
      if (x > half_m[i] || x < -half_m[i]) {
        const double face = x > half_m[i] ? half_m[i] : -half_m[i];
        num -= d[i] * (p0[i] - face);
        den += d[i] * d[i];
      }
    }
    const double t = den > kTiny ? std::clamp(num / den, t0, t1) : t0;
    for (double tc : {t, t1}) {
      const double f = excess2(tc);
      if (f < best_f) {
        best_f = f;
        best_t = tc;
      }
    }
  }
  PrimitiveDistance out;
  if (best_f > 1e-24) {
    // Separated axis: the closest axis point and its projection onto the box.
    const Eigen::Vector3d p = p0 + best_t * d;
    const Eigen::Vector3d q = p.cwiseMax(-half_m).cwiseMin(half_m);
    const double len = std::sqrt(best_f);
    out.normal_W = R * ((p - q) / len);
    out.distance_m = len - r;
    out.p_other_W = X_WB * q;
    out.p_capsule_W = X_WB * p - r * out.normal_W;
    return out;
  }
  // The axis enters the box: minimise the box's interior signed distance along it,
  // g(t) = max_{i,s} (s x_i(t) - h_i), a convex max of six lines; its minimum lies at t = 0,
  // t = 1 or where two of the lines cross.
  const auto g = [&](double t, int* axis, double* sign) {
    double best = -INFINITY;
    for (int i = 0; i < 3; ++i) {
      const double x = p0[i] + t * d[i];
      const double v = std::abs(x) - half_m[i];
      if (v > best) {
        best = v;
        *axis = i;
        *sign = x >= 0.0 ? 1.0 : -1.0;
      }
    }
    return best;
  };
  int axis = 2;
  double sign = 1.0;
  double t_star = 0.0, g_star = g(0.0, &axis, &sign);
  const auto consider = [&](double t) {
    if (!(t >= 0.0 && t <= 1.0)) return;
    int ax;
    double sg;
    const double v = g(t, &ax, &sg);
    if (v < g_star) {
      g_star = v;
      t_star = t;
    }
  };
  consider(1.0);
  for (int l1 = 0; l1 < 6; ++l1) {
    for (int l2 = l1 + 1; l2 < 6; ++l2) {
      // Line l: s x_i(t) - h_i with i = l / 2, s = +-1.
      const int i1 = l1 / 2, i2 = l2 / 2;
      const double s1 = l1 % 2 ? -1.0 : 1.0, s2 = l2 % 2 ? -1.0 : 1.0;
      const double slope = s1 * d[i1] - s2 * d[i2];
      if (std::abs(slope) <= kTiny) continue;
      consider(((half_m[i1] - s1 * p0[i1]) - (half_m[i2] - s2 * p0[i2])) / slope);
    }
  }
  g(t_star, &axis, &sign);
  // Deepest axis point, pushed out through its nearest face.
  const Eigen::Vector3d p = p0 + t_star * d;
  Eigen::Vector3d n_B = Eigen::Vector3d::Zero();
  n_B[axis] = sign;
  Eigen::Vector3d q = p;
  q[axis] = sign * half_m[axis];
  out.normal_W = R * n_B;
  out.distance_m = g_star - r;
  out.p_other_W = X_WB * q;
  out.p_capsule_W = X_WB * p - r * out.normal_W;
  return out;
}

PrimitiveDistance CapsuleHalfspaceDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double r,
                                           const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W) {
  // The lower end of the axis (the middle when both ends are level).
  const double da = n_W.dot(a_W - p_W), db = n_W.dot(b_W - p_W);
  const Eigen::Vector3d c = std::abs(da - db) <= kTiny ? 0.5 * (a_W + b_W) : (da < db ? a_W : b_W);
  const double h = std::min(da, db);
  PrimitiveDistance out;
  out.normal_W = n_W;
  out.distance_m = h - r;
  out.p_capsule_W = c - r * n_W;
  out.p_other_W = c - h * n_W;
  return out;
}

}  // namespace twinpick::planner::kinematics
