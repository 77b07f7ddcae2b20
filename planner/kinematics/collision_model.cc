// The planner's collision model: robot proxies against static primitives, FCL convex shapes and
// downsampled object clouds, behind AABB culling; self-collision between non-adjacent links.
#include "planner/kinematics/collision_model.h"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "planner/kinematics/convex_hull.h"
#include "twin/gripper_state.h"
#include "common/input_error.h"

namespace twinpick::planner::kinematics {
namespace {

enum class Kind { kHalfspace, kBox, kCapsule, kFcl, kCloud };

// A downsampled point cloud: the tree of median splits that groups its points into leaves of
// nearby points, each node with the box of its points inflated by the point radius.
struct Cloud {
  struct Node {
    Eigen::Vector3d lo, hi;
    int left = -1, right = -1;  // child nodes; -1, -1: a leaf
    int begin = 0, end = 0;     // a leaf's points [begin, end)
    bool IsLeaf() const { return left < 0; }
  };
  std::vector<Eigen::Vector3d> points_W;
  std::vector<Node> nodes;  // nodes[0] is the root (empty cloud: no nodes)
  double radius_m = 0.0;
};

// One environment shape in the world frame, with its AABB (a half-space has an unbounded one).
struct Shape {
  Kind kind = Kind::kBox;
  std::string name;
  Eigen::Isometry3d X_WS = Eigen::Isometry3d::Identity();
  Eigen::Vector3d half_m = Eigen::Vector3d::Zero();  // box half sizes
  Eigen::Vector3d a_W = Eigen::Vector3d::Zero(), b_W = Eigen::Vector3d::Zero();  // capsule/sphere axis
  double radius_m = 0.0;
  Eigen::Vector3d lo_W = Eigen::Vector3d::Constant(-INFINITY), hi_W = Eigen::Vector3d::Constant(INFINITY);
  std::shared_ptr<fcl::CollisionGeometryd> geom;  // kFcl
  Cloud cloud;                                     // kCloud
  unsigned ignored_links = 0;                      // bit l: ignored for link l
};

// A proxy placed in the world for one configuration.
struct ProxyW {
  Eigen::Vector3d a, b, lo, hi;
  double r;
  int link;
};

constexpr int kLeafSize = 16;

bool Overlap(const Eigen::Vector3d& lo1, const Eigen::Vector3d& hi1, const Eigen::Vector3d& lo2,
             const Eigen::Vector3d& hi2, double inflate) {
  return (lo1.array() - inflate <= hi2.array()).all() && (lo2.array() <= hi1.array() + inflate).all();
}

// Group points [begin, end) into leaves by recursive median splits along the longest extent;
// returns the subtree's node index (leaves come left to right in point order).
int BuildLeaves(std::vector<Eigen::Vector3d>& pts, int begin, int end, double radius, Cloud* cloud) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
  for (int i = begin; i < end; ++i) {
    lo = lo.cwiseMin(pts[i]);
    hi = hi.cwiseMax(pts[i]);
  }
  const int node = static_cast<int>(cloud->nodes.size());
  cloud->nodes.push_back({lo.array() - radius, hi.array() + radius});
  if (end - begin <= kLeafSize) {
    cloud->nodes[node].begin = begin;
    cloud->nodes[node].end = end;
    return node;
  }
  int axis = 0;
  (hi - lo).maxCoeff(&axis);
  const int mid = (begin + end) / 2;
  std::nth_element(pts.begin() + begin, pts.begin() + mid, pts.begin() + end,
                   [axis](const Eigen::Vector3d& p, const Eigen::Vector3d& q) { return p[axis] < q[axis]; });
  const int left = BuildLeaves(pts, begin, mid, radius, cloud);
  const int right = BuildLeaves(pts, mid, end, radius, cloud);
  cloud->nodes[node].left = left;
  cloud->nodes[node].right = right;
  return node;
}

// Capsule-vs-cloud: the closest point sphere, if any is closer than threshold.
bool CloudDistance(const Cloud& c, const ProxyW& p, double threshold, PrimitiveDistance* best) {
  const Eigen::Vector3d d = p.b - p.a;
  const double dd = d.squaredNorm();
  const double reach = threshold + p.r + c.radius_m;
  double best2 = reach * reach;
  int best_i = -1;
  Eigen::Vector3d best_c;
  // The leaves whose boxes overlap the proxy's, found down the tree left to right (the leaves'
  // order: the same closest point, ties included, as a scan of every leaf).
  int stack[64];
  int top = 0;
  if (!c.nodes.empty()) stack[top++] = 0;
  while (top > 0) {
    const Cloud::Node& node = c.nodes[stack[--top]];
    if (!Overlap(p.lo, p.hi, node.lo, node.hi, threshold)) continue;
    if (!node.IsLeaf()) {
      stack[top++] = node.right;  // popped after the left subtree
      stack[top++] = node.left;
      continue;
    }
    const Cloud::Node& leaf = node;
    // A leaf whose points' box is farther from the segment's box than the best so far cannot
    // improve it (the bound is lowered by 1e-9 of itself and 1e-18 m^2 against rounding).
    double gap2 = 0.0;
    for (int a = 0; a < 3; ++a) {
      const double gap = std::max({0.0, (leaf.lo[a] + c.radius_m) - (p.hi[a] - p.r), (p.lo[a] + p.r) - (leaf.hi[a] - c.radius_m)});
      gap2 += gap * gap;
    }
    if (gap2 * (1.0 - 1e-9) - 1e-18 >= best2) continue;
    for (int i = leaf.begin; i < leaf.end; ++i) {
      const Eigen::Vector3d& x = c.points_W[i];
      const double t = dd > 0.0 ? std::clamp((x - p.a).dot(d) / dd, 0.0, 1.0) : 0.0;
      const Eigen::Vector3d q = p.a + t * d;
      const double l2 = (q - x).squaredNorm();
      if (l2 < best2) {
        best2 = l2;
        best_i = i;
        best_c = q;
      }
    }
  }
  if (best_i < 0) return false;
  const Eigen::Vector3d& x = c.points_W[best_i];
  const double len = std::sqrt(best2);
  best->normal_W = len > 1e-12 ? Eigen::Vector3d((best_c - x) / len) : Eigen::Vector3d::UnitZ();
  best->distance_m = len - p.r - c.radius_m;
  best->p_capsule_W = best_c - p.r * best->normal_W;
  best->p_other_W = x + c.radius_m * best->normal_W;
  return best->distance_m < threshold;
}

// Radius of a proxy's core (its segment) for the in-contact distance [m].
constexpr double kCoreRadius_m = 1e-6;

// FCL geometry of a proxy in its canonical frame (capsule along z, centred) and its pose.
Eigen::Isometry3d CapsuleFrame(const Eigen::Vector3d& a, const Eigen::Vector3d& b) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = 0.5 * (a + b);
  const Eigen::Vector3d axis = b - a;
  if (axis.norm() > 1e-12) X.linear() = Eigen::Quaterniond::FromTwoVectors(Eigen::Vector3d::UnitZ(), axis).toRotationMatrix();
  return X;
}

// Fallback normal from the shape to the proxy: from the shape's origin to the proxy's centre.
Eigen::Vector3d CentreOffsetNormal(const ProxyW& p, const Shape& s) {
  const Eigen::Vector3d c = 0.5 * (p.a + p.b) - s.X_WS.translation();
  return c.norm() > 1e-12 ? c.normalized() : Eigen::Vector3d::UnitZ();
}

// Robot proxy vs an FCL shape: the separation from FCL's own GJK (tight tolerance: the witness
// points give the normal). In contact, the proxy's core (its segment, a capsule of radius ~0)
// against the shape: a capsule is its segment swept by the radius, so while the segment is
// outside the shape the signed distance is d(segment) - r, exact, with the same witness
// direction. libccd's EPA is never called: on some penetrating convex pairs Debian's FCL aborts
// in an assertion there (gjk_libccd-inl.h ComputeVisiblePatch, seen in the oracle's IK and PRM).
// A core inside the shape (penetrated by more than r) reports -r along the centre offset.
bool FclDistance(const fcl::CollisionGeometryd& proxy_geom, const fcl::CollisionGeometryd& proxy_core,
                 const ProxyW& p, const Shape& s, double threshold, PrimitiveDistance* out) {
  const fcl::Transform3d X_WP = CapsuleFrame(p.a, p.b);
  fcl::DistanceRequestd request;
  request.enable_nearest_points = true;
  request.gjk_solver_type = fcl::GST_INDEP;
  request.distance_tolerance = 1e-10;  // the default 1e-6 leaves the witness points (the normal) coarse
  fcl::DistanceResultd result;
  fcl::distance(&proxy_geom, X_WP, s.geom.get(), s.X_WS, request, result);
  if (result.min_distance <= 1e-7) {
    fcl::DistanceResultd core;
    fcl::distance(&proxy_core, X_WP, s.geom.get(), s.X_WS, request, core);
    if (core.min_distance > 1e-7) {
      // The segment is outside: shift its witness point by r toward the shape.
      const Eigen::Vector3d n = (core.nearest_points[0] - core.nearest_points[1]).normalized();
      out->distance_m = core.min_distance - p.r;
      out->p_other_W = core.nearest_points[1];
      out->p_capsule_W = core.nearest_points[0] - p.r * n;
      out->normal_W = n;
    } else {
      out->distance_m = -p.r;
      out->p_capsule_W = out->p_other_W = 0.5 * (p.a + p.b);
      out->normal_W = CentreOffsetNormal(p, s);
    }
    return out->distance_m < threshold;
  }
  out->distance_m = result.min_distance;
  out->p_capsule_W = result.nearest_points[0];
  out->p_other_W = result.nearest_points[1];
  // Normal from the shape to the robot: along the witness points (reversed in penetration).
  Eigen::Vector3d n = out->p_capsule_W - out->p_other_W;
  if (result.min_distance < 0) n = -n;
  if (n.norm() > 1e-9) {
    out->normal_W = n.normalized();
  } else {
    out->normal_W = CentreOffsetNormal(p, s);
  }
  return out->distance_m < threshold;
}

}  // namespace

struct CollisionModel::Impl {
  std::vector<CapsuleProxy> proxies;
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> proxy_geoms;  // per proxy, canonical frame
  std::vector<std::shared_ptr<fcl::CollisionGeometryd>> proxy_cores;  // its segment (radius ~0)
  std::vector<Shape> shapes;
  std::vector<std::pair<int, int>> self_pairs;

  // Proxies at the configuration of `frames`, with their world AABBs.
  void Place(const ArmKinematics::Frames& frames, std::vector<ProxyW>* out) const {
    out->resize(proxies.size());
    for (size_t i = 0; i < proxies.size(); ++i) {
      const CapsuleProxy& c = proxies[i];
      ProxyW& p = (*out)[i];
      const Eigen::Isometry3d& X = frames.X_WL[c.link];
      p.a = X * c.a_L;
      p.b = X * c.b_L;
      p.r = c.radius_m;
      p.link = c.link;
      p.lo = p.a.cwiseMin(p.b).array() - p.r;
      p.hi = p.a.cwiseMax(p.b).array() + p.r;
    }
  }

  // Signed distance of proxy i to shape s when it may be below threshold (false: culled/far).
  bool Distance(int i, const ProxyW& p, const Shape& s, double threshold, PrimitiveDistance* out) const {
    if (!Overlap(p.lo, p.hi, s.lo_W, s.hi_W, threshold)) return false;
    switch (s.kind) {
      case Kind::kHalfspace:
        *out = CapsuleHalfspaceDistance(p.a, p.b, p.r, s.X_WS.translation(), s.X_WS.linear().col(2));
        return out->distance_m < threshold;
      case Kind::kBox:
        *out = CapsuleBoxDistance(p.a, p.b, p.r, s.X_WS, s.half_m);
        return out->distance_m < threshold;
      case Kind::kCapsule:
        *out = CapsuleCapsuleDistance(p.a, p.b, p.r, s.a_W, s.b_W, s.radius_m);
        return out->distance_m < threshold;
      case Kind::kFcl:
        return FclDistance(*proxy_geoms[i], *proxy_cores[i], p, s, threshold, out);
      case Kind::kCloud:
        return CloudDistance(s.cloud, p, threshold, out);
    }
    return false;
  }

  // Visit every robot-environment pair below threshold; stop when f returns true.
  template <class F>
  void ForEachEnvPair(const std::vector<ProxyW>& P, double threshold, F&& f) const {
    PrimitiveDistance r;
    for (size_t s = 0; s < shapes.size(); ++s) {
      const Shape& shape = shapes[s];
      for (size_t i = 0; i < P.size(); ++i) {
        // The fixed base (link 0) never moves: its contact with the table is by construction.
        if (P[i].link == 0 || (shape.ignored_links >> P[i].link) & 1u) continue;
        if (Distance(static_cast<int>(i), P[i], shape, threshold, &r) && f(static_cast<int>(i), static_cast<int>(s), r)) return;
      }
    }
  }

  // Visit every self pair below threshold; stop when f returns true.
  template <class F>
  void ForEachSelfPair(const std::vector<ProxyW>& P, double threshold, F&& f) const {
    for (const auto& [i, j] : self_pairs) {
      const ProxyW &a = P[i], &b = P[j];
      if (!Overlap(a.lo, a.hi, b.lo, b.hi, threshold)) continue;
      const PrimitiveDistance r = CapsuleCapsuleDistance(a.a, a.b, a.r, b.a, b.b, b.r);
      if (r.distance_m < threshold && f(i, j, r)) return;
    }
  }

  // Appends every environment / self pair below threshold.
  void CollectEnvPairs(const std::vector<ProxyW>& P, double threshold, std::vector<ProximityPair>* out) const {
    ForEachEnvPair(P, threshold, [out](int i, int s, const PrimitiveDistance& r) {
      out->push_back({i, s, r.distance_m, r.p_capsule_W, r.p_other_W, r.normal_W});
      return false;
    });
  }
  void CollectSelfPairs(const std::vector<ProxyW>& P, double threshold, std::vector<SelfPair>* out) const {
    ForEachSelfPair(P, threshold, [out](int i, int j, const PrimitiveDistance& r) {
      out->push_back({i, j, r.distance_m, r.p_capsule_W, r.p_other_W, r.normal_W});
      return false;
    });
  }

  void AddFromGeom(const mjModel& m, const mjData& d, int g);
};

void CollisionModel::Impl::AddFromGeom(const mjModel& m, const mjData& d, int g) {
  Shape s;
  const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
  s.name = name ? name : "geom_" + std::to_string(g);
  s.X_WS.translation() = Eigen::Vector3d(d.geom_xpos[3 * g], d.geom_xpos[3 * g + 1], d.geom_xpos[3 * g + 2]);
  s.X_WS.linear() = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.geom_xmat + 9 * g);
  const mjtNum* size = m.geom_size + 3 * g;
  const Eigen::Vector3d c = s.X_WS.translation(), z = s.X_WS.linear().col(2);
  const Eigen::Vector3d rbound = Eigen::Vector3d::Constant(m.geom_rbound[g]);
  switch (m.geom_type[g]) {
    case mjGEOM_PLANE:  // collides as the half-space below its z axis
      s.kind = Kind::kHalfspace;
      break;
    case mjGEOM_BOX:
      s.kind = Kind::kBox;
      s.half_m = Eigen::Vector3d(size[0], size[1], size[2]);
      s.lo_W = c - s.X_WS.linear().cwiseAbs() * s.half_m;
      s.hi_W = c + s.X_WS.linear().cwiseAbs() * s.half_m;
      break;
    case mjGEOM_SPHERE:
    case mjGEOM_CAPSULE:
      s.kind = Kind::kCapsule;
      s.radius_m = size[0];
      s.a_W = s.b_W = c;
      if (m.geom_type[g] == mjGEOM_CAPSULE) {
        s.a_W = c - size[1] * z;
        s.b_W = c + size[1] * z;
      }
      s.lo_W = s.a_W.cwiseMin(s.b_W).array() - s.radius_m;
      s.hi_W = s.a_W.cwiseMax(s.b_W).array() + s.radius_m;
      break;
    case mjGEOM_CYLINDER:
      s.kind = Kind::kFcl;
      s.geom = std::make_shared<fcl::Cylinderd>(size[0], 2 * size[1]);
      s.lo_W = c - rbound;
      s.hi_W = c + rbound;
      break;
    case mjGEOM_ELLIPSOID:
      s.kind = Kind::kFcl;
      s.geom = std::make_shared<fcl::Ellipsoidd>(size[0], size[1], size[2]);
      s.lo_W = c - rbound;
      s.hi_W = c + rbound;
      break;
    case mjGEOM_MESH: {
      // MuJoCo collides a mesh as its convex hull: the same hull, as an FCL convex shape.
      const int mesh = m.geom_dataid[g];
      std::vector<Eigen::Vector3d> v_S;
      s.lo_W = Eigen::Vector3d::Constant(INFINITY);
      s.hi_W = Eigen::Vector3d::Constant(-INFINITY);
      for (int k = 0; k < m.mesh_vertnum[mesh]; ++k) {
        const float* p = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + k);
        v_S.emplace_back(p[0], p[1], p[2]);
        s.lo_W = s.lo_W.cwiseMin(s.X_WS * v_S.back());
        s.hi_W = s.hi_W.cwiseMax(s.X_WS * v_S.back());
      }
      s.kind = Kind::kFcl;
      s.geom = MakeFclConvex(v_S, HullFacesFromMeshGraph(m, mesh));
      break;
    }
    default:
      return;  // height fields: not in the cell (documented)
  }
  shapes.push_back(std::move(s));
}

namespace {
// A state of m with its kinematics computed (static geoms at their poses).
twin::DataPtr KinematicsData(const mjModel& m) {
  twin::DataPtr d = twin::MakeData(m);
  mj_kinematics(&m, d.get());
  return d;
}
}  // namespace

CollisionModel::CollisionModel(const mjModel& m, const twin::CellIndex& idx, const ArmKinematics& kinematics)
    : CollisionModel(m, *KinematicsData(m), idx, kinematics) {}

CollisionModel::CollisionModel(const mjModel& m, const mjData& d, const twin::CellIndex& idx,
                               const ArmKinematics& kinematics)
    : impl_(std::make_unique<Impl>()) {
  // Robot proxies and their FCL shapes (for the convex-shape path).
  impl_->proxies = kinematics.proxies();
  for (const CapsuleProxy& p : impl_->proxies) {
    const double len = (p.b_L - p.a_L).norm();
    if (len > 1e-12) {
      impl_->proxy_geoms.push_back(std::make_shared<fcl::Capsuled>(p.radius_m, len));
      impl_->proxy_cores.push_back(std::make_shared<fcl::Capsuled>(kCoreRadius_m, len));
    } else {
      impl_->proxy_geoms.push_back(std::make_shared<fcl::Sphered>(p.radius_m));
      impl_->proxy_cores.push_back(std::make_shared<fcl::Sphered>(kCoreRadius_m));
    }
  }
  // Static environment: collision geoms neither on the robot nor on an "obj_<i>" body, at qpos0.
  for (int g = 0; g < m.ngeom; ++g) {
    const int body = m.geom_bodyid[g];
    if ((m.geom_contype[g] | m.geom_conaffinity[g]) == 0 || idx.IsRobotBody(m, body)) continue;
    const char* root = mj_id2name(&m, mjOBJ_BODY, m.body_rootid[body]);
    const char* own = mj_id2name(&m, mjOBJ_BODY, body);
    if ((root && std::strncmp(root, "obj_", 4) == 0) || (own && std::strncmp(own, "obj_", 4) == 0)) continue;
    impl_->AddFromGeom(m, d, g);
  }
  // Self pairs: proxies on links at least two apart, unless already touching at the ready pose.
  Vector7d q_ready;
  for (int j = 0; j < 7; ++j) q_ready[j] = twin::kReadyPoseRad[j];
  ArmKinematics::Frames frames;
  kinematics.ComputeFrames(q_ready, &frames);
  std::vector<ProxyW> P;
  impl_->Place(frames, &P);
  for (size_t i = 0; i < P.size(); ++i) {
    for (size_t j = i + 1; j < P.size(); ++j) {
      if (std::abs(P[i].link - P[j].link) <= 1) continue;
      if (CapsuleCapsuleDistance(P[i].a, P[i].b, P[i].r, P[j].a, P[j].b, P[j].r).distance_m <= 0.0) continue;
      impl_->self_pairs.emplace_back(static_cast<int>(i), static_cast<int>(j));
    }
  }
}

CollisionModel::~CollisionModel() = default;
CollisionModel::CollisionModel(CollisionModel&&) noexcept = default;
CollisionModel& CollisionModel::operator=(CollisionModel&&) noexcept = default;

CollisionModel CollisionModel::Clone() const {
  CollisionModel copy;
  copy.impl_ = std::make_unique<Impl>(*impl_);
  return copy;
}

int CollisionModel::AddPointCloud(const std::vector<Eigen::Vector3d>& points_W, double voxel_m, const std::string& name) {
  Shape s;
  s.kind = Kind::kCloud;
  s.name = name;
  s.cloud.points_W = VoxelDownsample(points_W, voxel_m);
  s.cloud.radius_m = CloudPointRadius(voxel_m);
  // Leaves of nearby points; the cloud's box is the root's (an empty box for no points).
  s.lo_W = Eigen::Vector3d::Constant(INFINITY);
  s.hi_W = Eigen::Vector3d::Constant(-INFINITY);
  if (!s.cloud.points_W.empty()) {
    BuildLeaves(s.cloud.points_W, 0, static_cast<int>(s.cloud.points_W.size()), s.cloud.radius_m, &s.cloud);
    s.lo_W = s.cloud.nodes[0].lo;
    s.hi_W = s.cloud.nodes[0].hi;
  }
  impl_->shapes.push_back(std::move(s));
  return num_shapes() - 1;
}

int CollisionModel::AddConvexHull(const std::vector<Eigen::Vector3d>& vertices_W, const std::string& name) {
  for (const Eigen::Vector3d& v : vertices_W) {
    if (!v.allFinite()) throw twinpick::InputError(name, "vertices", "must be finite");
  }
  return AddFclConvex(vertices_W, HullFaces(vertices_W, name), name);
}

int CollisionModel::AddFclConvex(const std::vector<Eigen::Vector3d>& vertices_W, const std::vector<int>& faces,
                                 const std::string& name) {
  // An FCL convex shape and its world bounding box for the broadphase.
  Shape s;
  s.kind = Kind::kFcl;
  s.name = name;
  s.geom = MakeFclConvex(vertices_W, faces);
  s.lo_W = Eigen::Vector3d::Constant(INFINITY);
  s.hi_W = Eigen::Vector3d::Constant(-INFINITY);
  for (const Eigen::Vector3d& v : vertices_W) {
    s.lo_W = s.lo_W.cwiseMin(v);
    s.hi_W = s.hi_W.cwiseMax(v);
  }
  impl_->shapes.push_back(std::move(s));
  return num_shapes() - 1;
}

int CollisionModel::AddCompiledMeshHull(const mjModel& m, const mjData& d, int geom, const std::string& name) {
  if (geom < 0 || geom >= m.ngeom || m.geom_type[geom] != mjGEOM_MESH)
    throw twinpick::InputError(name, "geom", "must be a mesh geom of the model, got " + std::to_string(geom));
  // Mesh vertices (MuJoCo's mesh frame = the geom frame) placed in the world.
  const int mesh = m.geom_dataid[geom];
  const Eigen::Vector3d p(d.geom_xpos[3 * geom], d.geom_xpos[3 * geom + 1], d.geom_xpos[3 * geom + 2]);
  const Eigen::Matrix3d R = Eigen::Map<const Eigen::Matrix<double, 3, 3, Eigen::RowMajor>>(d.geom_xmat + 9 * geom);
  std::vector<Eigen::Vector3d> vertices_W(static_cast<size_t>(m.mesh_vertnum[mesh]));
  for (int v = 0; v < m.mesh_vertnum[mesh]; ++v) {
    const float* x = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + v);
    vertices_W[static_cast<size_t>(v)] = p + R * Eigen::Vector3d(x[0], x[1], x[2]);
  }
  return AddFclConvex(vertices_W, HullFacesFromMeshGraph(m, mesh), name);
}

void CollisionModel::SetIgnored(int shape, const std::vector<int>& links, bool ignored) {
  if (shape < 0 || shape >= num_shapes()) {
    throw twinpick::InputError("SetIgnored", "shape", "must be 0.." + std::to_string(num_shapes() - 1) + ", got " + std::to_string(shape));
  }
  for (int l : links) {
    if (l < 1 || l > 7) throw twinpick::InputError("SetIgnored", "links", "must be 1..7, got " + std::to_string(l));
  }
  for (int l : links) {
    if (ignored) {
      impl_->shapes[shape].ignored_links |= 1u << l;
    } else {
      impl_->shapes[shape].ignored_links &= ~(1u << l);
    }
  }
}

int CollisionModel::num_shapes() const { return static_cast<int>(impl_->shapes.size()); }

const std::string& CollisionModel::shape_name(int shape) const {
  if (shape < 0 || shape >= num_shapes()) {
    throw twinpick::InputError("shape_name", "shape", "must be 0.." + std::to_string(num_shapes() - 1) + ", got " + std::to_string(shape));
  }
  return impl_->shapes[shape].name;
}

const std::vector<std::pair<int, int>>& CollisionModel::self_pairs() const { return impl_->self_pairs; }

std::vector<ProximityPair> CollisionModel::ClosePairs(const ArmKinematics::Frames& frames, double threshold_m) const {
  std::vector<ProximityPair> out;
  CloseEnvAndSelfPairs(frames, threshold_m, &out, nullptr);
  return out;
}

std::vector<SelfPair> CollisionModel::CloseSelfPairs(const ArmKinematics::Frames& frames, double threshold_m) const {
  std::vector<ProxyW> P;
  impl_->Place(frames, &P);
  std::vector<SelfPair> out;
  impl_->CollectSelfPairs(P, threshold_m, &out);
  return out;
}

void CollisionModel::CloseEnvAndSelfPairs(const ArmKinematics::Frames& frames, double threshold_m,
                                          std::vector<ProximityPair>* env, std::vector<SelfPair>* self) const {
  std::vector<ProxyW> P;
  impl_->Place(frames, &P);
  env->clear();
  impl_->CollectEnvPairs(P, threshold_m, env);
  if (self == nullptr) return;
  self->clear();
  impl_->CollectSelfPairs(P, threshold_m, self);
}

bool CollisionModel::InCollision(const ArmKinematics::Frames& frames, double margin_m) const {
  std::vector<ProxyW> P;
  impl_->Place(frames, &P);
  bool hit = false;
  const auto stop = [&hit](int, int, const PrimitiveDistance&) { return hit = true; };
  impl_->ForEachEnvPair(P, margin_m, stop);
  if (!hit) impl_->ForEachSelfPair(P, margin_m, stop);
  return hit;
}

bool CollisionModel::CapsuleInCollision(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m,
                                        double margin_m, int skip_shape) const {
  // The capsule as a link-7 proxy without an FCL geometry: FCL shapes get a sphere-swept test
  // through their bounding box, every other kind its exact primitive distance.
  ProxyW p;
  p.a = a_W;
  p.b = b_W;
  p.r = radius_m;
  p.link = 7;
  p.lo = a_W.cwiseMin(b_W).array() - radius_m;
  p.hi = a_W.cwiseMax(b_W).array() + radius_m;
  PrimitiveDistance r;
  for (size_t s = 0; s < impl_->shapes.size(); ++s) {
    const Shape& shape = impl_->shapes[s];
    if (static_cast<int>(s) == skip_shape || ((shape.ignored_links >> 7) & 1u)) continue;
    if (shape.kind == Kind::kFcl) {
      if (Overlap(p.lo, p.hi, shape.lo_W, shape.hi_W, margin_m)) return true;
      continue;
    }
    if (impl_->Distance(-1, p, shape, margin_m, &r)) return true;
  }
  return false;
}

}  // namespace twinpick::planner::kinematics
