#pragma once
// Test helper: analytic scenes (table half-space z < 0, spheres, axis-aligned boxes) ray-cast by a
// pinhole camera into a DepthImage, and their exact signed distance. No GL.
#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/perception/tsdf.h"

namespace twinpick::testing {

struct SyntheticShape {
  bool is_box = false;
  Eigen::Vector3d centre_W_m = Eigen::Vector3d::Zero();
  double radius_m = 0.0;                                  // sphere
  Eigen::Vector3d half_W_m = Eigen::Vector3d::Zero();     // box half extents
  std::uint16_t label = 0;

  // Signed distance (m), negative inside.
  double Sdf(const Eigen::Vector3d& p) const {
    if (!is_box) return (p - centre_W_m).norm() - radius_m;
    const Eigen::Vector3d q = (p - centre_W_m).cwiseAbs() - half_W_m;
    return q.cwiseMax(0.0).norm() + std::min(q.maxCoeff(), 0.0);
  }
  // Ray o + t dir: smallest t > 0 at the surface, or +inf.
  double Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& dir) const {
    const double inf = std::numeric_limits<double>::infinity();
    if (!is_box) {
      const Eigen::Vector3d oc = o - centre_W_m;
      const double a = dir.squaredNorm(), b = oc.dot(dir), c = oc.squaredNorm() - radius_m * radius_m;
      const double disc = b * b - a * c;
      if (disc < 0.0) return inf;
      const double t = (-b - std::sqrt(disc)) / a;
      return t > 0.0 ? t : inf;
    }
    double t_near = -inf, t_far = inf;
    for (int a = 0; a < 3; ++a) {
      const double lo = centre_W_m[a] - half_W_m[a], hi = centre_W_m[a] + half_W_m[a];
      if (std::abs(dir[a]) < 1e-15) {
        if (o[a] < lo || o[a] > hi) return inf;
        continue;
      }
      double t0 = (lo - o[a]) / dir[a], t1 = (hi - o[a]) / dir[a];
      if (t0 > t1) std::swap(t0, t1);
      t_near = std::max(t_near, t0);
      t_far = std::min(t_far, t1);
    }
    return (t_near <= t_far && t_near > 0.0) ? t_near : inf;
  }
};

struct SyntheticScene {
  bool table = true;  // half-space z < 0
  std::vector<SyntheticShape> shapes;

  double Sdf(const Eigen::Vector3d& p) const {
    double s = table ? p.z() : std::numeric_limits<double>::infinity();
    for (const auto& shape : shapes) s = std::min(s, shape.Sdf(p));
    return s;
  }
  // First hit along o + t dir: t (inf if none) and the label hit (0 for the table / nothing).
  double Hit(const Eigen::Vector3d& o, const Eigen::Vector3d& dir, std::uint16_t* label) const {
    double best = std::numeric_limits<double>::infinity();
    *label = 0;
    if (table && dir.z() < 0.0 && o.z() > 0.0) best = -o.z() / dir.z();
    for (const auto& shape : shapes) {
      const double t = shape.Hit(o, dir);
      if (t < best) {
        best = t;
        *label = shape.label;
      }
    }
    return best;
  }
  // Gradient of the SDF at p (central differences): the outward normal of the closest surface,
  // unit length except on the medial surfaces where two surfaces are equally close.
  Eigen::Vector3d Gradient(const Eigen::Vector3d& p) const {
    const double h = 1e-5;
    Eigen::Vector3d g;
    for (int a = 0; a < 3; ++a) {
      Eigen::Vector3d e = Eigen::Vector3d::Zero();
      e[a] = h;
      g[a] = (Sdf(p + e) - Sdf(p - e)) / (2 * h);
    }
    return g;
  }
};

// A pinhole camera at p_W looking at target_W (OpenCV frame), VGN-like 640 x 480, f = 540 px.
inline planner::perception::DepthImage MakeCamera(const Eigen::Vector3d& p_W, const Eigen::Vector3d& target_W,
                                                  int width = 640, int height = 480, double f_px = 540.0) {
  planner::perception::DepthImage image;
  image.width_px = width;
  image.height_px = height;
  image.fx_px = image.fy_px = f_px;
  image.cx_px = width / 2.0 - 0.5;
  image.cy_px = height / 2.0 - 0.5;
  const Eigen::Vector3d z = (target_W - p_W).normalized();
  Eigen::Vector3d x = z.cross(Eigen::Vector3d::UnitZ());  // right; for a top-down view use +x_W
  if (x.norm() < 1e-6) x = Eigen::Vector3d::UnitX();
  x.normalize();
  const Eigen::Vector3d y = z.cross(x);
  image.X_WC.linear().col(0) = x;
  image.X_WC.linear().col(1) = y;
  image.X_WC.linear().col(2) = z;
  image.X_WC.translation() = p_W;
  return image;
}

// Ray-cast scene into image (depth along z_C, 0 = no return) and its label mask.
inline void RenderSynthetic(const SyntheticScene& scene, planner::perception::DepthImage* image) {
  const int n = image->width_px * image->height_px;
  image->depth_m.assign(n, 0.0f);
  image->mask.assign(n, 0);
  const Eigen::Vector3d o = image->X_WC.translation();
  for (int v = 0; v < image->height_px; ++v) {
    for (int u = 0; u < image->width_px; ++u) {
      // Direction with unit z_C component: the ray parameter is the depth along the optical axis.
      const Eigen::Vector3d dir_C((u - image->cx_px) / image->fx_px, (v - image->cy_px) / image->fy_px, 1.0);
      std::uint16_t label = 0;
      const double t = scene.Hit(o, image->X_WC.linear() * dir_C, &label);
      if (!std::isfinite(t)) continue;
      image->depth_m[v * image->width_px + u] = static_cast<float>(t);
      image->mask[v * image->width_px + u] = label;
    }
  }
}

// True when p_W projects into the image (in front of the camera).
inline bool InImage(const planner::perception::DepthImage& image, const Eigen::Vector3d& p_W) {
  const Eigen::Vector3d p_C = image.X_WC.inverse() * p_W;
  if (p_C.z() <= 0.0) return false;
  const double u = image.fx_px * p_C.x() / p_C.z() + image.cx_px;
  const double v = image.fy_px * p_C.y() / p_C.z() + image.cy_px;
  return u > -0.5 && u < image.width_px - 0.5 && v > -0.5 && v < image.height_px - 0.5;
}

// True when p_W is in the image and the segments from the camera to p_W and to four points
// margin_m beside it (along x_C, y_C: more than a pixel's footprint) are not blocked before them.
inline bool VisibleFromCamera(const SyntheticScene& scene, const planner::perception::DepthImage& image,
                              const Eigen::Vector3d& p_W, double margin_m = 2e-3) {
  if (!InImage(image, p_W)) return false;
  const Eigen::Vector3d o = image.X_WC.translation();
  const Eigen::Vector3d x_W = image.X_WC.linear().col(0), y_W = image.X_WC.linear().col(1);
  for (const Eigen::Vector3d& offset : {Eigen::Vector3d::Zero().eval(), (margin_m * x_W).eval(), (-margin_m * x_W).eval(),
                                        (margin_m * y_W).eval(), (-margin_m * y_W).eval()}) {
    const Eigen::Vector3d d = p_W + offset - o;
    std::uint16_t label = 0;
    if (scene.Hit(o, d.normalized(), &label) < d.norm() - 1e-3) return false;
  }
  return true;
}

}  // namespace twinpick::testing
