#include <algorithm>
#include <cmath>
#include <map>
#include <stdexcept>
#include <string>

#include "twin/cell_names.h"
#include "common/input_error.h"
#include "twin/mujoco_handles.h"
#include "twin/scene.h"
#include "twin/scene_mjcf.h"
#include "twin/scene_random.h"
#include "twin/scene_settle.h"

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDropHeight_m = 0.003;   // gap under each object before settling
constexpr double kClearance_m = 0.005;    // extra gap between footprints and to the square's edge
constexpr int kMaxAttempts = 64;          // whole-scene resamples before giving up
constexpr int kPlacementTries = 200;      // position draws per object within one attempt
constexpr double kMaxRestSpeed_m_s = 0.01;

// Seed of one attempt: splitmix64 over (scenario, seed, attempt).
std::uint64_t AttemptSeed(int scenario, std::uint64_t seed, int attempt) {
  return MixBits64(seed ^ (0x9E3779B97F4A7C15ULL * static_cast<std::uint64_t>(scenario)) ^
                   (0xD1B54A32D192ED03ULL * static_cast<std::uint64_t>(attempt + 1)));
}

void CheckScenario(int scenario) {
  if (scenario < 1 || scenario > 3) throw InputError("--scenario", "scenario", "must be 1, 2 or 3");
}

void CheckOptions(const SceneOptions& o) {
  if (o.min_objects < 1 || o.min_objects > 5)
    throw InputError("scene options", "min_objects", "must be in [1, 5]");
  if (o.max_objects < o.min_objects || o.max_objects > 5)
    throw InputError("scene options", "max_objects", "must be in [min_objects, 5]");
  if (o.object_set != "train" && o.object_set != "eval")
    throw InputError("scene options", "object_set", "must be \"train\" or \"eval\"");
  if (!(o.settle_time_s > 0.0 && o.settle_time_s <= 10.0))
    throw InputError("scene options", "settle_time_s", "must be in (0, 10] s");
}

// Object geometry after a rotation: footprint centre offset, lowest point and radius.
struct Footprint {
  Eigen::Vector2d centre_m;  // xy bounding-box centre of the rotated mesh, object origin at 0
  double z_min_m = 0.0;      // lowest rotated vertex
  double radius_m = 0.0;     // largest xy distance of a vertex from the centre
};

Footprint ComputeFootprint(const TriangleMesh& mesh, const Eigen::Quaterniond& R) {
  Eigen::AlignedBox2d box;
  Footprint f;
  f.z_min_m = INFINITY;
  for (const auto& v : mesh.vertices_m) {
    const Eigen::Vector3d w = R * v;
    box.extend(w.head<2>());
    f.z_min_m = std::min(f.z_min_m, w.z());
  }
  f.centre_m = box.center();
  for (const auto& v : mesh.vertices_m) f.radius_m = std::max(f.radius_m, ((R * v).head<2>() - f.centre_m).norm());
  return f;
}

// World position of a site on a joint-free body chain (the rack), from the model alone:
// compose body_pos / body_quat up to the world (cheaper than a fresh mjData).
Eigen::Vector3d StaticSitePosition_W_m(const mjModel& m, const char* site_name, const std::string& source) {
  const int site = mj_name2id(&m, mjOBJ_SITE, site_name);
  if (site < 0) throw InputError(source, site_name, "cell has no such site");
  Eigen::Vector3d p(m.site_pos[3 * site], m.site_pos[3 * site + 1], m.site_pos[3 * site + 2]);
  for (int b = m.site_bodyid[site]; b > 0; b = m.body_parentid[b]) {
    if (m.body_jntnum[b] > 0) throw InputError(source, site_name, "site must sit on a body without joints");
    const double* q = m.body_quat + 4 * b;
    p = Eigen::Quaterniond(q[0], q[1], q[2], q[3]) * p +
        Eigen::Vector3d(m.body_pos[3 * b], m.body_pos[3 * b + 1], m.body_pos[3 * b + 2]);
  }
  return p;
}

bool InsideSquare(const Eigen::Vector2d& p, const Eigen::Vector2d& centre, double half_side) {
  return std::abs(p.x() - centre.x()) <= half_side && std::abs(p.y() - centre.y()) <= half_side;
}

}  // namespace

Eigen::Vector2d ScenarioPickAreaCentre_W_m(int scenario) {
  CheckScenario(scenario);
  // 1 and 3: middle of the reach; 2: far from the base, far corner ~0.86 m from the shoulder axis.
  return scenario == 2 ? Eigen::Vector2d(0.64, 0.24) : Eigen::Vector2d(0.50, 0.15);
}

std::vector<Obstacle> ScenarioObstacles(int scenario) {
  CheckScenario(scenario);
  if (scenario != 3) return {};
  // Two 5 x 10 x 17 cm boxes centred 13.5 cm either side of the rack centre (0.40, -0.40)
  // along x: inner faces 11 cm from the centre, 4 cm beyond the rack top's edge.
  const Eigen::Vector3d half(0.025, 0.05, 0.085);
  return {Obstacle{Eigen::Vector3d(0.40 - 0.135, -0.40, half.z()), half},
          Obstacle{Eigen::Vector3d(0.40 + 0.135, -0.40, half.z()), half}};
}

Scene GenerateScene(int scenario, std::uint64_t seed, const ObjectCatalog& catalog,
                    const std::string& mjcf_dir, const SceneOptions& options) {
  return GenerateScene(scenario, seed, catalog, mjcf_dir, options, nullptr);
}

Scene GenerateScene(int scenario, std::uint64_t seed, const ObjectCatalog& catalog,
                    const std::string& mjcf_dir, const SceneOptions& options,
                    SceneGenerationReport* report) {
  CheckScenario(scenario);
  CheckOptions(options);
  const std::vector<ObjectDescriptor>& pool = options.object_set == "train" ? catalog.train : catalog.eval;
  if (pool.empty()) throw InputError("object catalog", options.object_set, "object set is empty");
  const Eigen::Vector2d centre = ScenarioPickAreaCentre_W_m(scenario);
  const double half_side = 0.5 * 0.30;
  std::map<size_t, TriangleMesh> mesh_cache;  // pool index -> mesh in the object frame

  for (int attempt = 0; attempt < kMaxAttempts; ++attempt) {
    PortableRng rng(AttemptSeed(scenario, seed, attempt));
    Scene scene;
    scene.scenario = scenario;
    scene.seed = seed;
    scene.pick_area_centre_W_m = centre;
    scene.pick_area_side_m = 2.0 * half_side;
    scene.obstacles = ScenarioObstacles(scenario);
    // How many objects, and which (distinct), by a partial Fisher-Yates shuffle.
    const int span = options.max_objects - options.min_objects + 1;
    const size_t n = std::min(pool.size(), static_cast<size_t>(options.min_objects + static_cast<int>(rng.Below(span))));
    std::vector<size_t> order(pool.size());
    for (size_t i = 0; i < order.size(); ++i) order[i] = i;
    for (size_t i = 0; i < n; ++i) std::swap(order[i], order[i + rng.Below(order.size() - i)]);

    // Random yaw about the upright axis, then a footprint position free of the others.
    std::vector<TriangleMesh> meshes;
    std::vector<Eigen::Vector2d> placed_xy;
    std::vector<double> placed_r;
    bool placed_all = true;
    for (size_t k = 0; k < n && placed_all; ++k) {
      const size_t idx = order[k];
      if (!mesh_cache.count(idx)) mesh_cache[idx] = LoadObjectMesh(pool[idx]);
      const TriangleMesh& mesh = mesh_cache[idx];
      const Eigen::Quaterniond align = Eigen::Quaterniond::FromTwoVectors(pool[idx].upright_axis_O.normalized(), Eigen::Vector3d::UnitZ());
      const double yaw = rng.Uniform(0.0, 2.0 * kPi);
      const Eigen::Quaterniond R = Eigen::Quaterniond(Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ())) * align;
      const Footprint fp = ComputeFootprint(mesh, R);
      const double free_half = half_side - fp.radius_m - kClearance_m;
      if (free_half <= 0.0) { placed_all = false; break; }
      bool ok = false;
      Eigen::Vector2d xy;
      for (int t = 0; t < kPlacementTries && !ok; ++t) {
        xy = centre + Eigen::Vector2d(rng.Uniform(-free_half, free_half), rng.Uniform(-free_half, free_half));
        ok = true;
        for (size_t o = 0; o < placed_xy.size() && ok; ++o)
          ok = (xy - placed_xy[o]).norm() >= fp.radius_m + placed_r[o] + kClearance_m;
      }
      if (!ok) { placed_all = false; break; }
      placed_xy.push_back(xy);
      placed_r.push_back(fp.radius_m);
      SceneObject so;
      so.descriptor = pool[idx];
      so.R_WO = R;
      so.p_WO_m = Eigen::Vector3d(xy.x() - fp.centre_m.x(), xy.y() - fp.centre_m.y(), kDropHeight_m - fp.z_min_m);
      scene.objects.push_back(so);
      meshes.push_back(mesh);
    }
    if (!placed_all) continue;

    // Settle with physics and take the rest poses.
    const ModelPtr model = LoadSceneModelWithMeshes(scene, meshes, mjcf_dir);
    const SettleResult rest = SettleObjects(*model, options.settle_time_s);
    if (rest.buffer_overflow || rest.max_linear_speed_m_s > kMaxRestSpeed_m_s) continue;
    bool inside = true;
    for (size_t i = 0; i < scene.objects.size(); ++i) {
      scene.objects[i].p_WO_m = rest.p_WO_m[i];
      scene.objects[i].R_WO = rest.R_WO[i];
      inside = inside && InsideSquare(rest.p_WCom_m[i].head<2>(), centre, half_side) && rest.p_WCom_m[i].z() > 0.0;
    }
    if (!inside) continue;
    // Target: the highest centre of mass; place target: the rack's place site.
    scene.target_object = 0;
    for (size_t i = 1; i < scene.objects.size(); ++i)
      if (rest.p_WCom_m[i].z() > rest.p_WCom_m[scene.target_object].z()) scene.target_object = static_cast<int>(i);
    scene.place_target_W_m = StaticSitePosition_W_m(*model, names::kRackPlaceSite, mjcf_dir);
    if (report != nullptr) {
      report->attempts = attempt + 1;
      report->settle_steps = rest.steps;
      report->settle_sim_s = rest.steps * model->opt.timestep;
    }
    return scene;
  }
  throw std::runtime_error("GenerateScene: no valid scene after " + std::to_string(kMaxAttempts) +
                           " attempts (scenario " + std::to_string(scenario) + ", seed " +
                           std::to_string(seed) + ")");
}

}  // namespace twinpick::twin
