#include "twin/robot_visual_meshes.h"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <unordered_map>
#include <utility>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/mesh_build.h"

// Shapes follow the collision geoms of mjcf/panda.xml and mjcf/robotiq_2f85_body.xml (each body
// frame is its DH frame; dimensions in FACTS section 4): every shell wraps its body's capsules
// within a few millimetres, so what is drawn is what collides.
namespace twinpick::twin {
namespace {

using Vec2 = Eigen::Vector2d;
using Vec3 = Eigen::Vector3d;
using Rgba = std::array<float, 4>;

constexpr double kPi = 3.14159265358979323846;

// Colours: Panda white shells, dark joint rings and caps, the grey flange; the gripper's black.
constexpr Rgba kPandaWhite{0.93f, 0.93f, 0.95f, 1.0f};
constexpr Rgba kPandaDark{0.22f, 0.22f, 0.24f, 1.0f};
constexpr Rgba kFlangeGrey{0.55f, 0.55f, 0.58f, 1.0f};
constexpr Rgba kGripperDark{0.16f, 0.16f, 0.17f, 1.0f};
constexpr Rgba kPadGrey{0.30f, 0.30f, 0.32f, 1.0f};

// Tessellation: points per ring of the arm shells and caps, outline samples of gripper plates.
constexpr int kArmSegments = 40;
constexpr int kCapSegments = 32;
constexpr int kPlateSegments = 24;

// ---------------------------------------------------------------------------------------------
// Frames and rings.

// A frame at origin_m whose z axis points along axis (any non-zero length).
Eigen::Isometry3d FrameAlongZ(const Vec3& origin_m, const Vec3& axis) {
  const Vec3 z = axis.normalized();
  const Vec3 helper = std::abs(z.x()) < 0.9 ? Vec3::UnitX() : Vec3::UnitY();
  const Vec3 x = (helper - helper.dot(z) * z).normalized();
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << x, z.cross(x), z;
  X.translation() = origin_m;
  return X;
}

// The gripper's plate frame: plate (u, v) = body (y, z), thickness w = body x (a proper rotation).
Eigen::Isometry3d PlateFrameYZ() {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() << 0, 0, 1, 1, 0, 0, 0, 1, 0;
  return X;
}

// n points of the circle of radius_m about centre_m, in the plane normal to axis.
void AddCirclePoints(std::vector<Vec3>& points_m, const Vec3& centre_m, const Vec3& axis,
                     double radius_m, int n) {
  const Eigen::Isometry3d X = FrameAlongZ(centre_m, axis);
  for (int j = 0; j < n; ++j) {
    const double theta = 2.0 * kPi * j / n;
    points_m.push_back(X * Vec3(radius_m * std::cos(theta), radius_m * std::sin(theta), 0.0));
  }
}

// The rings of a cylinder p0_m -> p1_m whose end edges are rounded by fillet_m (3 rings an end).
void AddRoundedCylinderPoints(std::vector<Vec3>& points_m, const Vec3& p0_m, const Vec3& p1_m,
                              double radius_m, double fillet_m, int n) {
  const Vec3 axis = (p1_m - p0_m).normalized();
  for (const double phi : {0.0, kPi / 4.0, kPi / 2.0}) {
    const double r_m = radius_m - fillet_m + fillet_m * std::sin(phi);
    const double inset_m = fillet_m - fillet_m * std::cos(phi);
    AddCirclePoints(points_m, p0_m + inset_m * axis, axis, r_m, n);
    AddCirclePoints(points_m, p1_m - inset_m * axis, axis, r_m, n);
  }
}

// ---------------------------------------------------------------------------------------------
// Solids.

// Incremental convex hull of a point cloud (rings of the joint housings): each new point
// removes the faces it sees and closes the hole with a fan from the horizon. A point within
// 1e-9 m of a face plane counts as on it, so coplanar rings give flat, valid caps.
class ConvexHullBuilder {
 public:
  explicit ConvexHullBuilder(const std::vector<Vec3>& points_m)
      : p_(points_m), n_(static_cast<int>(points_m.size())) {}

  TriangleMesh Build() {
    const std::array<int, 4> seed = SeedTetrahedron();
    for (int i = 0; i < n_; ++i) {
      if (std::find(seed.begin(), seed.end(), i) == seed.end()) AddPoint(i);
    }
    return LiveFacesAsMesh();
  }

 private:
  struct Face {
    std::array<int, 3> v;  // vertex indices, counter-clockwise seen from outside
    Vec3 n;                // outward unit normal
    double d_m;            // plane offset: n . x = d_m on the face
    bool alive;
  };

  int64_t Key(int a, int b) const { return static_cast<int64_t>(a) * n_ + b; }

  // Index of the point maximising score(point), the first on ties.
  template <typename Score>
  int ArgMax(Score score) const {
    int best = 0;
    for (int i = 1; i < n_; ++i) if (score(p_[i]) > score(p_[best])) best = i;
    return best;
  }

  // The lowest-x point, the farthest from it, from their line and from their plane; outward.
  std::array<int, 4> SeedTetrahedron() {
    const int i0 = ArgMax([](const Vec3& q) { return -q.x(); });
    int i1 = ArgMax([&](const Vec3& q) { return (q - p_[i0]).squaredNorm(); });
    int i2 = ArgMax([&](const Vec3& q) { return (q - p_[i0]).cross(p_[i1] - p_[i0]).squaredNorm(); });
    const Vec3 normal = (p_[i1] - p_[i0]).cross(p_[i2] - p_[i0]);
    const int i3 = ArgMax([&](const Vec3& q) { return std::abs((q - p_[i0]).dot(normal)); });
    if ((p_[i3] - p_[i0]).dot(normal) > 0.0) std::swap(i1, i2);
    AddFace(i0, i1, i2);
    AddFace(i0, i3, i1);
    AddFace(i1, i3, i2);
    AddFace(i2, i3, i0);
    return {i0, i1, i2, i3};
  }

  void AddFace(int a, int b, int c) {
    const Vec3 nrm = (p_[b] - p_[a]).cross(p_[c] - p_[a]).normalized();
    faces_.push_back({{a, b, c}, nrm, nrm.dot(p_[a]), true});
    const int id = static_cast<int>(faces_.size()) - 1;
    for (int k = 0; k < 3; ++k) owner_[Key(faces_[id].v[k], faces_[id].v[(k + 1) % 3])] = id;
    ++alive_;
  }

  void AddPoint(int i) {
    // Faces that see point i (strictly above their plane).
    std::vector<int> seen;
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
      if (faces_[f].alive && faces_[f].n.dot(p_[i]) - faces_[f].d_m > 1e-9) seen.push_back(f);
    }
    if (seen.empty()) return;
    std::vector<char> is_seen(faces_.size(), 0);
    for (const int f : seen) is_seen[f] = 1;
    // Horizon: edges of seen faces whose twin belongs to an unseen face.
    std::vector<std::pair<int, int>> horizon;
    for (const int f : seen) {
      for (int k = 0; k < 3; ++k) {
        const int a = faces_[f].v[k], b = faces_[f].v[(k + 1) % 3];
        if (!is_seen[owner_.at(Key(b, a))]) horizon.emplace_back(a, b);
      }
    }
    // Remove the seen faces, fan the horizon to the new point.
    for (const int f : seen) {
      faces_[f].alive = false;
      --alive_;
      for (int k = 0; k < 3; ++k) owner_.erase(Key(faces_[f].v[k], faces_[f].v[(k + 1) % 3]));
    }
    for (const auto& [a, b] : horizon) AddFace(a, b, i);
    if (static_cast<int>(faces_.size()) > 2 * alive_ + 64) DropDeadFaces();
  }

  // Forget removed faces once they outnumber the live ones (keeps each scan short).
  void DropDeadFaces() {
    std::vector<Face> live;
    for (const Face& f : faces_) if (f.alive) live.push_back(f);
    faces_ = std::move(live);
    owner_.clear();
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f) {
      for (int k = 0; k < 3; ++k) owner_[Key(faces_[f].v[k], faces_[f].v[(k + 1) % 3])] = f;
    }
  }

  // The live faces with only their vertices, in first-use order.
  TriangleMesh LiveFacesAsMesh() const {
    TriangleMesh mesh;
    std::vector<int> remap(n_, -1);
    for (const Face& f : faces_) {
      if (!f.alive) continue;
      Eigen::Vector3i g;
      for (int k = 0; k < 3; ++k) {
        if (remap[f.v[k]] < 0) {
          remap[f.v[k]] = static_cast<int>(mesh.vertices_m.size());
          mesh.vertices_m.push_back(p_[f.v[k]]);
        }
        g[k] = remap[f.v[k]];
      }
      mesh.faces.push_back(g);
    }
    return mesh;
  }

  const std::vector<Vec3>& p_;
  const int n_;
  std::vector<Face> faces_;
  std::unordered_map<int64_t, int> owner_;  // directed edge (a, b) -> the face that has it
  int alive_ = 0;
};

// Convex hull of points_m, closed and outward-facing.
TriangleMesh ConvexHull(const std::vector<Vec3>& points_m) { return ConvexHullBuilder(points_m).Build(); }

// Closed surface through rings of equal size and winding, with fan caps on the first and last.
TriangleMesh LoftRings(const std::vector<std::vector<Vec3>>& rings_m) {
  TriangleMesh mesh;
  const int layers = static_cast<int>(rings_m.size());
  const int m = static_cast<int>(rings_m.front().size());
  for (const auto& ring : rings_m) mesh.vertices_m.insert(mesh.vertices_m.end(), ring.begin(), ring.end());
  // Cap centres: the ring means.
  const int c0 = static_cast<int>(mesh.vertices_m.size());
  for (const int l : {0, layers - 1}) {
    Vec3 c = Vec3::Zero();
    for (const Vec3& v : rings_m[l]) c += v;
    mesh.vertices_m.push_back(c / m);
  }
  for (int l = 0; l + 1 < layers; ++l) {
    for (int j = 0; j < m; ++j) {
      const int jn = (j + 1) % m;
      mesh.faces.emplace_back(l * m + j, (l + 1) * m + j, l * m + jn);
      mesh.faces.emplace_back(l * m + jn, (l + 1) * m + j, (l + 1) * m + jn);
    }
  }
  for (int j = 0; j < m; ++j) {
    const int jn = (j + 1) % m;
    mesh.faces.emplace_back(c0, j, jn);
    mesh.faces.emplace_back(c0 + 1, (layers - 1) * m + jn, (layers - 1) * m + j);
  }
  // Flip when the rings ran clockwise.
  if (MeshVolume(mesh) < 0.0) {
    for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  }
  return mesh;
}

// A solid of revolution about the axis through p0_m along axis; profile z measured from p0_m.
TriangleMesh RevolveAlong(const std::vector<ProfilePoint>& profile, const Vec3& p0_m,
                          const Vec3& axis, int segments) {
  TriangleMesh mesh;
  AppendMesh(mesh, RevolveProfile(profile, segments), FrameAlongZ(p0_m, axis));
  return mesh;
}

// A cylinder (disc, ring) p0_m -> p1_m of radius_m with its two end edges rounded by fillet_m.
TriangleMesh RoundedCylinder(const Vec3& p0_m, const Vec3& p1_m, double radius_m, double fillet_m,
                             int segments) {
  const double length_m = (p1_m - p0_m).norm();
  std::vector<ProfilePoint> profile{{0.0, 0.0}};
  for (const double phi : {0.0, kPi / 4.0, kPi / 2.0}) {
    profile.push_back({radius_m - fillet_m + fillet_m * std::sin(phi), fillet_m - fillet_m * std::cos(phi)});
  }
  for (const double phi : {kPi / 2.0, kPi / 4.0, 0.0}) {
    profile.push_back({radius_m - fillet_m + fillet_m * std::sin(phi),
                       length_m - fillet_m + fillet_m * std::cos(phi)});
  }
  profile.push_back({0.0, length_m});
  return RevolveAlong(profile, p0_m, p1_m - p0_m, segments);
}

// A disc of the plane: centre [m] and radius [m].
struct Disc2 {
  Vec2 c_m;
  double r_m;
};

// Outline of the convex hull of discs, each shrunk by inset_m, sampled in n directions (CCW).
std::vector<Vec2> DiscHullOutline(const std::vector<Disc2>& discs, double inset_m, int n) {
  std::vector<Vec2> outline;
  for (int k = 0; k < n; ++k) {
    const double theta = 2.0 * kPi * (k + 0.5) / n;
    const Vec2 u(std::cos(theta), std::sin(theta));
    const Disc2* best = &discs.front();
    for (const Disc2& d : discs) {
      if (d.c_m.dot(u) + d.r_m > best->c_m.dot(u) + best->r_m + 1e-12) best = &d;
    }
    outline.push_back(best->c_m + (best->r_m - inset_m) * u);
  }
  return outline;
}

// A plate: the disc-hull outline in frame X's (x, y) plane, from w0_m to w1_m along X's z,
// edges chamfered by chamfer_m.
TriangleMesh Plate(const std::vector<Disc2>& discs, double w0_m, double w1_m, double chamfer_m,
                   const Eigen::Isometry3d& X) {
  std::vector<std::vector<Vec3>> rings;
  const std::array<std::pair<double, double>, 4> layers{
      {{chamfer_m, w0_m}, {0.0, w0_m + chamfer_m}, {0.0, w1_m - chamfer_m}, {chamfer_m, w1_m}}};
  for (const auto& [inset_m, w_m] : layers) {
    std::vector<Vec3> ring;
    for (const Vec2& q : DiscHullOutline(discs, inset_m, kPlateSegments)) {
      ring.push_back(X * Vec3(q.x(), q.y(), w_m));
    }
    rings.push_back(std::move(ring));
  }
  return LoftRings(rings);
}

// The mirror image through the body's xz plane (y -> -y), still outward-facing.
TriangleMesh MirrorY(TriangleMesh mesh) {
  for (Vec3& v : mesh.vertices_m) v.y() = -v.y();
  for (auto& f : mesh.faces) std::swap(f[1], f[2]);
  return mesh;
}

// Two closed meshes as one part.
TriangleMesh Union(const TriangleMesh& a, const TriangleMesh& b) {
  TriangleMesh mesh = a;
  AppendMesh(mesh, b);
  return mesh;
}

// ---------------------------------------------------------------------------------------------
// Panda links (each in its DH frame; collision capsules quoted from mjcf/panda.xml).

using Parts = std::vector<RobotVisualPart>;

void Add(Parts& parts, const std::string& body, const std::string& name, TriangleMesh mesh, const Rgba& rgba) {
  parts.push_back({body, name, std::move(mesh), rgba});
}

// Link 0: base column (capsule z 0.06..0.13, r 0.06), rear cable housing (x -0.10..-0.02, r 0.045).
void AddLink0(Parts& parts) {
  const std::vector<ProfilePoint> column_profile{{0.0, 0.0},     {0.063, 0.0},   {0.066, 0.004},
                                                 {0.066, 0.012}, {0.061, 0.022}, {0.060, 0.130},
                                                 {0.058, 0.137}, {0.053, 0.141}, {0.0, 0.141}};
  Add(parts, "panda_link0", "panda_link0_shell", RevolveProfile(column_profile, kArmSegments), kPandaWhite);
  // Rear housing: a rounded block behind the column, its top edge rounded.
  std::vector<Vec3> rear_m;
  const std::vector<Disc2> footprint{{{-0.115, -0.035}, 0.010}, {{-0.115, 0.035}, 0.010},
                                     {{-0.030, -0.035}, 0.010}, {{-0.030, 0.035}, 0.010}};
  const std::vector<std::pair<double, double>> layers_m{{0.0, 0.0}, {0.0, 0.075}, {0.003, 0.083}, {0.008, 0.087}};
  for (const auto& [inset_m, z_m] : layers_m) {
    for (const Vec2& q : DiscHullOutline(footprint, inset_m, kArmSegments)) rear_m.emplace_back(q.x(), q.y(), z_m);
  }
  Add(parts, "panda_link0", "panda_link0_rear", ConvexHull(rear_m), kPandaWhite);
  // Connector panel on the rear face (plate in the yz plane, 5 mm proud).
  Eigen::Isometry3d X_panel = PlateFrameYZ();
  const std::vector<Disc2> panel{{{-0.022, 0.028}, 0.006}, {{0.022, 0.028}, 0.006},
                                 {{-0.022, 0.058}, 0.006}, {{0.022, 0.058}, 0.006}};
  Add(parts, "panda_link0", "panda_link0_panel", Plate(panel, -0.130, -0.120, 0.0015, X_panel), kPandaDark);
}

// Link 1: column below joint 2 (capsule z -0.19..-0.05, r 0.06) and the joint-1 ring.
void AddLink1(Parts& parts) {
  const std::vector<ProfilePoint> profile{{0.0, -0.186}, {0.060, -0.186}, {0.060, -0.020},
                                          {0.055, 0.000}, {0.040, 0.012}, {0.0, 0.016}};
  Add(parts, "panda_link1", "panda_link1_shell", RevolveProfile(profile, kArmSegments), kPandaWhite);
  Add(parts, "panda_link1", "panda_link1_ring",
      RoundedCylinder({0, 0, -0.1935}, {0, 0, -0.183}, 0.0615, 0.001, kArmSegments), kPandaDark);
}

// Link 2: joint-2 housing (capsule z -0.06..0.06, r 0.06) and the tube to joint 3 along -y
// (capsule y -0.05..-0.19, r 0.06): their hull, with caps on the housing's ends.
void AddLink2(Parts& parts) {
  std::vector<Vec3> points_m;
  AddRoundedCylinderPoints(points_m, {0, 0, -0.06}, {0, 0, 0.06}, 0.06, 0.008, kArmSegments);
  AddCirclePoints(points_m, {0, -0.183, 0}, Vec3::UnitY(), 0.06, kArmSegments);
  Add(parts, "panda_link2", "panda_link2_shell", ConvexHull(points_m), kPandaWhite);
  Add(parts, "panda_link2", "panda_link2_caps",
      Union(RoundedCylinder({0, 0, 0.058}, {0, 0, 0.064}, 0.045, 0.0015, kCapSegments),
            RoundedCylinder({0, 0, -0.064}, {0, 0, -0.058}, 0.045, 0.0015, kCapSegments)),
      kPandaDark);
}

// Link 3: upper-arm tube (capsule z -0.14..-0.06, r 0.06) up to the elbow housing of joint 4
// (capsule along y at x 0.0825, y -0.02..0.06, r 0.055): their hull, the joint-3 ring, a cap.
void AddLink3(Parts& parts) {
  std::vector<Vec3> points_m;
  AddCirclePoints(points_m, {0, 0, -0.131}, Vec3::UnitZ(), 0.060, kArmSegments);
  AddCirclePoints(points_m, {0, 0, -0.020}, Vec3::UnitZ(), 0.060, kArmSegments);
  AddCirclePoints(points_m, {0, 0, 0.010}, Vec3::UnitZ(), 0.050, kArmSegments);
  AddRoundedCylinderPoints(points_m, {0.0825, -0.012, 0}, {0.0825, 0.075, 0}, 0.055, 0.008, kArmSegments);
  Add(parts, "panda_link3", "panda_link3_shell", ConvexHull(points_m), kPandaWhite);
  Add(parts, "panda_link3", "panda_link3_ring",
      Union(RoundedCylinder({0, 0, -0.138}, {0, 0, -0.128}, 0.0615, 0.001, kArmSegments),
            RoundedCylinder({0.0825, 0.020, 0}, {0.0825, 0.026, 0}, 0.0565, 0.001, kArmSegments)),
      kPandaDark);
  Add(parts, "panda_link3", "panda_link3_cap",
      RoundedCylinder({0.0825, 0.073, 0}, {0.0825, 0.079, 0}, 0.042, 0.0015, kCapSegments), kPandaDark);
}

// Link 4: elbow housing of joint 4 (capsule z -0.03..0.055, r 0.055) and the shell to the forearm
// (capsule (-0.025, 0.045) -> (-0.0825, 0.06), r 0.05): their hull and a cap on the housing.
void AddLink4(Parts& parts) {
  std::vector<Vec3> points_m;
  AddRoundedCylinderPoints(points_m, {0, 0, -0.023}, {0, 0, 0.070}, 0.057, 0.008, kArmSegments);
  AddCirclePoints(points_m, {-0.0825, 0.030, 0}, Vec3::UnitY(), 0.050, kArmSegments);
  AddCirclePoints(points_m, {-0.0825, 0.076, 0}, Vec3::UnitY(), 0.050, kArmSegments);
  Add(parts, "panda_link4", "panda_link4_shell", ConvexHull(points_m), kPandaWhite);
  Add(parts, "panda_link4", "panda_link4_cap",
      RoundedCylinder({0, 0, 0.068}, {0, 0, 0.074}, 0.042, 0.0015, kCapSegments), kPandaDark);
}

// Link 5: forearm tube (capsule z -0.31..-0.13, r 0.05) and its lower lobe beside joint 6
// (capsule at y 0.075, z -0.10..-0.02, r 0.035): their hull, and the joint-5 ring.
void AddLink5(Parts& parts) {
  std::vector<Vec3> points_m;
  AddCirclePoints(points_m, {0, 0, -0.303}, Vec3::UnitZ(), 0.050, kArmSegments);
  AddCirclePoints(points_m, {0, 0, -0.130}, Vec3::UnitZ(), 0.050, kArmSegments);
  AddCirclePoints(points_m, {0, 0, -0.085}, Vec3::UnitZ(), 0.046, kArmSegments);
  AddCirclePoints(points_m, {0, 0.075, -0.100}, Vec3::UnitZ(), 0.035, kArmSegments);
  AddCirclePoints(points_m, {0, 0.075, -0.020}, Vec3::UnitZ(), 0.035, kArmSegments);
  AddCirclePoints(points_m, {0, 0.075, -0.008}, Vec3::UnitZ(), 0.028, kArmSegments);
  Add(parts, "panda_link5", "panda_link5_shell", ConvexHull(points_m), kPandaWhite);
  Add(parts, "panda_link5", "panda_link5_ring",
      RoundedCylinder({0, 0, -0.310}, {0, 0, -0.300}, 0.0515, 0.001, kArmSegments), kPandaDark);
}

// Link 6: joint-6 housing (capsule z -0.045..0.01, r 0.05) and the joint-7 housing at x 0.088
// (capsule along x at z 0.015 to x 0.088, r 0.04; joint 7 turns about -y): their hull and caps.
void AddLink6(Parts& parts) {
  std::vector<Vec3> points_m;
  AddRoundedCylinderPoints(points_m, {0, 0, -0.045}, {0, 0, 0.022}, 0.050, 0.007, kArmSegments);
  AddRoundedCylinderPoints(points_m, {0.088, -0.028, 0}, {0.088, 0.028, 0}, 0.046, 0.006, kArmSegments);
  Add(parts, "panda_link6", "panda_link6_shell", ConvexHull(points_m), kPandaWhite);
  Add(parts, "panda_link6", "panda_link6_caps",
      Union(RoundedCylinder({0, 0, 0.020}, {0, 0, 0.026}, 0.040, 0.0015, kCapSegments),
            RoundedCylinder({0.088, 0.026, 0}, {0.088, 0.031, 0}, 0.036, 0.0015, kCapSegments)),
      kPandaDark);
}

// Link 7: joint-7 housing below link 6 (capsule z 0.035..0.07, r 0.045), its ring, and the
// flange disc (ISO 9409 63 mm) ending at the flange face z = 0.107.
void AddLink7(Parts& parts) {
  const std::vector<ProfilePoint> shell{{0.0, 0.031}, {0.046, 0.031}, {0.046, 0.072},
                                        {0.043, 0.078}, {0.036, 0.081}, {0.0, 0.081}};
  Add(parts, "panda_link7", "panda_link7_shell", RevolveProfile(shell, kArmSegments), kPandaWhite);
  Add(parts, "panda_link7", "panda_link7_ring",
      RoundedCylinder({0, 0, 0.024}, {0, 0, 0.034}, 0.0465, 0.001, kArmSegments), kPandaDark);
  const std::vector<ProfilePoint> flange{{0.0, 0.079}, {0.0315, 0.079}, {0.0315, 0.1055},
                                         {0.0300, 0.107}, {0.0, 0.107}};
  Add(parts, "panda_link7", "panda_link7_flange", RevolveProfile(flange, kArmSegments), kFlangeGrey);
}

// ---------------------------------------------------------------------------------------------
// Robotiq 2F-85 (gripper frame: x pin axis, y closing axis, z approach; left finger on +y).

// Base: the flange adapter (cylinder r 0.0375, z 0..0.01), the coupling and the housing
// (cylinder r 0.035, z 0.01..0.074) that carries the four knuckle pivots.
void AddGripperBase(Parts& parts) {
  Add(parts, "gripper_base", "gripper_base_adapter",
      RoundedCylinder({0, 0, 0.0}, {0, 0, 0.010}, 0.0375, 0.001, kArmSegments), kFlangeGrey);
  const std::vector<Disc2> outline_yz{{{-0.026, 0.018}, 0.008}, {{0.026, 0.018}, 0.008},
                                      {{-0.034, 0.045}, 0.009}, {{0.034, 0.045}, 0.009},
                                      {{-0.030, 0.072}, 0.010}, {{0.030, 0.072}, 0.010}};
  Add(parts, "gripper_base", "gripper_base_housing",
      Union(RoundedCylinder({0, 0, 0.0095}, {0, 0, 0.018}, 0.0375, 0.0015, kArmSegments),
            Plate(outline_yz, -0.029, 0.029, 0.004, PlateFrameYZ())),
      kGripperDark);
}

// One finger's links for the left (+y) side, in their body frames; the right side mirrors them.
void AddFinger(Parts& parts, const std::string& side, bool mirror) {
  const auto add = [&](const std::string& body, const std::string& part, const TriangleMesh& mesh,
                       const Rgba& rgba) {
    Add(parts, "gripper_" + side + "_" + body, "gripper_" + side + "_" + body + "_" + part,
        mirror ? MirrorY(mesh) : mesh, rgba);
  };
  const Eigen::Isometry3d X = PlateFrameYZ();
  // Driver (outer knuckle): capsule (0, 0, 0) -> (0, 0.0368, 0.0137), r 0.006.
  const std::vector<Disc2> driver{{{0.0, 0.0}, 0.0085}, {{0.036798, 0.013688}, 0.0085}};
  add("driver", "knuckle", Plate(driver, -0.0095, 0.0095, 0.0015, X), kGripperDark);
  // Coupler (outer finger): capsule z 0..0.03, r 0.006.
  const std::vector<Disc2> coupler{{{0.0, 0.0}, 0.0075}, {{0.0, 0.03}, 0.0075}};
  add("coupler", "link", Plate(coupler, -0.012, 0.012, 0.0015, X), kGripperDark);
  // Spring link (inner knuckle): capsule (0, 0, 0) -> (0, 0.0368, 0.0437), r 0.009.
  const std::vector<Disc2> spring_link{{{0.0, 0.0}, 0.0105}, {{0.036798, 0.043688}, 0.0105}};
  add("spring_link", "knuckle", Plate(spring_link, -0.016, 0.016, 0.002, X), kGripperDark);
  // Follower (inner finger): knuckle pin, coupler pin at (0.0179, -0.0065), fingertip along z
  // behind the pad (capsule z 0.015..0.045, r 0.007, inner face at y = -0.007).
  const std::vector<Disc2> finger{{{0.0, 0.0}, 0.0085}, {{0.0179, -0.0065}, 0.0075},
                                  {{0.0025, 0.020}, 0.006}, {{0.0025, 0.044}, 0.006}};
  add("follower", "finger", Plate(finger, -0.011, 0.011, 0.0015, X), kGripperDark);
  const std::vector<Disc2> pad{{{-0.0051, 0.0141}, 0.0021}, {{-0.0051, 0.0449}, 0.0021}};
  add("follower", "pad", Plate(pad, -0.0105, 0.0105, 0.001, X), kPadGrey);
}

Parts BuildParts() {
  Parts parts;
  AddLink0(parts);
  AddLink1(parts);
  AddLink2(parts);
  AddLink3(parts);
  AddLink4(parts);
  AddLink5(parts);
  AddLink6(parts);
  AddLink7(parts);
  AddGripperBase(parts);
  AddFinger(parts, "left", false);
  AddFinger(parts, "right", true);
  return parts;
}

}  // namespace

const std::vector<RobotVisualPart>& RobotVisualParts() {
  static const std::vector<RobotVisualPart> parts = BuildParts();
  return parts;
}

}  // namespace twinpick::twin
