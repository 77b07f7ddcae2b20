// Benchmarks of the antipodal grasp sampler (default options: 400 samples, 12 approaches):
// every catalog object standing on the table, and the 4000-triangle YCB scans when present.
// Figures: docs/grasp_sampler.md.  Run: build/tests/twinpick_bench --benchmark_filter=Grasp
#include <benchmark/benchmark.h>

#include <algorithm>
#include <filesystem>

#include "planner/grasp/antipodal_sampler.h"
#include "twin/data_paths.h"
#include "twin/object_catalog.h"

namespace twinpick {
namespace {

using planner::grasp::MeshW;

// A mesh in the object frame (base centre at the origin) as a world mesh on the table.
MeshW ToWorld(const twin::TriangleMesh& mesh_O, bool centre_xy) {
  MeshW mesh;
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mesh_O.vertices_m) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  const Eigen::Vector3d shift = centre_xy ? Eigen::Vector3d(-0.5 * (lo.x() + hi.x()), -0.5 * (lo.y() + hi.y()), -lo.z())
                                          : Eigen::Vector3d::Zero();
  for (const auto& v : mesh_O.vertices_m) mesh.vertices_W.push_back(v + shift);
  mesh.faces = mesh_O.faces;
  return mesh;
}

// Bounding-box centre as the COM stand-in (the benchmark times the sampler, not the COM).
Eigen::Vector3d BoxCentre(const MeshW& mesh) {
  Eigen::Vector3d lo = Eigen::Vector3d::Constant(1e9), hi = -lo;
  for (const auto& v : mesh.vertices_W) {
    lo = lo.cwiseMin(v);
    hi = hi.cwiseMax(v);
  }
  return 0.5 * (lo + hi);
}

// Samples every mesh once per iteration; items = objects (1 / items_per_second = CPU time
// per object), counters: objects with candidates, mean candidates per object.
void RunSampler(benchmark::State& state, const std::vector<MeshW>& meshes) {
  if (meshes.empty()) {
    state.SkipWithError("no meshes");
    return;
  }
  const planner::grasp::GripperGeometry g;
  const planner::grasp::AntipodalOptions o;
  double candidates = 0.0, with_candidates = 0.0;
  for (auto _ : state) {
    candidates = 0.0;
    with_candidates = 0.0;
    for (const MeshW& mesh : meshes) {
      const auto result = planner::grasp::SampleAntipodalGrasps(mesh, BoxCentre(mesh), g, o);
      candidates += static_cast<double>(result.size());
      with_candidates += !result.empty();
      benchmark::DoNotOptimize(result.data());
    }
  }
  state.SetItemsProcessed(state.iterations() * static_cast<int64_t>(meshes.size()));
  state.counters["objects"] = static_cast<double>(meshes.size());
  state.counters["with_candidates"] = with_candidates;
  state.counters["candidates_per_object"] = candidates / meshes.size();
}

void BM_GraspSamplerCatalog(benchmark::State& state) {
  static const std::vector<MeshW> meshes = [] {
    const auto catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
    std::vector<MeshW> out;
    for (const auto* set : {&catalog.train, &catalog.eval}) {
      for (const auto& d : *set) out.push_back(ToWorld(twin::LoadObjectMesh(d), false));
    }
    return out;
  }();
  RunSampler(state, meshes);
}
BENCHMARK(BM_GraspSamplerCatalog)->Unit(benchmark::kMillisecond);

void BM_GraspSamplerYcb(benchmark::State& state) {
  static const std::vector<MeshW> meshes = [] {
    std::vector<MeshW> out;
    const std::filesystem::path dir = std::filesystem::path(TWINPICK_SOURCE_DIR) / ".." / "shared" / "objects" / "ycb";
    if (!std::filesystem::is_directory(dir)) return out;
    std::vector<std::filesystem::path> files;
    for (const auto& entry : std::filesystem::directory_iterator(dir)) {
      if (entry.path().extension() == ".stl") files.push_back(entry.path());
    }
    std::sort(files.begin(), files.end());
    for (const auto& f : files) {
      twin::ObjectDescriptor d;
      d.name = "ycb";
      d.mesh_path = f.string();
      out.push_back(ToWorld(twin::LoadObjectMesh(d), true));
    }
    return out;
  }();
  RunSampler(state, meshes);
}
BENCHMARK(BM_GraspSamplerYcb)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace twinpick
