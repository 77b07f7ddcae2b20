#pragma once
// Object descriptors and the catalog of shipped objects (assets/objects/catalog.json).
#include <string>
#include <vector>

#include <Eigen/Core>

namespace twinpick::twin {

// A box the twin collides with in place of the mesh's convex hull (object frame, metres).
struct CollisionBox {
  Eigen::Vector3d centre_O_m = Eigen::Vector3d::Zero();
  Eigen::Vector3d half_size_m = Eigen::Vector3d::Zero();
};

// A small descriptor that lets any OBJ/STL/PLY mesh join a scene.
struct ObjectDescriptor {
  std::string name;             // unique, [A-Za-z0-9_-]
  std::string category;         // bottle, can, box, jar, mug, cup, ... ("user" for imported)
  std::string mesh_path;        // OBJ/STL/PLY, absolute or relative to the descriptor's folder
  double scale = 1.0;           // mesh units -> metres
  double mass_kg = 0.2;         // (0, 5]
  double friction = 0.8;        // sliding friction (0, 2]
  Eigen::Vector3d upright_axis_O = Eigen::Vector3d::UnitZ();  // unit, in the object frame
  // MuJoCo collides a mesh as its convex hull; a non-convex object (an L- or T-part) can list
  // the boxes it is made of instead (at most kMaxCollisionBoxes). Empty: the mesh's hull.
  std::vector<CollisionBox> collision_boxes;
  // A hollow mesh (a mug, a bowl) collides as convex pieces (twin/hollow_pieces.h) unless this
  // is true: then as its convex hull, like a solid one.
  bool collide_as_hull = false;
};

inline constexpr int kMaxCollisionBoxes = 32;

// A triangle mesh in the object frame [m] (after scale).
struct TriangleMesh {
  std::vector<Eigen::Vector3d> vertices_m;
  std::vector<Eigen::Vector3i> faces;
};

struct ObjectCatalog {
  std::vector<ObjectDescriptor> train;  // >= 40 training shapes
  std::vector<ObjectDescriptor> eval;   // >= 14 held-out evaluation shapes
};

// Read assets/objects/catalog.json (mesh paths resolved against its folder). Throws InputError.
ObjectCatalog LoadObjectCatalog(const std::string& catalog_path);

// Load a mesh through assimp and apply the descriptor's scale. Throws InputError naming the
// file when it is missing or unreadable.
TriangleMesh LoadObjectMesh(const ObjectDescriptor& descriptor);

// Read a single-object descriptor JSON {mesh, scale, mass_kg, friction, upright_axis}.
ObjectDescriptor LoadObjectDescriptor(const std::string& path);

// The objects of a `--objects` argument: "" = the shipped catalog (assets/objects/catalog.json);
// a JSON file = an object catalog; a folder = every OBJ/STL/PLY mesh in it, each with a descriptor
// `<stem>.json` beside it giving at least mass_kg (the mesh field may be omitted there; it
// defaults to the mesh beside it), all of them in both the train and the eval list. Throws
// InputError naming the argument, the file and the field (`flag` is the option's name).
ObjectCatalog LoadObjectsArgument(const std::string& path, const std::string& flag = "--objects");

}  // namespace twinpick::twin
