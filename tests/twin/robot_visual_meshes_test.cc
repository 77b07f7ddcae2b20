// The robot's visual meshes: closed, outward-facing, uniquely named, within the triangle budget,
// deterministic, and matching the collision geoms of the full cell (every capsule/cylinder axis
// inside its body's visual shape, no visual vertex far from its body's collision axes).
// TWINPICK_WRITE_VISUAL_OBJ=/path/robot.obj also writes all parts posed at the ready pose.
#include "twin/robot_visual_meshes.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <map>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include <gtest/gtest.h>

#include <Eigen/Geometry>

#include "tests/twin/cell_fixture.h"
#include "twin/gripper_state.h"
#include "twin/mesh_build.h"

namespace twinpick::twin {
namespace {

using Vec3 = Eigen::Vector3d;

// A collision capsule's or cylinder's axis segment and radius, in its body's frame.
struct AxisSegment {
  std::string geom;
  Vec3 a_m, b_m;
  double radius_m;
};

// Distance [m] from p to the segment a-b.
double PointSegmentDistanceM(const Vec3& p, const Vec3& a, const Vec3& b) {
  const Vec3 ab = b - a;
  const double t = ab.squaredNorm() > 0.0 ? std::clamp((p - a).dot(ab) / ab.squaredNorm(), 0.0, 1.0) : 0.0;
  return (a + t * ab - p).norm();
}

// Closest point of triangle abc to p (Ericson, Real-Time Collision Detection 5.1.5).
Vec3 ClosestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b, const Vec3& c) {
  const Vec3 ab = b - a, ac = c - a, ap = p - a;
  const double d1 = ab.dot(ap), d2 = ac.dot(ap);
  if (d1 <= 0.0 && d2 <= 0.0) return a;
  const Vec3 bp = p - b;
  const double d3 = ab.dot(bp), d4 = ac.dot(bp);
  if (d3 >= 0.0 && d4 <= d3) return b;
  const double vc = d1 * d4 - d3 * d2;
  if (vc <= 0.0 && d1 >= 0.0 && d3 <= 0.0) return a + d1 / (d1 - d3) * ab;
  const Vec3 cp = p - c;
  const double d5 = ab.dot(cp), d6 = ac.dot(cp);
  if (d6 >= 0.0 && d5 <= d6) return c;
  const double vb = d5 * d2 - d1 * d6;
  if (vb <= 0.0 && d2 >= 0.0 && d6 <= 0.0) return a + d2 / (d2 - d6) * ac;
  const double va = d3 * d6 - d5 * d4;
  if (va <= 0.0 && d4 - d3 >= 0.0 && d5 - d6 >= 0.0) return b + (d4 - d3) / ((d4 - d3) + (d5 - d6)) * (c - b);
  const double denom = 1.0 / (va + vb + vc);
  return a + ab * vb * denom + ac * vc * denom;
}

// Winding number of a closed mesh about p (solid angles, Van Oosterom-Strackee): 1 inside, 0 out.
double WindingNumber(const TriangleMesh& mesh, const Vec3& p) {
  double sum = 0.0;
  for (const auto& f : mesh.faces) {
    const Vec3 a = mesh.vertices_m[f[0]] - p, b = mesh.vertices_m[f[1]] - p, c = mesh.vertices_m[f[2]] - p;
    const double la = a.norm(), lb = b.norm(), lc = c.norm();
    sum += 2.0 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
  }
  return sum / (4.0 * M_PI);
}

// Distance [m] from p to the solid bounded by mesh: 0 inside, else to the nearest triangle.
double DistanceToSolidM(const TriangleMesh& mesh, const Vec3& p) {
  if (WindingNumber(mesh, p) > 0.5) return 0.0;
  double best = 1e9;
  for (const auto& f : mesh.faces) {
    const Vec3 q = ClosestPointOnTriangle(p, mesh.vertices_m[f[0]], mesh.vertices_m[f[1]], mesh.vertices_m[f[2]]);
    best = std::min(best, (q - p).norm());
  }
  return best;
}

// Every capsule/cylinder geom of body b as an axis segment in the body frame.
std::vector<AxisSegment> AxisSegmentsOfBody(const mjModel& m, int b) {
  std::vector<AxisSegment> segments;
  for (int g = 0; g < m.ngeom; ++g) {
    if (m.geom_bodyid[g] != b) continue;
    if (m.geom_type[g] != mjGEOM_CAPSULE && m.geom_type[g] != mjGEOM_CYLINDER) continue;
    const Eigen::Quaterniond q_BG(m.geom_quat[4 * g], m.geom_quat[4 * g + 1], m.geom_quat[4 * g + 2],
                                  m.geom_quat[4 * g + 3]);
    const Vec3 p_BG_m(m.geom_pos[3 * g], m.geom_pos[3 * g + 1], m.geom_pos[3 * g + 2]);
    const Vec3 half_axis_m = q_BG * Vec3::UnitZ() * m.geom_size[3 * g + 1];
    const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
    segments.push_back({name ? name : "geom " + std::to_string(g), p_BG_m - half_axis_m, p_BG_m + half_axis_m,
                        m.geom_size[3 * g]});
  }
  return segments;
}

// The robot bodies (panda_link*, gripper_*) that carry capsule/cylinder collision geoms.
std::map<std::string, std::vector<AxisSegment>> RobotCollisionAxes(const mjModel& m) {
  std::map<std::string, std::vector<AxisSegment>> axes;
  for (int b = 0; b < m.nbody; ++b) {
    const std::string name = mj_id2name(&m, mjOBJ_BODY, b);
    if (name.rfind("panda_link", 0) != 0 && name.rfind("gripper_", 0) != 0) continue;
    std::vector<AxisSegment> segments = AxisSegmentsOfBody(m, b);
    if (!segments.empty()) axes[name] = std::move(segments);
  }
  return axes;
}

// Allowed distance [m] of a visual vertex beyond its nearest collision surface.
double AllowedExcessM(const std::string& body) {
  const bool finger = body.rfind("gripper_", 0) == 0 && body != "gripper_base";
  return finger ? 0.015 : 0.030;
}

TEST(RobotVisualMeshes, BuildsQuicklyAndOnce) {
  // The first call in this binary builds the meshes (no other test touches them before).
  const auto t0 = std::chrono::steady_clock::now();
  const auto& parts = RobotVisualParts();
  const double build_ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  std::printf("RobotVisualParts: %zu parts, first call %.2f ms\n", parts.size(), build_ms);
  EXPECT_LT(build_ms, 50.0);
  EXPECT_EQ(&parts, &RobotVisualParts());
}

TEST(RobotVisualMeshes, EveryPartIsClosedOutwardAndOpaque) {
  for (const RobotVisualPart& part : RobotVisualParts()) {
    EXPECT_TRUE(IsClosedOriented(part.mesh_B)) << part.name;
    EXPECT_GT(MeshVolume(part.mesh_B), 0.0) << part.name;
    EXPECT_FLOAT_EQ(part.rgba[3], 1.0f) << part.name;
    for (const float c : part.rgba) EXPECT_TRUE(c >= 0.0f && c <= 1.0f) << part.name;
  }
}

TEST(RobotVisualMeshes, NamesAreUnique) {
  std::set<std::string> names;
  for (const RobotVisualPart& part : RobotVisualParts()) EXPECT_TRUE(names.insert(part.name).second) << part.name;
}

TEST(RobotVisualMeshes, TriangleBudget) {
  std::map<std::string, size_t> per_body;
  size_t total = 0;
  for (const RobotVisualPart& part : RobotVisualParts()) {
    per_body[part.body] += part.mesh_B.faces.size();
    total += part.mesh_B.faces.size();
  }
  for (const auto& [body, count] : per_body) std::printf("  %-26s %5zu triangles\n", body.c_str(), count);
  std::printf("  total %zu triangles\n", total);
  EXPECT_LE(total, 24000u);
}

TEST(RobotVisualMeshes, DeterministicAcrossCallsAndThreads) {
  // Every thread sees the same, fully built parts.
  const std::vector<RobotVisualPart> first = RobotVisualParts();
  std::vector<const std::vector<RobotVisualPart>*> seen(4, nullptr);
  std::vector<std::thread> threads;
  for (size_t i = 0; i < seen.size(); ++i) threads.emplace_back([&seen, i] { seen[i] = &RobotVisualParts(); });
  for (auto& t : threads) t.join();
  for (const auto* parts : seen) {
    ASSERT_EQ(parts->size(), first.size());
    for (size_t i = 0; i < first.size(); ++i) {
      EXPECT_EQ((*parts)[i].name, first[i].name);
      EXPECT_EQ((*parts)[i].mesh_B.vertices_m, first[i].mesh_B.vertices_m) << first[i].name;
      EXPECT_EQ((*parts)[i].mesh_B.faces, first[i].mesh_B.faces) << first[i].name;
    }
  }
}

TEST(RobotVisualMeshes, CoverTheCollisionGeomsAndStayClose) {
  const auto model = testing::CellWith("");
  const auto axes = RobotCollisionAxes(*model);
  ASSERT_EQ(axes.size(), 17u) << "panda_link0..7, gripper_base and the eight finger bodies";
  std::map<std::string, std::vector<const RobotVisualPart*>> parts_of;
  for (const RobotVisualPart& part : RobotVisualParts()) {
    EXPECT_GE(mj_name2id(model.get(), mjOBJ_BODY, part.body.c_str()), 0) << part.name << " on " << part.body;
    parts_of[part.body].push_back(&part);
  }
  for (const auto& [body, segments] : axes) {
    const auto& parts = parts_of[body];
    ASSERT_FALSE(parts.empty()) << body << " has collision geoms but no visual part";
    // Each axis endpoint inside the body's visual shape or within 10 mm of it.
    for (const AxisSegment& s : segments) {
      for (const Vec3& end_m : {s.a_m, s.b_m}) {
        double distance_m = 1e9;
        for (const auto* part : parts) distance_m = std::min(distance_m, DistanceToSolidM(part->mesh_B, end_m));
        EXPECT_LE(distance_m, 0.010) << body << ": " << s.geom << " axis end " << end_m.transpose();
      }
    }
    // Each visual vertex within (radius + allowance) of its nearest collision axis.
    for (const auto* part : parts) {
      double worst_m = -1e9;
      Vec3 worst_vertex = Vec3::Zero();
      for (const Vec3& v : part->mesh_B.vertices_m) {
        double excess_m = 1e9;
        for (const AxisSegment& s : segments) {
          excess_m = std::min(excess_m, PointSegmentDistanceM(v, s.a_m, s.b_m) - s.radius_m);
        }
        if (excess_m > worst_m) worst_m = excess_m, worst_vertex = v;
      }
      EXPECT_LE(worst_m, AllowedExcessM(body)) << part->name << " sticks out at " << worst_vertex.transpose();
    }
  }
}

}  // namespace
}  // namespace twinpick::twin
