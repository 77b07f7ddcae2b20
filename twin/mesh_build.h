#pragma once
// Building closed triangle meshes from simple primitives (surfaces of revolution, prisms,
// swept tubes), and the checks that keep them watertight and outward-facing.
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "twin/object_catalog.h"

namespace twinpick::twin {

// One point of a revolution profile: radius r [m] and height z [m] in the object frame.
struct ProfilePoint {
  double r_m = 0.0;
  double z_m = 0.0;
};

// Surface of revolution about +Z. The profile runs from a pole on the axis (r = 0, usually
// the base centre) counter-clockwise in the (r, z) half plane to another pole (r = 0); an
// open vessel runs outer wall up, over the rim and down the inner wall. `segments` >= 3.
TriangleMesh RevolveProfile(const std::vector<ProfilePoint>& profile, int segments);

// A star-shaped polygon in XY (counter-clockwise, star centre at its vertex mean) extruded
// from z0_m to z1_m in `layers` equal bands (>= 1), with fan caps.
TriangleMesh ExtrudePolygon(const std::vector<Eigen::Vector2d>& polygon_ccw, double z0_m,
                            double z1_m, int layers = 1);

// The same with the fan centre given: any point from which the whole polygon is visible
// (L- and T-shaped outlines, whose vertex mean lies outside them).
TriangleMesh ExtrudePolygonFrom(const std::vector<Eigen::Vector2d>& polygon_ccw,
                                const Eigen::Vector2d& fan_centre, double z0_m, double z1_m,
                                int layers = 1);

// A circular tube of radius_m swept along an open polyline lying in the XZ plane, ends capped.
TriangleMesh SweepTubeXZ(const std::vector<Eigen::Vector3d>& path_m, double radius_m,
                         int segments);

// Append `part`, transformed by X, to `into` (a second closed component).
void AppendMesh(TriangleMesh& into, const TriangleMesh& part,
                const Eigen::Isometry3d& X = Eigen::Isometry3d::Identity());

// Enclosed volume [m^3] by the divergence theorem; positive for outward-facing closed meshes.
double MeshVolume(const TriangleMesh& mesh);

// Axis-aligned bounds of the vertices [m].
Eigen::AlignedBox3d MeshBounds(const TriangleMesh& mesh);

// True when every directed edge appears exactly once and its reverse exactly once (closed,
// consistently oriented, no degenerate faces).
bool IsClosedOriented(const TriangleMesh& mesh);

// Merge vertices with bit-identical coordinates and drop faces that become degenerate.
void WeldIdenticalVertices(TriangleMesh& mesh);

}  // namespace twinpick::twin
