#include "twin/object_generator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "twin/atomic_file.h"
#include "twin/household_shapes.h"
#include "common/input_error.h"
#include "twin/mesh_build.h"
#include "twin/mesh_io.h"
#include "twin/scene_random.h"

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSegments = 32;        // facets around a surface of revolution
constexpr double kChamfer_m = 0.003;  // base chamfer of turned shapes
constexpr double kMinMass_kg = 0.05;
constexpr double kMaxMass_kg = 1.0;

// Per-family physical constants: effective density of the enclosed mesh volume (contents for
// closed containers, wall material for open vessels) and sliding friction.
struct Family {
  const char* category;
  double density_kg_m3;
  double friction;
};
const Family kFamilies[] = {
    {"bottle", 450.0, 0.7},   // plastic bottle, partly filled
    {"can", 850.0, 0.6},      // filled metal can
    {"box", 250.0, 0.8},      // cardboard box with dry goods
    {"jar", 700.0, 0.7},      // glass jar with contents
    {"mug", 2300.0, 0.7},     // ceramic wall
    {"cup", 1100.0, 0.7},     // plastic wall
    {"bowl", 2000.0, 0.7},    // ceramic wall
    {"carton", 600.0, 0.8},   // drink carton, partly filled
};

const Family& FindFamily(const std::string& category) {
  for (const auto& f : kFamilies)
    if (category == f.category) return f;
  throw std::invalid_argument("unknown object category: " + category);
}

// Shapes of revolution -----------------------------------------------------------------

// Every family stays graspable by the 2F-85 (some width <= 76 mm, the 85 mm stroke minus margin).
TriangleMesh MakeCan(PortableRng& rng) {
  const double R = rng.Uniform(0.026, 0.038), H = rng.Uniform(0.07, 0.16);
  const double c = kChamfer_m;
  // Base chamfer, straight wall, a rolled rim and a lid recessed by 2 mm.
  return RevolveProfile({{0, 0}, {R - c, 0}, {R, c}, {R, H - c}, {R - 0.0015, H}, {R - 0.003, H},
                         {R - 0.004, H - 0.002}, {0, H - 0.002}},
                        kSegments);
}

TriangleMesh MakeBottle(PortableRng& rng) {
  const double R = rng.Uniform(0.025, 0.037), H = rng.Uniform(0.16, 0.25);
  const double rn = rng.Uniform(0.010, 0.015), body = rng.Uniform(0.50, 0.65) * H;
  const double cap_h = 0.02, shoulder_top = body + 0.6 * (H - cap_h - body);
  std::vector<ProfilePoint> p = {{0, 0}, {R - kChamfer_m, 0}, {R, kChamfer_m}, {R, body}};
  // Cosine shoulder from the body radius to the neck radius.
  for (int k = 1; k <= 6; ++k) {
    const double t = k / 6.0;
    p.push_back({rn + (R - rn) * 0.5 * (1.0 + std::cos(kPi * t)), body + t * (shoulder_top - body)});
  }
  // Neck, then a screw cap 2 mm wider than the neck.
  p.insert(p.end(), {{rn, H - cap_h}, {rn + 0.002, H - cap_h}, {rn + 0.002, H - 0.001},
                     {rn + 0.001, H}, {0, H}});
  return RevolveProfile(p, kSegments);
}

TriangleMesh MakeJar(PortableRng& rng) {
  const double R = rng.Uniform(0.028, 0.038), H = rng.Uniform(0.07, 0.14);
  const double c = kChamfer_m;
  // Body, a short shoulder into the thread, and a lid slightly narrower than the body.
  return RevolveProfile({{0, 0}, {R - c, 0}, {R, c}, {R, H - 0.025}, {R - 0.004, H - 0.018},
                         {R - 0.004, H - 0.016}, {R - 0.001, H - 0.016}, {R - 0.001, H - 0.002},
                         {R - 0.003, H}, {0, H}},
                        kSegments);
}

TriangleMesh MakeCup(PortableRng& rng) {
  const double rb = rng.Uniform(0.022, 0.030), rt = rng.Uniform(0.032, 0.042);
  const double H = rng.Uniform(0.07, 0.12), t = 0.0025, tb = 0.004;
  // Tapered open vessel: outer wall up, over the rim, inner wall down to the inner floor.
  return RevolveProfile({{0, 0}, {rb - kChamfer_m, 0}, {rb, kChamfer_m}, {rt, H}, {rt - t, H},
                         {rb - t, tb}, {0, tb}},
                        kSegments);
}

TriangleMesh MakeBowl(PortableRng& rng) {
  const double rb = rng.Uniform(0.022, 0.026), rt = rng.Uniform(0.034, 0.038);
  const double H = rng.Uniform(0.050, 0.065);
  return BowlMesh(rb, rt, H, 0.004, 0.005, kSegments);
}

TriangleMesh MakeMug(PortableRng& rng) {
  const double R = rng.Uniform(0.032, 0.037), H = rng.Uniform(0.08, 0.11);
  const double a = rng.Uniform(0.018, 0.020);
  return MugMesh(R, H, 0.004, 0.006, kChamfer_m, a, 0.55 * H, 0.0045, kSegments);
}

// Prisms ----------------------------------------------------------------------------------

TriangleMesh MakeBox(PortableRng& rng) {
  const double W = rng.Uniform(0.04, 0.09), D = rng.Uniform(0.03, std::min(0.07, W));
  const double H = rng.Uniform(0.10, 0.24);
  return ExtrudePolygon(RoundedRectangle(W, D, 0.004), 0.0, H, 8);
}

TriangleMesh MakeCarton(PortableRng& rng) {
  const double W = rng.Uniform(0.055, 0.075), D = rng.Uniform(0.055, 0.075);
  const double hb = rng.Uniform(0.10, 0.19);
  return CartonMesh(W, D, hb, 0.5 * W * std::tan(35.0 * kPi / 180.0));
}

TriangleMesh MakeShape(const std::string& category, PortableRng& rng) {
  if (category == "bottle") return MakeBottle(rng);
  if (category == "can") return MakeCan(rng);
  if (category == "box") return MakeBox(rng);
  if (category == "jar") return MakeJar(rng);
  if (category == "mug") return MakeMug(rng);
  if (category == "cup") return MakeCup(rng);
  if (category == "bowl") return MakeBowl(rng);
  if (category == "carton") return MakeCarton(rng);
  throw std::invalid_argument("unknown object category: " + category);
}

// Name adjective from the aspect ratio height / width.
const char* AspectWord(const Eigen::Vector3d& size_m) {
  const double ratio = size_m.z() / std::max(size_m.x(), size_m.y());
  if (ratio >= 2.6) return "tall";
  if (ratio <= 1.1) return "wide";
  return "std";
}

std::uint64_t ShapeSeed(int category_index, bool eval, int index) {
  return 0x7C0FFEE000000000ULL ^ (static_cast<std::uint64_t>(category_index) << 16) ^
         (static_cast<std::uint64_t>(eval ? 1 : 0) << 8) ^ static_cast<std::uint64_t>(index);
}

nlohmann::ordered_json CatalogEntry(const GeneratedObject& o) {
  const ObjectDescriptor& d = o.descriptor;
  return {{"name", d.name},
          {"category", d.category},
          {"mesh", d.mesh_path},
          {"scale", d.scale},
          {"mass_kg", d.mass_kg},
          {"friction", d.friction},
          {"upright_axis", {d.upright_axis_O.x(), d.upright_axis_O.y(), d.upright_axis_O.z()}},
          {"size_m", {o.size_m.x(), o.size_m.y(), o.size_m.z()}}};
}

}  // namespace

const std::vector<std::string>& ObjectCategories() {
  static const std::vector<std::string> categories = [] {
    std::vector<std::string> c;
    for (const auto& f : kFamilies) c.push_back(f.category);
    return c;
  }();
  return categories;
}

GeneratedObject GenerateObject(const std::string& category, int index, bool eval,
                               std::uint64_t seed) {
  const Family& family = FindFamily(category);
  PortableRng rng(seed);
  GeneratedObject o;
  o.mesh = MakeShape(category, rng);
  if (!IsClosedOriented(o.mesh))
    throw std::logic_error("generated mesh is not closed: " + category);
  const Eigen::AlignedBox3d box = o.mesh.vertices_m.empty() ? Eigen::AlignedBox3d() : MeshBounds(o.mesh);
  o.size_m = (box.sizes() * 1e6).array().round() / 1e6;  // the OBJ files' micrometre precision
  // Mass from the family density, kept inside the catalog's range.
  const double mass = family.density_kg_m3 * MeshVolume(o.mesh);
  char name[96];
  std::snprintf(name, sizeof(name), "%s%s_%s_%02d", eval ? "eval_" : "", category.c_str(),
                AspectWord(o.size_m), index);
  o.split = eval ? "eval" : "train";
  o.descriptor.name = name;
  o.descriptor.category = category;
  o.descriptor.mesh_path = o.split + "/" + std::string(name) + ".obj";
  o.descriptor.scale = 1.0;
  o.descriptor.mass_kg = std::round(std::clamp(mass, kMinMass_kg, kMaxMass_kg) * 1e4) / 1e4;
  o.descriptor.friction = family.friction;
  o.descriptor.upright_axis_O = Eigen::Vector3d::UnitZ();
  return o;
}

std::vector<GeneratedObject> GenerateObjectSet() {
  std::vector<GeneratedObject> out;
  const auto& categories = ObjectCategories();
  // Train shapes first, then the held-out eval shapes (their own seed stream).
  for (bool eval : {false, true}) {
    const int per = eval ? kEvalShapesPerCategory : kTrainShapesPerCategory;
    for (size_t c = 0; c < categories.size(); ++c) {
      for (int i = 1; i <= per; ++i)
        out.push_back(GenerateObject(categories[c], i, eval, ShapeSeed(static_cast<int>(c), eval, i)));
    }
  }
  return out;
}

void WriteObjectAssets(const std::string& out_dir,
                       const std::function<void(const std::string&)>& progress) {
  namespace fs = std::filesystem;
  const std::vector<GeneratedObject> objects = GenerateObjectSet();
  std::error_code ec;
  for (const char* split : {"train", "eval"}) {
    fs::create_directories(fs::path(out_dir) / split, ec);
    if (ec) throw InputError(out_dir, "--out", "cannot create folder: " + ec.message());
  }
  nlohmann::ordered_json catalog = {{"schema", "twinpick.object_catalog"}, {"version", 1},
                                    {"train", nlohmann::ordered_json::array()},
                                    {"eval", nlohmann::ordered_json::array()}};
  // Each mesh file atomically, then the catalog that points at them.
  for (const GeneratedObject& o : objects) {
    const std::string path = (fs::path(out_dir) / o.descriptor.mesh_path).string();
    try {
      WriteFileAtomic(path, MeshToObjText(o.mesh, "twinpick generated object " + o.descriptor.name +
                                                      " (metres, base centre at origin, +Z up)"));
    } catch (const std::runtime_error& e) {
      throw InputError(out_dir, "--out", e.what());
    }
    catalog[o.split].push_back(CatalogEntry(o));
    if (progress) {
      char line[256];
      std::snprintf(line, sizeof(line), "%-28s %4zu triangles  %.3f kg  %.3f x %.3f x %.3f m",
                    o.descriptor.mesh_path.c_str(), o.mesh.faces.size(), o.descriptor.mass_kg,
                    o.size_m.x(), o.size_m.y(), o.size_m.z());
      progress(line);
    }
  }
  const std::string catalog_path = (fs::path(out_dir) / "catalog.json").string();
  try {
    WriteFileAtomic(catalog_path, catalog.dump(2) + "\n");
  } catch (const std::runtime_error& e) {
    throw InputError(out_dir, "--out", e.what());
  }
  if (progress) progress(catalog_path + ": " + std::to_string(objects.size()) + " objects");
}

}  // namespace twinpick::twin
