// Convex hulls as FCL shapes: the faces come from MuJoCo's own hull (mesh_graph), computed
// when a mesh is compiled, so no second hull code lives here.
#include "planner/kinematics/convex_hull.h"

#include <cstdio>
#include <string>

#include "twin/cell_model.h"
#include "common/input_error.h"

namespace twinpick::planner::kinematics {

std::vector<int> HullFacesFromMeshGraph(const mjModel& m, int mesh) {
  // mesh_graph: numvert, numface, vert_edgeadr[numvert], vert_globalid[numvert],
  // edge_localid[numvert + 3 numface], face_globalid[3 numface] (ids into the mesh's vertices).
  const int adr = m.mesh_graphadr[mesh];
  if (adr < 0) throw twinpick::InputError("<model>", "mesh " + std::to_string(mesh), "has no convex hull graph");
  const int* graph = m.mesh_graph + adr;
  const int numvert = graph[0], numface = graph[1];
  const int* face_globalid = graph + 2 + 3 * numvert + 3 * numface;
  std::vector<int> faces;
  faces.reserve(4 * static_cast<size_t>(numface));
  for (int f = 0; f < numface; ++f) {
    faces.push_back(3);
    for (int k = 0; k < 3; ++k) faces.push_back(face_globalid[3 * f + k]);
  }
  return faces;
}

std::vector<int> HullFaces(const std::vector<Eigen::Vector3d>& vertices, const std::string& name) {
  if (vertices.size() < 4) throw twinpick::InputError(name, "vertices", "a convex hull needs at least 4 points");
  // A one-mesh model (vertices only: MuJoCo takes their hull), compiled, its hull graph read.
  std::string xml = "<mujoco><asset><mesh name=\"hull\" vertex=\"";
  char buf[96];
  for (const Eigen::Vector3d& v : vertices) {
    std::snprintf(buf, sizeof(buf), "%.17g %.17g %.17g ", v.x(), v.y(), v.z());
    xml += buf;
  }
  xml += "\"/></asset><worldbody><geom type=\"mesh\" mesh=\"hull\"/></worldbody></mujoco>";
  twin::ModelPtr m;
  try {
    m = twin::LoadMjcfString(xml, name);
  } catch (const twinpick::InputError& e) {
    throw twinpick::InputError(name, "vertices", std::string("no convex hull (flat or degenerate?): ") + e.what());
  }
  if (m->nmesh != 1 || m->mesh_vertnum[0] != static_cast<int>(vertices.size())) {
    throw twinpick::InputError(name, "vertices", "MuJoCo changed the vertex list; hull ids would not match");
  }
  return HullFacesFromMeshGraph(*m, 0);
}

std::shared_ptr<fcl::Convexd> MakeFclConvex(const std::vector<Eigen::Vector3d>& vertices_S,
                                            const std::vector<int>& faces) {
  auto verts = std::make_shared<std::vector<fcl::Vector3d>>(vertices_S.begin(), vertices_S.end());
  auto face_list = std::make_shared<std::vector<int>>(faces);
  const int num_faces = static_cast<int>(faces.size() / 4);
  auto convex = std::make_shared<fcl::Convexd>(verts, num_faces, face_list);
  convex->computeLocalAABB();
  return convex;
}

}  // namespace twinpick::planner::kinematics
