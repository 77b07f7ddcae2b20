#include "twin/wide_object_set.h"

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
#include "twin/object_json.h"
#include "twin/scene_random.h"

namespace twinpick::twin {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kSegments = 32;         // facets around a surface of revolution
constexpr double kChamfer_m = 0.003;  // base chamfer of turned shapes
constexpr double kMinMass_kg = 0.03;
constexpr double kMaxMass_kg = 1.5;

// Per-family constants: nominal density of the enclosed mesh volume, sliding friction, and the
// primary parameter the split is made on.
struct WideFamily {
  const char* category;
  double density_kg_m3;
  double friction;
  const char* primary_parameter;
};
const WideFamily kWideFamilies[] = {
    {"box", 300.0, 0.8, "height / footprint (log, 0.25..4)"},
    {"cylinder", 800.0, 0.6, "height / diameter (0.5..3.5)"},
    {"bottle", 450.0, 0.7, "height (0.12..0.28 m)"},
    {"jar", 700.0, 0.7, "height (0.06..0.16 m)"},
    {"fruit", 900.0, 0.8, "radius (0.020..0.037 m)"},
    {"mug", 2300.0, 0.7, "outer radius (0.028..0.038 m)"},
    {"bowl", 2000.0, 0.7, "rim radius (0.030..0.038 m)"},
    {"cup", 1100.0, 0.7, "height (0.06..0.14 m)"},
    {"carton", 600.0, 0.8, "body height (0.06..0.20 m)"},
    {"torus", 1200.0, 0.7, "ring radius (0.020..0.026 m)"},
    {"rock", 2400.0, 0.8, "size (0.020..0.045 m)"},
    {"rock_nonconvex", 2400.0, 0.8, "size (0.020..0.045 m)"},
    {"lpart", 900.0, 0.6, "leg length (0.06..0.16 m)"},
    {"tpart", 900.0, 0.6, "bar length (0.08..0.16 m)"},
};

const WideFamily& FindWideFamily(const std::string& category) {
  for (const auto& f : kWideFamilies)
    if (category == f.category) return f;
  throw std::invalid_argument("unknown wide object category: " + category);
}

// The normalised primary parameter: the held-out band for eval, the rest of [0, 1) for train.
double DrawPrimary(PortableRng& rng, bool eval) {
  const double t = rng.Uniform01();
  if (eval) return kWideHeldOutLow + (kWideHeldOutHigh - kWideHeldOutLow) * t;
  const double below = kWideHeldOutLow, above = 1.0 - kWideHeldOutHigh;
  const double s = t * (below + above);
  return s < below ? s : kWideHeldOutHigh + (s - below);
}

double Lerp(double lo, double hi, double u) { return lo + (hi - lo) * u; }

// A smooth random field on the unit sphere: a sum of cosines of random directions.
struct SphereNoise {
  std::vector<Eigen::Vector3d> omega;
  std::vector<double> phase, amplitude;
  SphereNoise(PortableRng& rng, int terms, double freq_lo, double freq_hi, double amp) {
    for (int k = 0; k < terms; ++k) {
      Eigen::Vector3d w(rng.Uniform(-1, 1), rng.Uniform(-1, 1), rng.Uniform(-1, 1));
      if (w.norm() < 1e-3) w = Eigen::Vector3d::UnitX();
      omega.push_back(w.normalized() * rng.Uniform(freq_lo, freq_hi));
      phase.push_back(rng.Uniform(0, 2 * kPi));
      amplitude.push_back(amp * rng.Uniform(0.5, 1.0) / std::sqrt(static_cast<double>(terms)));
    }
  }
  double operator()(const Eigen::Vector3d& d) const {
    double s = 0.0;
    for (size_t k = 0; k < omega.size(); ++k) s += amplitude[k] * std::cos(omega[k].dot(d) + phase[k]);
    return s;
  }
};

// A UV sphere with each vertex at semi-axes * (1 + noise(direction)), its bottom flattened at
// `flat_fraction` of the height (so it rests), then moved to base-centre origin.
TriangleMesh DeformedSphere(const Eigen::Vector3d& semi_axes_m, const SphereNoise& noise,
                            double flat_fraction) {
  std::vector<ProfilePoint> unit;
  const int rings = 14;
  for (int i = 0; i <= rings; ++i) {
    const double a = kPi * i / rings;  // from the bottom pole up
    unit.push_back({i == 0 || i == rings ? 0.0 : std::sin(a), -std::cos(a)});
  }
  TriangleMesh mesh = RevolveProfile(unit, 24);
  for (auto& v : mesh.vertices_m) {
    const Eigen::Vector3d d = v.normalized();
    v = semi_axes_m.cwiseProduct(d) * std::max(0.5, 1.0 + noise(d));
  }
  double z_min = 1e9, z_max = -1e9;
  for (const auto& v : mesh.vertices_m) z_min = std::min(z_min, v.z()), z_max = std::max(z_max, v.z());
  const double z_cut = z_min + flat_fraction * (z_max - z_min);
  for (auto& v : mesh.vertices_m) v.z() = std::max(v.z(), z_cut);
  return mesh;
}


// Families ---------------------------------------------------------------------------------

TriangleMesh MakeBox(PortableRng& rng, double u) {
  const double W = rng.Uniform(0.04, 0.16), D = rng.Uniform(0.025, std::min(0.075, W));
  const double aspect = std::exp(Lerp(std::log(0.25), std::log(4.0), u));
  const double H = std::clamp(aspect * std::max(W, D), 0.02, 0.26);
  const double rc = rng.Uniform(0.001, 0.008);
  return ExtrudePolygon(RoundedRectangle(W, D, std::min(rc, 0.3 * D)), 0.0, H, 8);
}

TriangleMesh MakeCylinder(PortableRng& rng, double u) {
  const double R = rng.Uniform(0.02, 0.038), H = std::clamp(Lerp(0.5, 3.5, u) * 2 * R, 0.03, 0.2);
  const double c = std::min(kChamfer_m, 0.2 * H), rim = rng.Uniform(0.0, 0.003);
  // Chamfered base, straight wall, an optional recessed lid.
  return RevolveProfile({{0, 0}, {R - c, 0}, {R, c}, {R, H - c}, {R - c, H}, {R - c - 0.001, H},
                         {R - c - 0.002, H - rim}, {0, H - rim}},
                        kSegments);
}

TriangleMesh MakeBottle(PortableRng& rng, double u) {
  const double H = Lerp(0.12, 0.28, u), R = rng.Uniform(0.022, 0.038);
  const double rn = rng.Uniform(0.009, std::min(0.016, 0.7 * R)), body = rng.Uniform(0.40, 0.70) * H;
  const double cap_h = rng.Uniform(0.01, 0.03), cap_dr = rng.Uniform(0.0, 0.004);
  const double shoulder_top = body + rng.Uniform(0.3, 0.8) * (H - cap_h - body);
  std::vector<ProfilePoint> p = {{0, 0}, {R - kChamfer_m, 0}, {R, kChamfer_m}, {R, body}};
  // Cosine shoulder from the body radius to the neck radius.
  for (int k = 1; k <= 6; ++k) {
    const double t = k / 6.0;
    p.push_back({rn + (R - rn) * 0.5 * (1.0 + std::cos(kPi * t)), body + t * (shoulder_top - body)});
  }
  // Neck, then a cap up to 4 mm wider than the neck.
  p.insert(p.end(), {{rn, H - cap_h}, {rn + cap_dr, H - cap_h}, {rn + cap_dr, H - 0.001},
                     {rn + cap_dr - 0.001, H}, {0, H}});
  return RevolveProfile(p, kSegments);
}

TriangleMesh MakeJar(PortableRng& rng, double u) {
  const double H = Lerp(0.06, 0.16, u), R = rng.Uniform(0.025, 0.038), lid = rng.Uniform(0.012, 0.025);
  const double c = kChamfer_m;
  // Body, a short shoulder into the thread, a lid slightly narrower than the body.
  return RevolveProfile({{0, 0}, {R - c, 0}, {R, c}, {R, H - lid - 0.007}, {R - 0.004, H - lid},
                         {R - 0.001, H - lid}, {R - 0.001, H - 0.002}, {R - 0.003, H}, {0, H}},
                        kSegments);
}

TriangleMesh MakeFruit(PortableRng& rng, double u) {
  const double R = Lerp(0.020, 0.037, u);
  const Eigen::Vector3d axes(R * rng.Uniform(0.9, 1.0), R * rng.Uniform(0.85, 1.0), R * rng.Uniform(0.8, 1.25));
  const SphereNoise noise(rng, 6, 1.0, 3.0, rng.Uniform(0.0, 0.10));
  return DeformedSphere(axes, noise, rng.Uniform(0.04, 0.10));
}

TriangleMesh MakeMug(PortableRng& rng, double u) {
  const double R = Lerp(0.028, 0.038, u), H = rng.Uniform(0.07, 0.12);
  const double t = rng.Uniform(0.003, 0.005);
  const double a = rng.Uniform(0.014, std::min(0.024, 0.4 * H)), zc = rng.Uniform(0.45, 0.6) * H;
  const double tube_r = rng.Uniform(0.0035, 0.006);
  return MugMesh(R, H, t, 0.006, kChamfer_m, a, zc, tube_r, kSegments);
}

TriangleMesh MakeBowl(PortableRng& rng, double u) {
  const double rt = Lerp(0.030, 0.038, u), rb = rng.Uniform(0.018, rt - 0.008);
  const double H = rng.Uniform(0.04, 0.07), t = rng.Uniform(0.003, 0.005);
  return BowlMesh(rb, rt, H, t, 0.005, kSegments);
}

TriangleMesh MakeCup(PortableRng& rng, double u) {
  const double H = Lerp(0.06, 0.14, u), rb = rng.Uniform(0.02, 0.03), rt = rng.Uniform(std::max(rb, 0.03), 0.04);
  const double t = 0.0025, tb = 0.004;
  // Tapered open vessel: outer wall up, over the rim, inner wall down to the inner floor.
  return RevolveProfile({{0, 0}, {rb - kChamfer_m, 0}, {rb, kChamfer_m}, {rt, H}, {rt - t, H},
                         {rb - t, tb}, {0, tb}},
                        kSegments);
}

TriangleMesh MakeCarton(PortableRng& rng, double u) {
  const double W = rng.Uniform(0.05, 0.075), D = rng.Uniform(0.05, 0.075), hb = Lerp(0.06, 0.20, u);
  const double hr = 0.5 * W * std::tan(rng.Uniform(25.0, 40.0) * kPi / 180.0);
  return CartonMesh(W, D, hb, hr);
}

TriangleMesh MakeTorus(PortableRng& rng, double u) {
  // A ring with an elliptical tube, taller than wide (a tape roll, a donut, a toy ring), grasped
  // across the whole ring (at most 76 mm) with its tube at least 34 mm tall, so the pads reach
  // it above the table's clearance.
  const double Rc = Lerp(0.020, 0.026, u), rx = rng.Uniform(0.010, std::min(0.014, 0.038 - Rc));
  const double rz = rng.Uniform(0.017, 0.022);
  // An ellipse profile (counter-clockwise in (r, z)) revolved; the repeated first point is welded.
  std::vector<ProfilePoint> p;
  for (int k = 0; k <= 16; ++k) {
    const double t = -kPi + 2 * kPi * (k % 16) / 16.0;
    p.push_back({Rc + rx * std::cos(t), rz + rz * std::sin(t)});
  }
  TriangleMesh mesh = RevolveProfile(p, kSegments);
  WeldIdenticalVertices(mesh);
  return mesh;
}

TriangleMesh MakeRock(PortableRng& rng, double u, bool nonconvex) {
  const double a = Lerp(0.020, 0.045, u);
  // Height semi-axis at least 22 mm: flatter stones slip under the 2F-85's fingertips.
  const Eigen::Vector3d axes(a * rng.Uniform(0.7, 1.0), std::min(0.036, a * rng.Uniform(0.55, 0.9)),
                             std::max(0.022, a * rng.Uniform(0.45, 0.9)));
  const SphereNoise noise = nonconvex ? SphereNoise(rng, 8, 3.0, 5.5, rng.Uniform(0.15, 0.25))
                                      : SphereNoise(rng, 6, 0.8, 2.0, rng.Uniform(0.05, 0.12));
  return DeformedSphere(axes, noise, rng.Uniform(0.08, 0.2));
}

// A box from its XY corners and its height range.
CollisionBox BoxFromCorners(const Eigen::Vector2d& lo, const Eigen::Vector2d& hi, double z0, double z1) {
  CollisionBox b;
  b.centre_O_m = Eigen::Vector3d(0.5 * (lo.x() + hi.x()), 0.5 * (lo.y() + hi.y()), 0.5 * (z0 + z1));
  b.half_size_m = Eigen::Vector3d(0.5 * (hi.x() - lo.x()), 0.5 * (hi.y() - lo.y()), 0.5 * (z1 - z0));
  return b;
}

TriangleMesh MakeLPart(PortableRng& rng, double u, std::vector<CollisionBox>* boxes) {
  const double a = Lerp(0.06, 0.16, u), b = rng.Uniform(0.05, a), t = rng.Uniform(0.02, 0.05);
  const double h = rng.Uniform(0.015, 0.05);
  // L outline in XY (counter-clockwise), fanned from the corner square; centred on its box.
  std::vector<Eigen::Vector2d> poly = {{0, 0}, {a, 0}, {a, t}, {t, t}, {t, b}, {0, b}};
  const Eigen::Vector2d shift(a / 2, b / 2);
  for (auto& p : poly) p -= shift;
  // Its two boxes: the leg along x (with the corner), the leg along y above it.
  boxes->push_back(BoxFromCorners(Eigen::Vector2d(0, 0) - shift, Eigen::Vector2d(a, t) - shift, 0.0, h));
  boxes->push_back(BoxFromCorners(Eigen::Vector2d(0, t) - shift, Eigen::Vector2d(t, b) - shift, 0.0, h));
  return ExtrudePolygonFrom(poly, Eigen::Vector2d(t / 2 - a / 2, t / 2 - b / 2), 0.0, h, 2);
}

TriangleMesh MakeTPart(PortableRng& rng, double u, std::vector<CollisionBox>* boxes) {
  const double w = Lerp(0.08, 0.16, u), s = rng.Uniform(0.05, 0.12);
  const double tb = rng.Uniform(0.02, 0.045), ts = rng.Uniform(0.02, 0.045), h = rng.Uniform(0.015, 0.05);
  // T outline: the stem from y = 0 up into the bar across the top; fanned from the junction.
  std::vector<Eigen::Vector2d> poly = {{-ts / 2, 0}, {ts / 2, 0},       {ts / 2, s},      {w / 2, s},
                                       {w / 2, s + tb}, {-w / 2, s + tb}, {-w / 2, s}, {-ts / 2, s}};
  const double yc = 0.5 * (s + tb);
  for (auto& p : poly) p.y() -= yc;
  // Its two boxes: the stem, the bar across its top.
  boxes->push_back(BoxFromCorners({-ts / 2, -yc}, {ts / 2, s - yc}, 0.0, h));
  boxes->push_back(BoxFromCorners({-w / 2, s - yc}, {w / 2, s + tb - yc}, 0.0, h));
  return ExtrudePolygonFrom(poly, Eigen::Vector2d(0, s + tb / 2 - yc), 0.0, h, 2);
}

// One shape of a family; the L- and T-parts also give the boxes they are made of.
TriangleMesh MakeWideShape(const std::string& category, PortableRng& rng, double u, std::vector<CollisionBox>* boxes) {
  if (category == "box") return MakeBox(rng, u);
  if (category == "cylinder") return MakeCylinder(rng, u);
  if (category == "bottle") return MakeBottle(rng, u);
  if (category == "jar") return MakeJar(rng, u);
  if (category == "fruit") return MakeFruit(rng, u);
  if (category == "mug") return MakeMug(rng, u);
  if (category == "bowl") return MakeBowl(rng, u);
  if (category == "cup") return MakeCup(rng, u);
  if (category == "carton") return MakeCarton(rng, u);
  if (category == "torus") return MakeTorus(rng, u);
  if (category == "rock") return MakeRock(rng, u, false);
  if (category == "rock_nonconvex") return MakeRock(rng, u, true);
  if (category == "lpart") return MakeLPart(rng, u, boxes);
  if (category == "tpart") return MakeTPart(rng, u, boxes);
  throw std::invalid_argument("unknown wide object category: " + category);
}

// Move the mesh (and its collision boxes) so that its lowest point is at z = 0 and its footprint
// box is centred on 0.
void ToBaseCentreOrigin(TriangleMesh& mesh, std::vector<CollisionBox>& boxes) {
  const Eigen::AlignedBox3d box = MeshBounds(mesh);
  const Eigen::Vector3d shift(-box.center().x(), -box.center().y(), -box.min().z());
  for (auto& v : mesh.vertices_m) v += shift;
  for (auto& b : boxes) b.centre_O_m += shift;
}

std::uint64_t WideShapeSeed(int family_index, bool eval, int index) {
  return 0x51DEB0A700000000ULL ^ (static_cast<std::uint64_t>(family_index) << 16) ^
         (static_cast<std::uint64_t>(eval ? 1 : 0) << 8) ^ static_cast<std::uint64_t>(index);
}

struct WideEntry {
  GeneratedObject object;
  double u_primary = 0.0;
};

}  // namespace

const std::vector<WideFamilyInfo>& WideFamilies() {
  static const std::vector<WideFamilyInfo> families = [] {
    std::vector<WideFamilyInfo> f;
    for (const auto& w : kWideFamilies) f.push_back({w.category, w.primary_parameter});
    return f;
  }();
  return families;
}

GeneratedObject GenerateWideObject(const std::string& category, int index, bool eval,
                                   std::uint64_t seed, double* u_primary) {
  const WideFamily& family = FindWideFamily(category);
  PortableRng rng(seed);
  const double u = DrawPrimary(rng, eval);
  if (u_primary) *u_primary = u;
  GeneratedObject o;
  std::vector<CollisionBox>& boxes = o.descriptor.collision_boxes;
  o.mesh = MakeWideShape(category, rng, u, &boxes);
  ToBaseCentreOrigin(o.mesh, boxes);
  // Blobs whose noise grew them past the 2F-85's stroke in both horizontal directions shrink
  // until one fits (66 mm: the 80 mm usable stroke less the bumps of the surface), so every object is graspable.
  if (category == "fruit" || category == "rock" || category == "rock_nonconvex") {
    const Eigen::Vector3d size = MeshBounds(o.mesh).sizes();
    const double fit = 0.066 / std::min(size.x(), size.y());
    if (fit < 1.0)
      for (auto& v : o.mesh.vertices_m) v *= fit;
  }
  // Round to the OBJ files' micrometre precision so the file and the memory agree.
  for (auto& v : o.mesh.vertices_m) v = (v * 1e6).array().round() / 1e6;
  for (auto& b : boxes)
    for (Eigen::Vector3d* x : {&b.centre_O_m, &b.half_size_m}) *x = (*x * 1e6).array().round() / 1e6;
  if (!IsClosedOriented(o.mesh)) throw std::logic_error("generated mesh is not closed: " + category);
  o.size_m = MeshBounds(o.mesh).sizes();
  // Mass from the family density with a random fill / material factor, inside the range.
  const double mass = family.density_kg_m3 * rng.Uniform(0.7, 1.3) * MeshVolume(o.mesh);
  char name[96];
  std::snprintf(name, sizeof(name), "w_%s%s_%02d", eval ? "eval_" : "", category.c_str(), index);
  o.split = eval ? "eval" : "train";
  o.descriptor.name = name;
  o.descriptor.category = category;
  o.descriptor.mesh_path = o.split + "/" + std::string(name) + ".obj";
  o.descriptor.scale = 1.0;
  o.descriptor.mass_kg = std::round(std::clamp(mass, kMinMass_kg, kMaxMass_kg) * 1e4) / 1e4;
  o.descriptor.friction = std::round(family.friction * rng.Uniform(0.85, 1.15) * 100) / 100;
  o.descriptor.upright_axis_O = Eigen::Vector3d::UnitZ();
  return o;
}

std::vector<GeneratedObject> GenerateWideObjectSet() {
  std::vector<GeneratedObject> out;
  // Train shapes first, then the held-out ones (their own seeds and parameter band).
  for (bool eval : {false, true}) {
    const int per = eval ? kWideEvalPerFamily : kWideTrainPerFamily;
    for (size_t f = 0; f < std::size(kWideFamilies); ++f)
      for (int i = 1; i <= per; ++i)
        out.push_back(GenerateWideObject(kWideFamilies[f].category, i, eval,
                                         WideShapeSeed(static_cast<int>(f), eval, i)));
  }
  return out;
}

void WriteWideObjectAssets(const std::string& out_dir,
                           const std::function<void(const std::string&)>& progress) {
  namespace fs = std::filesystem;
  std::error_code ec;
  for (const char* split : {"train", "eval"}) {
    fs::create_directories(fs::path(out_dir) / split, ec);
    if (ec) throw InputError(out_dir, "--out", "cannot create folder: " + ec.message());
  }
  nlohmann::ordered_json catalog = {{"schema", "twinpick.object_catalog"}, {"version", 1},
                                    {"generator", "twinpick objects --set wide"},
                                    {"held_out_band", {kWideHeldOutLow, kWideHeldOutHigh}},
                                    {"train", nlohmann::ordered_json::array()},
                                    {"eval", nlohmann::ordered_json::array()}};
  int count = 0;
  // Each mesh file atomically, then the catalog that points at them.
  for (bool eval : {false, true}) {
    const int per = eval ? kWideEvalPerFamily : kWideTrainPerFamily;
    for (size_t f = 0; f < std::size(kWideFamilies); ++f) {
      for (int i = 1; i <= per; ++i) {
        double u = 0.0;
        const GeneratedObject o = GenerateWideObject(kWideFamilies[f].category, i, eval,
                                                     WideShapeSeed(static_cast<int>(f), eval, i), &u);
        const ObjectDescriptor& d = o.descriptor;
        const std::string path = (fs::path(out_dir) / d.mesh_path).string();
        try {
          WriteFileAtomic(path, MeshToObjText(o.mesh, "twinpick wide object " + d.name +
                                                          " (metres, base centre at origin, +Z up)"));
        } catch (const std::runtime_error& e) {
          throw InputError(out_dir, "--out", e.what());
        }
        catalog[o.split].push_back(
            {{"name", d.name}, {"category", d.category}, {"mesh", d.mesh_path}, {"scale", d.scale},
             {"mass_kg", d.mass_kg}, {"friction", d.friction},
             {"upright_axis", {0.0, 0.0, 1.0}},
             {"size_m", {o.size_m.x(), o.size_m.y(), o.size_m.z()}},
             {"primary_parameter", kWideFamilies[f].primary_parameter},
             {"u_primary", std::round(u * 1e4) / 1e4}});
        if (!d.collision_boxes.empty()) catalog[o.split].back()["collision_boxes"] = CollisionBoxesJson(d.collision_boxes);
        ++count;
        if (progress) {
          char line[256];
          std::snprintf(line, sizeof(line), "%-32s %5zu triangles  %.3f kg  %.3f x %.3f x %.3f m  u %.3f",
                        d.mesh_path.c_str(), o.mesh.faces.size(), d.mass_kg, o.size_m.x(), o.size_m.y(),
                        o.size_m.z(), u);
          progress(line);
        }
      }
    }
  }
  const std::string catalog_path = (fs::path(out_dir) / "catalog.json").string();
  try {
    WriteFileAtomic(catalog_path, catalog.dump(2) + "\n");
  } catch (const std::runtime_error& e) {
    throw InputError(out_dir, "--out", e.what());
  }
  if (progress) progress(catalog_path + ": " + std::to_string(count) + " objects");
}

}  // namespace twinpick::twin
