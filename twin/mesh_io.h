#pragma once
// Mesh files: reading OBJ/STL/PLY through assimp, writing Wavefront OBJ text.
#include <string>

#include "twin/object_catalog.h"

namespace twinpick::twin {

// Read every mesh in the file (node transforms applied), triangulated, identical vertices
// joined, coordinates multiplied by scale. Throws InputError naming the file when it is
// missing, unreadable or holds no triangles.
TriangleMesh ReadMeshFile(const std::string& path, double scale = 1.0);

// Wavefront OBJ text ("v x y z" lines in metres with 6 decimals, then 1-based "f a b c").
// `header` becomes a leading comment line. Deterministic byte for byte.
std::string MeshToObjText(const TriangleMesh& mesh, const std::string& header);

}  // namespace twinpick::twin
