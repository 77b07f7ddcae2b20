#pragma once
// Fast contacts between the objects and the table's top face.
//
// MuJoCo 2.2.2 collides a mesh with a box by general convex-convex MPR, and with the cell's
// `multiccd` flag it runs several MPR passes per pair: the five object-table pairs of a resting
// scene are 41 of the 50 us of a 5-object collision pass. Where the mesh can only touch the box's
// top face (its bounding sphere lies inside the box's footprint and above its bottom), that contact
// is geometrically a plane-mesh contact, which MuJoCo's plane-convex function computes far more
// cheaply. The MJCF marks such a face with a companion geom right after the box: a plane at the
// box's top face, in the same body, colliding with nothing itself (contype = conaffinity = 0).
// Inside a FlatFaceContactScope, box-mesh pairs with such a companion use the plane function;
// every other pair, and an object near the edge (which can fall off), keeps MuJoCo's own function.
// Contacts keep the box's geom id, friction and solver parameters (MuJoCo mixes them after the call).
#include <mujoco/mujoco.h>

namespace twinpick::twin {

// True when geom `box` is a box followed by its companion top-face plane (see above).
bool HasFlatFaceCompanion(const mjModel& m, int box);

// True when, at this state, a mesh of bounding radius rbound at its geom position can only touch
// the top face of `box` (the sphere, grown by margin_m, is inside the footprint and above the bottom).
bool OnlyTopFaceReachable(const mjModel& m, const mjData& d, int box, int mesh, double margin_m);

// While alive, the calling thread's collisions use the top-face planes (the twin's executor opens
// one around its steps; scene settling and other callers keep MuJoCo's own box-mesh function).
// Nests; not copyable.
class FlatFaceContactScope {
 public:
  FlatFaceContactScope();
  ~FlatFaceContactScope();
  FlatFaceContactScope(const FlatFaceContactScope&) = delete;
  FlatFaceContactScope& operator=(const FlatFaceContactScope&) = delete;

 private:
  bool previous_;
};

// Installs the box-mesh dispatcher into MuJoCo's collision table once per process (idempotent,
// thread-safe). Called by model loading and by the scope, before any step can use it.
void InstallFlatFaceContacts();

}  // namespace twinpick::twin
