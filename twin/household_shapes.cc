#include "twin/household_shapes.h"

#include <cmath>

#include <Eigen/Geometry>

#include "twin/mesh_build.h"

namespace twinpick::twin {
namespace {
constexpr double kPi = 3.14159265358979323846;
}  // namespace

std::vector<Eigen::Vector2d> RoundedRectangle(double W, double D, double rc) {
  std::vector<Eigen::Vector2d> poly;
  const double cx[4] = {W / 2 - rc, -W / 2 + rc, -W / 2 + rc, W / 2 - rc};
  const double cy[4] = {D / 2 - rc, D / 2 - rc, -D / 2 + rc, -D / 2 + rc};
  for (int c = 0; c < 4; ++c) {
    for (int k = 0; k < 4; ++k) {
      const double phi = 0.5 * kPi * (c + k / 3.0);
      poly.emplace_back(cx[c] + rc * std::cos(phi), cy[c] + rc * std::sin(phi));
    }
  }
  return poly;
}

TriangleMesh BowlMesh(double rb, double rt, double H, double t, double tb, int segments) {
  std::vector<ProfilePoint> p = {{0, 0}};
  // Outer wall: flat at the foot, vertical at the rim (quarter-ellipse blend).
  for (int k = 0; k <= 8; ++k) {
    const double s = 0.5 * kPi * k / 8.0;
    p.push_back({rb + (rt - rb) * std::sin(s), H * (1.0 - std::cos(s))});
  }
  // Inner wall back down, offset by the wall thickness, to the inner floor.
  for (int k = 8; k >= 0; --k) {
    const double s = 0.5 * kPi * k / 8.0;
    p.push_back({rb - t + (rt - rb) * std::sin(s), tb + (H - tb) * (1.0 - std::cos(s))});
  }
  p.push_back({0, tb});
  return RevolveProfile(p, segments);
}

TriangleMesh MugMesh(double R, double H, double t, double tb, double chamfer_m, double a, double zc,
                     double tube_r, int segments) {
  TriangleMesh mesh = RevolveProfile(
      {{0, 0}, {R - chamfer_m, 0}, {R, chamfer_m}, {R, H}, {R - t, H}, {R - t, tb}, {0, tb}}, segments);
  // Handle: a tube on a half circle in the XZ plane, both ends sunk 2 mm into the wall.
  std::vector<Eigen::Vector3d> path;
  path.emplace_back(R - 0.002, 0, zc - a);
  for (int k = 0; k <= 12; ++k) {
    const double phi = -0.5 * kPi + kPi * k / 12.0;
    path.emplace_back(R + a * std::cos(phi), 0, zc + a * std::sin(phi));
  }
  path.emplace_back(R - 0.002, 0, zc + a);
  AppendMesh(mesh, SweepTubeXZ(path, tube_r, 12));
  return mesh;
}

TriangleMesh CartonMesh(double W, double D, double hb, double hr) {
  const double fin_h = 0.010, fin_w = 0.002;
  // House profile with the sealed fin on the ridge, in (x, z); extruded along y.
  const std::vector<Eigen::Vector2d> house = {
      {-W / 2, 0},   {W / 2, 0},          {W / 2, hb},         {fin_w, hb + hr - 2 * fin_w / W * hr},
      {fin_w, hb + hr + fin_h}, {-fin_w, hb + hr + fin_h}, {-fin_w, hb + hr - 2 * fin_w / W * hr},
      {-W / 2, hb}};
  const TriangleMesh prism = ExtrudePolygon(house, -D / 2, D / 2, 12);
  // Rotate +90 deg about X: the profile's second axis becomes +Z, the extrusion axis -Y.
  TriangleMesh mesh;
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(0.5 * kPi, Eigen::Vector3d::UnitX()).toRotationMatrix();
  AppendMesh(mesh, prism, X);
  return mesh;
}

}  // namespace twinpick::twin
