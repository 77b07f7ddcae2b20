// The robot's collision proxies (capsules and spheres in link frames), read from the MJCF geoms.
#include <algorithm>
#include <cmath>
#include <cstring>
#include <string>

#include "planner/kinematics/arm_kinematics.h"
#include "common/input_error.h"

namespace twinpick::planner::kinematics {
namespace {

// Link number of a robot body: the nearest panda_link<i> ancestor (or the body itself), -1 if none.
int LinkOfBody(const mjModel& m, int body) {
  for (int b = body; b > 0; b = m.body_parentid[b]) {
    const char* name = mj_id2name(&m, mjOBJ_BODY, b);
    if (name && std::strncmp(name, "panda_link", 10) == 0 && name[10] >= '0' && name[10] <= '7' && name[11] == '\0') {
      return name[10] - '0';
    }
  }
  return -1;
}

// Geom frame in its body, from geom_pos and geom_quat.
Eigen::Isometry3d GeomInBody(const mjModel& m, int g) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const mjtNum* q = m.geom_quat + 4 * g;
  X.linear() = Eigen::Quaterniond(q[0], q[1], q[2], q[3]).normalized().toRotationMatrix();
  X.translation() = Eigen::Vector3d(m.geom_pos[3 * g], m.geom_pos[3 * g + 1], m.geom_pos[3 * g + 2]);
  return X;
}

// Covering capsule of an axis-aligned box (centre c_G, half sizes h) in the geom frame: along
// the longest axis k, half-length h_k, radius the half-diagonal of the other two.
void BoxCapsule(const Eigen::Vector3d& c_G, const Eigen::Vector3d& h, Eigen::Vector3d* a_G,
                Eigen::Vector3d* b_G, double* radius) {
  int k = 0;
  h.maxCoeff(&k);
  Eigen::Vector3d e = Eigen::Vector3d::Zero();
  e[k] = h[k];
  *a_G = c_G - e;
  *b_G = c_G + e;
  Eigen::Vector3d rest = h;
  rest[k] = 0.0;
  *radius = rest.norm();
}

}  // namespace

std::vector<CapsuleProxy> ReadRobotProxies(const mjModel& m, const twin::CellIndex& idx) {
  std::vector<CapsuleProxy> proxies;
  for (int g = 0; g < m.ngeom; ++g) {
    // Collision geoms of the arm and the gripper only.
    const int body = m.geom_bodyid[g];
    if (!idx.IsRobotBody(m, body) || (m.geom_contype[g] | m.geom_conaffinity[g]) == 0) continue;
    const int link = LinkOfBody(m, body);
    if (link < 0) throw twinpick::InputError("<model>", "geom " + std::to_string(g), "robot geom outside the panda_link chain");
    const std::string link_name = "panda_link" + std::to_string(link);
    const int link_body = mj_name2id(&m, mjOBJ_BODY, link_name.c_str());
    const Eigen::Isometry3d X_LG = BodyInAncestor(m, body, link_body) * GeomInBody(m, g);
    // Segment (in the geom frame) and radius per geom type.
    const mjtNum* s = m.geom_size + 3 * g;
    Eigen::Vector3d a_G = Eigen::Vector3d::Zero(), b_G = Eigen::Vector3d::Zero();
    double r = 0.0;
    switch (m.geom_type[g]) {
      case mjGEOM_SPHERE:
        r = s[0];
        break;
      case mjGEOM_CAPSULE:
      case mjGEOM_CYLINDER:  // same radius and half-length: covers the flat ends
        a_G = Eigen::Vector3d(0, 0, -s[1]);
        b_G = Eigen::Vector3d(0, 0, s[1]);
        r = s[0];
        break;
      case mjGEOM_BOX:
        BoxCapsule(Eigen::Vector3d::Zero(), Eigen::Vector3d(s[0], s[1], s[2]), &a_G, &b_G, &r);
        break;
      case mjGEOM_ELLIPSOID: {
        // Along the longest semi-axis a, radius the second b, half-length a - b.
        int k = 0;
        const Eigen::Vector3d h(s[0], s[1], s[2]);
        h.maxCoeff(&k);
        Eigen::Vector3d rest = h;
        rest[k] = 0.0;
        r = rest.maxCoeff();
        Eigen::Vector3d e = Eigen::Vector3d::Zero();
        e[k] = h[k] - r;
        a_G = -e;
        b_G = e;
        break;
      }
      case mjGEOM_MESH: {
        // The box around the mesh's vertices (stored in the geom frame), then its capsule.
        const int mesh = m.geom_dataid[g];
        Eigen::Vector3d lo = Eigen::Vector3d::Constant(INFINITY), hi = Eigen::Vector3d::Constant(-INFINITY);
        for (int v = 0; v < m.mesh_vertnum[mesh]; ++v) {
          const float* p = m.mesh_vert + 3 * (m.mesh_vertadr[mesh] + v);
          const Eigen::Vector3d p_G(p[0], p[1], p[2]);
          lo = lo.cwiseMin(p_G);
          hi = hi.cwiseMax(p_G);
        }
        BoxCapsule(0.5 * (lo + hi), 0.5 * (hi - lo), &a_G, &b_G, &r);
        break;
      }
      default:
        throw twinpick::InputError("<model>", "geom " + std::to_string(g), "robot geom type has no proxy (plane/hfield)");
    }
    CapsuleProxy p;
    p.link = link;
    p.a_L = X_LG * a_G;
    p.b_L = X_LG * b_G;
    p.radius_m = r;
    const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
    p.geom_name = name ? name : "geom_" + std::to_string(g);
    proxies.push_back(p);
  }
  return proxies;
}

}  // namespace twinpick::planner::kinematics
