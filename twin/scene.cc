#include "twin/scene.h"

#include <cstdio>
#include <string>

#include "twin/cell_model.h"
#include "twin/cell_names.h"
#include "twin/hollow_pieces.h"
#include "twin/scene_mjcf.h"

namespace twinpick::twin {
namespace {

// Distinct, saturated object colours (RGB), cycled by object index.
constexpr double kPalette[][3] = {{0.90, 0.25, 0.20}, {0.20, 0.65, 0.30}, {0.95, 0.75, 0.15},
                                  {0.55, 0.30, 0.80}, {0.10, 0.70, 0.80}, {0.95, 0.50, 0.10},
                                  {0.85, 0.35, 0.60}, {0.50, 0.75, 0.20}};
constexpr int kPaletteSize = sizeof(kPalette) / sizeof(kPalette[0]);

std::string Num(double x) {
  char buf[40];
  std::snprintf(buf, sizeof(buf), "%.17g", x);
  return buf;
}

std::string Vec(std::initializer_list<double> xs) {
  std::string s;
  for (double x : xs) s += (s.empty() ? "" : " ") + Num(x);
  return s;
}


// A mesh geom that collides with nothing (contype 0, an affinity bit no geom's contype has:
// the cell uses 1 and the gripper 2) yet counts as non-visual, so MuJoCo still compiles the
// convex hull that the oracle's and the validator's worlds read.
constexpr const char* kNeverCollides = " contype=\"0\" conaffinity=\"4\"";
// A hollow object's mesh: its hull collides with the cell, the arm and the other objects (a bit,
// 8, of its own so that it misses the never-colliding meshes above) but not with the gripper,
// whose pads meet the hollow pieces instead (they collide with the gripper alone: contype 2).
constexpr const char* kHullNotGripper = " contype=\"8\" conaffinity=\"9\"";
constexpr const char* kGripperOnly = " contype=\"0\" conaffinity=\"2\"";

}  // namespace

std::vector<TriangleMesh> LoadSceneMeshes(const Scene& scene) {
  std::vector<TriangleMesh> meshes;
  for (const auto& o : scene.objects) meshes.push_back(LoadObjectMesh(o.descriptor));
  return meshes;
}

namespace {

// The vertex attribute's list: x y z per point, 9 significant digits.
std::string VertexList(const std::vector<Eigen::Vector3d>& points_m) {
  std::string list;
  char buf[96];
  for (size_t i = 0; i < points_m.size(); ++i) {
    const Eigen::Vector3d& v = points_m[i];
    std::snprintf(buf, sizeof(buf), "%s%.9g %.9g %.9g", i ? " " : "", v.x(), v.y(), v.z());
    list += buf;
  }
  return list;
}

// <mesh> of points only: MuJoCo makes it their convex hull.
std::string PointMeshAssetXml(const std::string& name, const std::vector<Eigen::Vector3d>& points_m) {
  return "    <mesh name=\"" + name + "\" vertex=\"" + VertexList(points_m) + "\"/>\n";
}

}  // namespace

// <mesh> with inline vertices and faces.
std::string MeshAssetXml(const std::string& name, const TriangleMesh& mesh) {
  std::string xml = "    <mesh name=\"" + name + "\" vertex=\"" + VertexList(mesh.vertices_m) + "\" face=\"";
  char buf[96];
  for (size_t i = 0; i < mesh.faces.size(); ++i) {
    const auto& f = mesh.faces[i];
    std::snprintf(buf, sizeof(buf), "%s%d %d %d", i ? " " : "", f[0], f[1], f[2]);
    xml += buf;
  }
  return xml + "\"/>\n";
}

std::string SceneToMjcfWithMeshes(const Scene& scene, const std::vector<TriangleMesh>& meshes_O) {
  std::string assets = "  <asset>\n", bodies = "  <worldbody>\n";
  // Objects: one free body with one mesh geom each, placed at its scene pose.
  for (size_t i = 0; i < scene.objects.size(); ++i) {
    const SceneObject& o = scene.objects[i];
    const std::string body = names::kObjectBodyPrefix + std::to_string(i);
    assets += MeshAssetXml(body + "_mesh", meshes_O.at(i));
    const auto& c = kPalette[i % kPaletteSize];
    const Eigen::Quaterniond& q = o.R_WO;
    const std::string friction = "friction=\"" + Num(o.descriptor.friction) + " 0.005 0.0001\" condim=\"4\"";
    const bool boxes = !o.descriptor.collision_boxes.empty();
    // A hollow mesh (a mug, a bowl) meets the gripper as convex pieces, not as its hull (hollow_pieces.h).
    const HollowPieces hollow =
        boxes || o.descriptor.collide_as_hull ? HollowPieces{} : DecomposeHollowMesh(meshes_O.at(i));
    const bool pieced = !hollow.pieces_O_m.empty();
    // The mesh carries the mass and the look; it collides (as its convex hull) unless boxes stand
    // in, and with everything but the gripper when pieces stand in for it there.
    bodies += "    <body name=\"" + body + "\" pos=\"" + Vec({o.p_WO_m.x(), o.p_WO_m.y(), o.p_WO_m.z()}) +
              "\" quat=\"" + Vec({q.w(), q.x(), q.y(), q.z()}) + "\">\n" +
              "      <freejoint name=\"" + body + "_joint\"/>\n" +
              "      <geom name=\"" + body + "_geom\" type=\"mesh\" mesh=\"" + body + "_mesh\" mass=\"" +
              Num(o.descriptor.mass_kg) + "\" " + friction + (boxes ? kNeverCollides : pieced ? kHullNotGripper : "") +
              " rgba=\"" + Vec({c[0], c[1], c[2], 1.0}) + "\"/>\n";
    // Collision boxes: massless, hidden (group names::kCollisionOnlyGroup), the object's friction.
    for (size_t k = 0; k < o.descriptor.collision_boxes.size(); ++k) {
      const CollisionBox& b = o.descriptor.collision_boxes[k];
      bodies += "      <geom name=\"" + body + "_box" + std::to_string(k) + "\" type=\"box\" pos=\"" +
                Vec({b.centre_O_m.x(), b.centre_O_m.y(), b.centre_O_m.z()}) + "\" size=\"" +
                Vec({b.half_size_m.x(), b.half_size_m.y(), b.half_size_m.z()}) + "\" mass=\"0\" " + friction +
                " group=\"" + std::to_string(names::kCollisionOnlyGroup) + "\" rgba=\"0 0 0 0\"/>\n";
    }
    // Hollow pieces: point meshes (MuJoCo collides their hulls), massless and hidden like the boxes;
    // only the gripper meets them.
    for (size_t k = 0; k < hollow.pieces_O_m.size(); ++k) {
      const std::string piece = body + "_piece" + std::to_string(k);
      assets += PointMeshAssetXml(piece + "_mesh", hollow.pieces_O_m[k]);
      bodies += "      <geom name=\"" + piece + "\" type=\"mesh\" mesh=\"" + piece + "_mesh\" mass=\"0\" " + friction + kGripperOnly +
                " group=\"" + std::to_string(names::kCollisionOnlyGroup) + "\" rgba=\"0 0 0 0\"/>\n";
    }
    bodies += "    </body>\n";
  }
  // Obstacles: static boxes.
  for (size_t i = 0; i < scene.obstacles.size(); ++i) {
    const Obstacle& b = scene.obstacles[i];
    const std::string body = names::kObstacleBodyPrefix + std::to_string(i);
    bodies += "    <body name=\"" + body + "\" pos=\"" + Vec({b.p_W_m.x(), b.p_W_m.y(), b.p_W_m.z()}) +
              "\">\n      <geom name=\"" + body + "_geom\" type=\"box\" size=\"" +
              Vec({b.half_size_m.x(), b.half_size_m.y(), b.half_size_m.z()}) +
              "\" rgba=\"0.45 0.45 0.48 1\" friction=\"0.8 0.005 0.0001\"/>\n    </body>\n";
  }
  // (Multi-point convex collision, which lets flat bases rest, is enabled in mjcf/cell.xml.)
  std::string xml;
  if (!scene.objects.empty()) xml += assets + "  </asset>\n";
  return xml + bodies + "  </worldbody>\n";
}

std::string SceneToMjcf(const Scene& scene) {
  return SceneToMjcfWithMeshes(scene, LoadSceneMeshes(scene));
}

ModelPtr LoadSceneModelWithMeshes(const Scene& scene, const std::vector<TriangleMesh>& meshes_O,
                                  const std::string& mjcf_dir) {
  // The bodies carry the poses, so each free joint's qpos0 is the object's scene pose.
  return LoadCellModel(mjcf_dir, SceneToMjcfWithMeshes(scene, meshes_O));
}

ModelPtr LoadSceneModel(const Scene& scene, const std::string& mjcf_dir) {
  return LoadSceneModelWithMeshes(scene, LoadSceneMeshes(scene), mjcf_dir);
}

}  // namespace twinpick::twin
