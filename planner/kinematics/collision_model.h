#pragma once
// The planner's collision model: robot capsule/sphere proxies (ArmKinematics::proxies())
// against the environment — table, rack and obstacle primitives read from the MJCF, and the
// objects as seen by the camera (points from depth + mask, downsampled) or as convex hulls —
// with FCL distance queries behind a broadphase. Signed distance, witness points and the
// normal per close pair; plus self-collision between non-adjacent links.
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <Eigen/Core>

#include "planner/kinematics/arm_kinematics.h"

namespace twinpick::planner::kinematics {

// ---- Added by the implementation: the analytic pieces, exposed for tests ----
// Signed distance between a capsule (segment a_W-b_W, radius r) and another shape, world frame:
// < 0 in penetration (then the depth of the capsule's deepest axis point, see docs/kinematics.md).
// normal_W points from the other shape to the capsule; p_capsule_W lies on the capsule surface.
struct PrimitiveDistance {
  double distance_m = 0.0;
  Eigen::Vector3d p_capsule_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_other_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
};
PrimitiveDistance CapsuleCapsuleDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double r,
                                         const Eigen::Vector3d& c_W, const Eigen::Vector3d& d_W, double r_other);
// Box: pose X_WB (centre, axes), half sizes half_m.
PrimitiveDistance CapsuleBoxDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double r,
                                     const Eigen::Isometry3d& X_WB, const Eigen::Vector3d& half_m);
// Half-space below the plane through p_W with unit normal n_W (MuJoCo planes collide as half-spaces).
PrimitiveDistance CapsuleHalfspaceDistance(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double r,
                                           const Eigen::Vector3d& p_W, const Eigen::Vector3d& n_W);
// Voxel-grid downsampling: the centroid of the points in each occupied voxel (edge voxel_m > 0;
// voxel_m == 0 keeps the points), in a deterministic order. Throws twinpick::InputError if voxel_m < 0.
std::vector<Eigen::Vector3d> VoxelDownsample(const std::vector<Eigen::Vector3d>& points_W, double voxel_m);

// One close robot-environment pair. normal_W points from the environment to the robot, so
// moving the robot point along +normal_W increases the distance: d_dot = normal_W . v_robot.
struct ProximityPair {
  int proxy = -1;        // index into ArmKinematics::proxies()
  int shape = -1;        // environment shape id
  double distance_m = 0; // signed: < 0 in penetration
  Eigen::Vector3d p_robot_W = Eigen::Vector3d::Zero();  // witness point on the proxy surface
  Eigen::Vector3d p_env_W = Eigen::Vector3d::Zero();    // witness point on the shape
  Eigen::Vector3d normal_W = Eigen::Vector3d::UnitZ();
};

struct SelfPair {
  int proxy_a = -1, proxy_b = -1;
  double distance_m = 0;
  Eigen::Vector3d p_a_W, p_b_W, normal_W;  // normal from b to a
};

class CollisionModel {
 public:
  // Static environment from m: every collision geom that belongs neither to the robot nor to a
  // scene object body "obj_<i>" (table, rack, obstacles; floor plane included).
  CollisionModel(const mjModel& m, const twin::CellIndex& idx, const ArmKinematics& kinematics);
  // Same, reading the static geoms' poses from d (any state of m with current kinematics),
  // which saves allocating an mjData.
  CollisionModel(const mjModel& m, const mjData& d, const twin::CellIndex& idx, const ArmKinematics& kinematics);
  ~CollisionModel();
  CollisionModel(CollisionModel&&) noexcept;
  CollisionModel& operator=(CollisionModel&&) noexcept;
  // A copy with its own ignore marks (the shapes' FCL geometry shared, read-only): a second thread
  // can then query with other shapes ignored at the same time.
  CollisionModel Clone() const;

  // Objects: a point cloud (world, m) downsampled to voxel_m, or a convex hull of vertices.
  // Returns the shape id.
  int AddPointCloud(const std::vector<Eigen::Vector3d>& points_W, double voxel_m, const std::string& name);
  int AddConvexHull(const std::vector<Eigen::Vector3d>& vertices_W, const std::string& name);
  // The convex hull MuJoCo already compiled for mesh geom `geom`, placed where d has it (needs
  // d's kinematics). Much cheaper than AddConvexHull, which compiles a model to get the hull.
  int AddCompiledMeshHull(const mjModel& m, const mjData& d, int geom, const std::string& name);
  // Temporarily ignore a shape for some links (e.g. the target object vs the gripper while
  // grasping); links 1..7.
  void SetIgnored(int shape, const std::vector<int>& links, bool ignored);
  int num_shapes() const;
  const std::string& shape_name(int shape) const;

  // Every robot-environment pair closer than threshold_m (distance < threshold_m).
  std::vector<ProximityPair> ClosePairs(const ArmKinematics::Frames& frames, double threshold_m) const;
  // Non-adjacent link pairs closer than threshold_m.
  std::vector<SelfPair> CloseSelfPairs(const ArmKinematics::Frames& frames, double threshold_m) const;
  // Both of the above with the proxies placed once (self may be null: environment pairs only).
  void CloseEnvAndSelfPairs(const ArmKinematics::Frames& frames, double threshold_m, std::vector<ProximityPair>* env,
                            std::vector<SelfPair>* self) const;
  // True when any pair (environment or self) is closer than margin_m.
  bool InCollision(const ArmKinematics::Frames& frames, double margin_m) const;
  // True when a capsule (segment a_W-b_W, radius; a sphere when a_W == b_W) not on the robot —
  // e.g. a carried object — comes closer than margin_m to any environment shape but skip_shape
  // (-1: none) and shapes ignored for link 7.
  bool CapsuleInCollision(const Eigen::Vector3d& a_W, const Eigen::Vector3d& b_W, double radius_m, double margin_m,
                          int skip_shape = -1) const;

  // Added: the proxy pairs CloseSelfPairs checks (non-adjacent links, not touching at the
  // ready pose), and the radius of a cloud point's sphere (half the voxel edge).
  const std::vector<std::pair<int, int>>& self_pairs() const;
  static double CloudPointRadius(double voxel_m) { return 0.5 * voxel_m; }

 private:
  CollisionModel() = default;  // Clone's
  int AddFclConvex(const std::vector<Eigen::Vector3d>& vertices_W, const std::vector<int>& faces, const std::string& name);
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace twinpick::planner::kinematics
