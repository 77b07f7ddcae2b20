#pragma once
// The MJCF text of a scene's objects and obstacles when the meshes are already in memory
// (GenerateScene compiles many candidate scenes from the same few meshes).
#include <string>
#include <vector>

#include "twin/object_catalog.h"
#include "twin/scene.h"

namespace twinpick::twin {

// <mesh name="name" vertex="..." face="..."/> with inline vertices (9 significant digits).
std::string MeshAssetXml(const std::string& name, const TriangleMesh& mesh);

// meshes_O[i]: object i's mesh in its object frame [m] (scale applied). Bodies carry the
// object poses, so the free joints' qpos0 are the scene poses.
std::string SceneToMjcfWithMeshes(const Scene& scene, const std::vector<TriangleMesh>& meshes_O);

// Load every object's mesh of the scene (LoadObjectMesh), in object order.
std::vector<TriangleMesh> LoadSceneMeshes(const Scene& scene);

// The cell with the scene's objects and obstacles, compiled from in-memory meshes.
ModelPtr LoadSceneModelWithMeshes(const Scene& scene, const std::vector<TriangleMesh>& meshes_O,
                                  const std::string& mjcf_dir);

}  // namespace twinpick::twin
