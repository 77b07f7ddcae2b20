#include "workflows/report/replay_scene.h"

#include <algorithm>
#include <cstring>
#include <map>
#include <unordered_map>

#include "twin/cell_model.h"
#include "twin/logged_state.h"
#include "twin/mujoco_handles.h"
#include "twin/robot_visual_meshes.h"
#include "workflows/validation/preflight_report.h"

namespace twinpick::workflows {
namespace {

using nlohmann::json;

constexpr int kMaxViewerFaces = 3000;  // meshes above this are decimated for the viewer

template <typename T>
std::string Base64Of(const std::vector<T>& v) {
  return Base64(std::string(reinterpret_cast<const char*>(v.data()), v.size() * sizeof(T)));
}

json Arr(const double* x, int n) {
  json a = json::array();
  for (int i = 0; i < n; ++i) a.push_back(static_cast<float>(x[i]));
  return a;
}

// Vertex clustering on a grid: vertices in one cell merge; faces that collapse are dropped.
void Decimate(std::vector<float>& xyz, std::vector<std::uint32_t>& tri, int max_faces) {
  float lo[3] = {1e30f, 1e30f, 1e30f}, hi[3] = {-1e30f, -1e30f, -1e30f};
  for (size_t i = 0; i < xyz.size(); ++i) lo[i % 3] = std::min(lo[i % 3], xyz[i]), hi[i % 3] = std::max(hi[i % 3], xyz[i]);
  const float extent = std::max({hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2], 1e-6f});
  for (int cells = 64; cells >= 8 && tri.size() / 3 > static_cast<size_t>(max_faces); cells = cells * 3 / 4) {
    const float h = extent / cells;
    std::map<std::array<int, 3>, std::uint32_t> cell_vertex;
    std::vector<float> out_xyz;
    std::vector<std::uint32_t> remap(xyz.size() / 3);
    for (size_t v = 0; v < remap.size(); ++v) {
      const std::array<int, 3> key = {static_cast<int>((xyz[3 * v] - lo[0]) / h), static_cast<int>((xyz[3 * v + 1] - lo[1]) / h),
                                      static_cast<int>((xyz[3 * v + 2] - lo[2]) / h)};
      auto [it, fresh] = cell_vertex.emplace(key, static_cast<std::uint32_t>(out_xyz.size() / 3));
      if (fresh) out_xyz.insert(out_xyz.end(), {xyz[3 * v], xyz[3 * v + 1], xyz[3 * v + 2]});
      remap[v] = it->second;
    }
    std::vector<std::uint32_t> out_tri;
    for (size_t f = 0; f + 2 < tri.size(); f += 3) {
      const std::uint32_t a = remap[tri[f]], b = remap[tri[f + 1]], c = remap[tri[f + 2]];
      if (a != b && b != c && a != c) out_tri.insert(out_tri.end(), {a, b, c});
    }
    if (out_tri.size() < 3 * 12) break;  // too coarse: keep the last acceptable version
    xyz.swap(out_xyz);
    tri.swap(out_tri);
  }
}

// One mesh entry of the JSON (16-bit indices when they fit).
json MeshJson(const std::string& name, std::vector<float> xyz, std::vector<std::uint32_t> tri) {
  if (tri.size() / 3 > static_cast<size_t>(kMaxViewerFaces)) Decimate(xyz, tri, kMaxViewerFaces);
  json j = {{"name", name}, {"positions", Base64Of(xyz)}, {"faces", tri.size() / 3}};
  if (xyz.size() / 3 < 65536) {
    std::vector<std::uint16_t> i16(tri.begin(), tri.end());
    j["indices"] = Base64Of(i16);
    j["index_bits"] = 16;
  } else {
    j["indices"] = Base64Of(tri);
    j["index_bits"] = 32;
  }
  return j;
}

const char* KindOf(int geom_type) {
  switch (geom_type) {
    case mjGEOM_PLANE: return "plane";
    case mjGEOM_SPHERE: return "sphere";
    case mjGEOM_CAPSULE: return "capsule";
    case mjGEOM_ELLIPSOID: return "ellipsoid";
    case mjGEOM_CYLINDER: return "cylinder";
    case mjGEOM_BOX: return "box";
    case mjGEOM_MESH: return "mesh";
    default: return nullptr;
  }
}

}  // namespace

std::vector<twin::ExecutedSample> PlanAsSamples(const twinpick::JointTrajectory& plan, const twin::Scene& scene) {
  constexpr double kOpenM = 0.085, kClosedM = 0.0;  // the stroke's ends
  std::vector<twin::ExecutedSample> out;
  for (const auto& k : plan) {
    twin::ExecutedSample s;
    s.t_s = k.t_s;
    for (int j = 0; j < 7; ++j) s.q_rad[j] = k.q_rad[j];
    s.gripper_cmd = k.gripper;
    s.gripper_opening_m = kOpenM + (kClosedM - kOpenM) * k.gripper;
    for (const auto& o : scene.objects) {
      twin::PoseWxyz p;
      p.p_m = {o.p_WO_m.x(), o.p_WO_m.y(), o.p_WO_m.z()};
      p.quat_wxyz = {o.R_WO.w(), o.R_WO.x(), o.R_WO.y(), o.R_WO.z()};
      s.X_WO.push_back(p);
    }
    out.push_back(s);
  }
  return out;
}

std::string BodyOfSweepName(const mjModel& m, const std::string& name) {
  // "link:geom" -> the geom; a plain geom name; "gripper" / "panda_link<i>" -> that body.
  const auto colon = name.find(':');
  const std::string geom = colon == std::string::npos ? name : name.substr(colon + 1);
  const int g = mj_name2id(&m, mjOBJ_GEOM, geom.c_str());
  if (g >= 0) return m.geom_bodyid[g] == 0 ? geom : mj_id2name(&m, mjOBJ_BODY, m.geom_bodyid[g]);
  const std::string link = colon == std::string::npos ? name : name.substr(0, colon);
  if (link == "gripper") return "gripper_base";
  if (mj_name2id(&m, mjOBJ_BODY, link.c_str()) >= 0) return link;
  return "";
}

namespace {

// The body tree (world left out: parent -1) with each body's joint; every joint value is one
// channel, whose qpos address goes into channel_qpos.
json BodiesJson(const mjModel& m, std::vector<int>* channel_qpos) {
  json bodies = json::array();
  for (int b = 1; b < m.nbody; ++b) {
    json jb = {{"name", mj_id2name(&m, mjOBJ_BODY, b)}, {"parent", m.body_parentid[b] - 1},
               {"pos", Arr(m.body_pos + 3 * b, 3)}, {"quat", Arr(m.body_quat + 4 * b, 4)}, {"joint", nullptr}};
    const int j = m.body_jntnum[b] == 1 ? m.body_jntadr[b] : -1;
    if (j >= 0 && m.jnt_type[j] == mjJNT_HINGE) {
      jb["joint"] = {{"type", "hinge"}, {"axis", Arr(m.jnt_axis + 3 * j, 3)}, {"pos", Arr(m.jnt_pos + 3 * j, 3)},
                     {"channel", channel_qpos->size()}};
      channel_qpos->push_back(m.jnt_qposadr[j]);
    } else if (j >= 0 && m.jnt_type[j] == mjJNT_FREE) {
      jb["joint"] = {{"type", "free"}, {"channel", channel_qpos->size()}};
      for (int k = 0; k < 7; ++k) channel_qpos->push_back(m.jnt_qposadr[j] + k);
    }
    bodies.push_back(jb);
  }
  return bodies;
}

// One drawn MuJoCo geom in its body frame (its mesh appended to meshes once); null when not drawn.
json GeomPart(const mjModel& m, const twin::CellIndex& idx, int g, json* meshes, std::unordered_map<int, int>* mesh_index) {
  const char* kind = KindOf(m.geom_type[g]);
  const int b = m.geom_bodyid[g];
  if (!kind || m.geom_rgba[4 * g + 3] == 0.0f || m.geom_group[g] > 2) return nullptr;
  const bool robot = idx.IsRobotBody(m, b);
  const bool object = std::find(idx.object_bodies.begin(), idx.object_bodies.end(), b) != idx.object_bodies.end();
  const float* rgba = m.geom_matid[g] >= 0 ? m.mat_rgba + 4 * m.geom_matid[g] : m.geom_rgba + 4 * g;
  const char* name = mj_id2name(&m, mjOBJ_GEOM, g);
  json part = {{"body", b - 1}, {"kind", kind}, {"size", Arr(m.geom_size + 3 * g, 3)}, {"pos", Arr(m.geom_pos + 3 * g, 3)},
               {"quat", Arr(m.geom_quat + 4 * g, 4)}, {"rgba", {rgba[0], rgba[1], rgba[2], robot ? 0.55f : rgba[3]}},
               {"role", robot ? "robot_collision" : object ? "object" : "cell"}, {"name", name ? name : ""}};
  if (m.geom_type[g] == mjGEOM_MESH) {
    const int mesh = m.geom_dataid[g];
    if (!mesh_index->count(mesh)) {
      const float* v = m.mesh_vert + 3 * m.mesh_vertadr[mesh];
      const int* f = m.mesh_face + 3 * m.mesh_faceadr[mesh];
      (*mesh_index)[mesh] = static_cast<int>(meshes->size());
      meshes->push_back(MeshJson(mj_id2name(&m, mjOBJ_MESH, mesh), std::vector<float>(v, v + 3 * m.mesh_vertnum[mesh]),
                                 std::vector<std::uint32_t>(f, f + 3 * m.mesh_facenum[mesh])));
    }
    part["mesh"] = (*mesh_index)[mesh];
  }
  return part;
}

// One robot visual part (twin/robot_visual_meshes.h) in its body frame, its mesh appended.
json VisualPart(const mjModel& m, const twin::RobotVisualPart& v, json* meshes) {
  const int b = mj_name2id(&m, mjOBJ_BODY, v.body.c_str());
  if (b < 0) return nullptr;
  std::vector<float> xyz;
  std::vector<std::uint32_t> tri;
  for (const auto& p : v.mesh_B.vertices_m) xyz.insert(xyz.end(), {float(p.x()), float(p.y()), float(p.z())});
  for (const auto& f : v.mesh_B.faces) tri.insert(tri.end(), {std::uint32_t(f[0]), std::uint32_t(f[1]), std::uint32_t(f[2])});
  json part = {{"body", b - 1}, {"kind", "mesh"}, {"mesh", meshes->size()}, {"size", {0, 0, 0}}, {"pos", {0, 0, 0}},
               {"quat", {1, 0, 0, 0}}, {"rgba", {v.rgba[0], v.rgba[1], v.rgba[2], v.rgba[3]}}, {"role", "robot"},
               {"name", v.name}};
  meshes->push_back(MeshJson(v.name, std::move(xyz), std::move(tri)));
  return part;
}

// The samples thinned to max_rate_hz (the last one always kept), posed, their channel values.
void Frames(const mjModel& m, const twin::CellIndex& idx, const ReplayContent& content, const std::vector<int>& channel_qpos,
            std::vector<float>* times, std::vector<float>* frames) {
  const twin::LoggedStatePoser poser(m, idx);
  twin::DataPtr d = twin::MakeData(m);
  double next_t = content.samples.empty() ? 0.0 : content.samples.front().t_s;
  const double period = 1.0 / content.max_rate_hz;
  for (size_t i = 0; i < content.samples.size(); ++i) {
    const auto& s = content.samples[i];
    if (s.t_s < next_t - 1e-9 && i + 1 != content.samples.size()) continue;
    next_t = std::max(next_t + period, s.t_s);  // on a grid: 50 Hz in -> 30 Hz out on average
    poser.Apply(s, *d);
    times->push_back(static_cast<float>(s.t_s));
    for (int a : channel_qpos) frames->push_back(static_cast<float>(d->qpos[a]));
  }
}

}  // namespace

json BuildReplayScene(const mjModel& m, const ReplayContent& content) {
  const twin::CellIndex idx = twin::CellIndex::Resolve(m);
  json out = {{"schema", "twinpick.replay"}, {"version", 1}};

  // The body tree and its joint channels.
  std::vector<int> channel_qpos;
  out["bodies"] = BodiesJson(m, &channel_qpos);

  // Geometry: the cell's and the objects' geoms, the robot's collision geoms (shown on demand)
  // and the robot's visual meshes.
  json parts = json::array(), meshes = json::array();
  std::unordered_map<int, int> mesh_index;  // MuJoCo mesh id -> viewer mesh
  for (int g = 0; g < m.ngeom; ++g)
    if (json part = GeomPart(m, idx, g, &meshes, &mesh_index); !part.is_null()) parts.push_back(part);
  for (const twin::RobotVisualPart& v : twin::RobotVisualParts())
    if (json part = VisualPart(m, v, &meshes); !part.is_null()) parts.push_back(part);
  out["parts"] = parts;
  out["meshes"] = meshes;

  // Frames.
  std::vector<float> times, frames;
  Frames(m, idx, content, channel_qpos, &times, &frames);
  out["channels"] = channel_qpos.size();
  out["times"] = Base64Of(times);
  out["frames"] = Base64Of(frames);

  // The TCP (a site of gripper_base) for the state read-out; the overview camera's view at rest.
  out["tcp"] = {{"body", m.site_bodyid[idx.tcp_site] - 1}, {"pos", Arr(m.site_pos + 3 * idx.tcp_site, 3)}};
  twin::DataPtr d = twin::MakeData(m);
  mj_forward(&m, d.get());
  const int cam = idx.overview_camera, target = m.cam_targetbodyid[cam];
  out["camera"] = {{"eye", Arr(d->cam_xpos + 3 * cam, 3)},
                   {"target", target >= 0 ? Arr(d->xpos + 3 * target, 3) : json::array({0.5, 0.0, 0.1})}};

  // Phases, markers, the highlighted pair.
  json phases = json::array(), markers = json::array();
  for (const auto& p : content.phases) phases.push_back({{"name", p.name}, {"t0", p.t0_s}, {"t1", p.t1_s}});
  for (const auto& mk : content.markers) markers.push_back({{"t", mk.t_s}, {"kind", mk.kind}, {"label", mk.label}});
  out["phases"] = phases;
  out["markers"] = markers;
  out["closest"] = content.closest.t_s < 0 ? json(nullptr)
                                           : json{{"body_a", content.closest.body_a}, {"body_b", content.closest.body_b},
                                                  {"t", content.closest.t_s}, {"label", content.closest.label}};
  return out;
}

}  // namespace twinpick::workflows
