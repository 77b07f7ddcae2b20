#pragma once
// Convex pieces for the twin's contacts with a hollow object (a mug, a cup, a bowl, a ring).
//
// MuJoCo collides a mesh as its convex hull, and a mug's hull fills its cavity: a finger that
// would go inside to pinch the wall lands on the hull's lid instead. A hollow mesh therefore
// collides as pieces: the solid is voxelised (signed crossings of the mesh along z columns, so
// overlapping closed parts such as a handle stay solid), the solid voxels are grouped into cubic
// cells, and each cell's piece is the set of its voxels' outer corners (MuJoCo collides their
// hull: the solid within the cell, convexified, at most a voxel too large). Touching pieces are
// then merged while the box around the two holds no cavity voxel that their own boxes did not
// (a stave of a straight wall, a flat base), so that a vessel at rest has few contacts. "Hollow" means the
// empty voxels that have solid on both sides along at least two axes (a cavity, a handle's eye,
// a ring's hole) are more than min_cavity_fraction of the solid's voxels; a convex or only
// slightly concave mesh keeps colliding as its hull (no pieces).
#include <vector>

#include <Eigen/Core>

#include "twin/object_catalog.h"

namespace twinpick::twin {

struct HollowPieceOptions {
  double voxel_m = 0.002;              // voxel edge: the pieces' surface error is at most one
  double cell_m = 0.024;               // piece cell edge: bounds how far a piece bridges a gap
  double min_cavity_fraction = 0.10;   // cavity voxels / solid voxels above which the mesh is hollow
  double max_volume_error = 0.25;      // |voxel volume - mesh volume| / mesh volume: above, no pieces
  int max_voxels_per_axis = 300;       // larger meshes are not decomposed (no pieces)
};

struct HollowPieces {
  double cavity_fraction = 0.0;  // cavity voxels / solid voxels (0 when not measured)
  // Each piece's points in the object frame [m]; empty: the mesh collides as its hull.
  std::vector<std::vector<Eigen::Vector3d>> pieces_O_m;
};

// The pieces of `mesh` (closed, outward-facing; object frame, metres). No pieces when the mesh is
// not hollow, too large for the grid, open along some voxel column, or its voxel volume disagrees
// with its enclosed volume (an inconsistently oriented mesh).
HollowPieces DecomposeHollowMesh(const TriangleMesh& mesh, const HollowPieceOptions& options = {});

}  // namespace twinpick::twin
