#include "twin/mesh_io.h"

#include <cstdio>
#include <filesystem>

#include <assimp/Importer.hpp>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include "common/input_error.h"
#include "twin/mesh_build.h"

namespace twinpick::twin {
namespace {

// Append the triangles of node and its children, each mesh moved by the node's world transform.
void CollectNode(const aiScene& scene, const aiNode& node, const aiMatrix4x4& parent,
                 double scale, TriangleMesh& out) {
  const aiMatrix4x4 X = parent * node.mTransformation;
  for (unsigned k = 0; k < node.mNumMeshes; ++k) {
    const aiMesh& m = *scene.mMeshes[node.mMeshes[k]];
    const int offset = static_cast<int>(out.vertices_m.size());
    for (unsigned v = 0; v < m.mNumVertices; ++v) {
      const aiVector3D p = X * m.mVertices[v];
      out.vertices_m.emplace_back(scale * p.x, scale * p.y, scale * p.z);
    }
    for (unsigned f = 0; f < m.mNumFaces; ++f) {
      const aiFace& face = m.mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by the triangulator
      out.faces.emplace_back(offset + static_cast<int>(face.mIndices[0]),
                             offset + static_cast<int>(face.mIndices[1]),
                             offset + static_cast<int>(face.mIndices[2]));
    }
  }
  for (unsigned c = 0; c < node.mNumChildren; ++c) CollectNode(scene, *node.mChildren[c], X, scale, out);
}

}  // namespace

TriangleMesh ReadMeshFile(const std::string& path, double scale) {
  namespace fs = std::filesystem;
  if (!fs::is_regular_file(path)) throw InputError(path, "", "mesh file not found");
  // Drop normals, texture coordinates and colours so that joining merges by position alone.
  Assimp::Importer importer;
  importer.SetPropertyInteger(AI_CONFIG_PP_RVC_FLAGS, aiComponent_NORMALS | aiComponent_TEXCOORDS |
                                                          aiComponent_COLORS |
                                                          aiComponent_TANGENTS_AND_BITANGENTS);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_RemoveComponent | aiProcess_Triangulate | aiProcess_JoinIdenticalVertices |
                aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw InputError(path, "", std::string("cannot read mesh (OBJ, STL or PLY expected): ") +
                                   importer.GetErrorString());
  TriangleMesh mesh;
  CollectNode(*scene, *scene->mRootNode, aiMatrix4x4(), scale, mesh);
  // Join again across meshes and after scaling, then make sure something is left.
  WeldIdenticalVertices(mesh);
  if (mesh.faces.empty()) throw InputError(path, "", "mesh holds no triangles");
  return mesh;
}

std::string MeshToObjText(const TriangleMesh& mesh, const std::string& header) {
  std::string text = "# " + header + "\n";
  text.reserve(64 * (mesh.vertices_m.size() + mesh.faces.size()));
  char line[128];
  for (const auto& v : mesh.vertices_m) {
    std::snprintf(line, sizeof(line), "v %.6f %.6f %.6f\n", v.x(), v.y(), v.z());
    text += line;
  }
  for (const auto& f : mesh.faces) {
    std::snprintf(line, sizeof(line), "f %d %d %d\n", f[0] + 1, f[1] + 1, f[2] + 1);
    text += line;
  }
  return text;
}

}  // namespace twinpick::twin
