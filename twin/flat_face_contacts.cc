#include "twin/flat_face_contacts.h"

#include <cmath>
#include <mutex>

namespace twinpick::twin {
namespace {

thread_local bool t_flat_faces = false;  // this thread is inside a FlatFaceContactScope
mjfCollision g_box_mesh = nullptr;       // MuJoCo's own box-mesh function
mjfCollision g_plane_mesh = nullptr;     // MuJoCo's plane-mesh function

// Box-mesh pairs (MuJoCo orders a pair by geom type, so g1 is the box): the top-face plane when
// the scope is on and only the top face is reachable, MuJoCo's own function otherwise.
int BoxMeshContacts(const mjModel* m, const mjData* d, mjContact* con, int g1, int g2, mjtNum margin) {
  if (t_flat_faces && m->geom_type[g1] == mjGEOM_BOX && HasFlatFaceCompanion(*m, g1) &&
      OnlyTopFaceReachable(*m, *d, g1, g2, margin))
    return g_plane_mesh(m, d, con, g1 + 1, g2, margin);
  return g_box_mesh(m, d, con, g1, g2, margin);
}

}  // namespace

bool HasFlatFaceCompanion(const mjModel& m, int box) {
  // The next geom: a plane in the same body that collides with nothing, oriented like the box.
  const int plane = box + 1;
  if (m.geom_type[box] != mjGEOM_BOX || plane >= m.ngeom || m.geom_type[plane] != mjGEOM_PLANE) return false;
  if (m.geom_bodyid[plane] != m.geom_bodyid[box] || m.geom_contype[plane] != 0 || m.geom_conaffinity[plane] != 0)
    return false;
  const mjtNum* q_box = m.geom_quat + 4 * box;
  const mjtNum* q_plane = m.geom_quat + 4 * plane;
  for (int k = 0; k < 4; ++k)
    if (std::abs(q_box[k] - q_plane[k]) > 1e-9) return false;
  // Its origin on the box's top face centre: box pos + R_box (0, 0, size_z), in the body frame.
  mjtNum up[3] = {0.0, 0.0, m.geom_size[3 * box + 2]}, top[3];
  mju_rotVecQuat(top, up, q_box);
  for (int k = 0; k < 3; ++k)
    if (std::abs(m.geom_pos[3 * box + k] + top[k] - m.geom_pos[3 * plane + k]) > 1e-9) return false;
  return true;
}

bool OnlyTopFaceReachable(const mjModel& m, const mjData& d, int box, int mesh, double margin_m) {
  // The mesh's bounding sphere centre in the box frame: p_B = R_WB^T (p_W - p_WB).
  const mjtNum* R_WB = d.geom_xmat + 9 * box;
  mjtNum dp_W[3], p_B[3];
  mju_sub3(dp_W, d.geom_xpos + 3 * mesh, d.geom_xpos + 3 * box);
  mju_mulMatTVec(p_B, R_WB, dp_W, 3, 3);
  const double r_m = m.geom_rbound[mesh] + margin_m;
  const mjtNum* half = m.geom_size + 3 * box;
  return std::abs(p_B[0]) + r_m <= half[0] && std::abs(p_B[1]) + r_m <= half[1] && p_B[2] - r_m >= -half[2];
}

FlatFaceContactScope::FlatFaceContactScope() : previous_(t_flat_faces) {
  InstallFlatFaceContacts();
  t_flat_faces = true;
}

FlatFaceContactScope::~FlatFaceContactScope() { t_flat_faces = previous_; }

void InstallFlatFaceContacts() {
  // Once per process, before any scope can be open; the table entry is one aligned pointer.
  static std::once_flag once;
  std::call_once(once, [] {
    g_box_mesh = mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_MESH];
    g_plane_mesh = mjCOLLISIONFUNC[mjGEOM_PLANE][mjGEOM_MESH];
    if (g_box_mesh != nullptr && g_plane_mesh != nullptr) mjCOLLISIONFUNC[mjGEOM_BOX][mjGEOM_MESH] = BoxMeshContacts;
  });
}

}  // namespace twinpick::twin
