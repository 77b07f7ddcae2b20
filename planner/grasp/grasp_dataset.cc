// "TPGS" v1 sample files: little-endian binary writer and strict reader (docs/grasp_dataset.md).
#include "planner/grasp/grasp_dataset.h"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "twin/atomic_file.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

namespace fs = std::filesystem;
using twinpick::InputError;

constexpr char kMagic[4] = {'T', 'P', 'G', 'S'};
// Limits the reader enforces (and the writer checks, so that every written file reads back).
constexpr int kMaxSide = 256;
constexpr std::uint32_t kMaxNameBytes = 256;
constexpr std::uint32_t kMaxGrasps = 1000000;
constexpr std::uint32_t kMaxNegatives = 1000000;
constexpr int kMaxObjects = 64;
constexpr double kMaxWidth_m = 0.2;
constexpr double kMaxAbsCoord_m = 100.0;

// The host must be little-endian: the format is, and we copy bytes directly.
bool HostIsLittleEndian() {
  const std::uint16_t one = 1;
  unsigned char first = 0;
  std::memcpy(&first, &one, 1);
  return first == 1;
}

// Appends plain values to a byte string.
class ByteWriter {
 public:
  template <typename T>
  void Put(T value) {
    char bytes[sizeof(T)];
    std::memcpy(bytes, &value, sizeof(T));
    out_.append(bytes, sizeof(T));
  }
  void PutBytes(const void* data, std::size_t n) { out_.append(static_cast<const char*>(data), n); }
  const std::string& bytes() const { return out_; }

 private:
  std::string out_;
};

// Reads plain values from a byte string; throws InputError(path, field, "truncated") past the end.
class ByteReader {
 public:
  ByteReader(const std::string& path, const std::string& bytes) : path_(path), bytes_(bytes) {}
  template <typename T>
  T Get(const std::string& field) {
    Need(sizeof(T), field);
    T value;
    std::memcpy(&value, bytes_.data() + pos_, sizeof(T));
    pos_ += sizeof(T);
    return value;
  }
  void GetBytes(void* out, std::size_t n, const std::string& field) {
    Need(n, field);
    std::memcpy(out, bytes_.data() + pos_, n);
    pos_ += n;
  }
  double GetFinite(const std::string& field) {
    const double v = Get<double>(field);
    if (!std::isfinite(v)) throw InputError(path_, field, "non-finite value");
    return v;
  }
  std::size_t remaining() const { return bytes_.size() - pos_; }
  const std::string& path() const { return path_; }

 private:
  void Need(std::size_t n, const std::string& field) const {
    if (bytes_.size() - pos_ < n)
      throw InputError(path_, field, "file truncated (needs " + std::to_string(n) + " more bytes at offset " +
                                         std::to_string(pos_) + ", file has " + std::to_string(bytes_.size()) + ")");
  }
  const std::string& path_;
  const std::string& bytes_;
  std::size_t pos_ = 0;
};

// Every check the reader makes, applied before writing (the same messages).
void CheckGrid(const perception::TsdfGrid& grid, const std::string& path, const std::string& name) {
  if (grid.side < 1 || grid.side > kMaxSide)
    throw InputError(path, name + ".side", "is " + std::to_string(grid.side) + ", allowed 1.." + std::to_string(kMaxSide));
  if (!(std::isfinite(grid.voxel_m) && grid.voxel_m > 0.0 && grid.voxel_m <= 1.0))
    throw InputError(path, name + ".voxel_m", "must be finite in (0, 1] m");
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(grid.origin_W_m[a]) && std::abs(grid.origin_W_m[a]) <= kMaxAbsCoord_m))
      throw InputError(path, name + ".origin_W_m", "must be finite within +-100 m");
  const std::size_t n = static_cast<std::size_t>(grid.side) * grid.side * grid.side;
  if (grid.values.size() != n)
    throw InputError(path, name + ".values", "has " + std::to_string(grid.values.size()) + " values, side^3 = " +
                                                 std::to_string(n));
  for (float v : grid.values)
    if (!std::isfinite(v)) throw InputError(path, name + ".values", "non-finite value");
}

void CheckGrasp(const GraspLabel& g, const std::string& path, const std::string& field) {
  const Eigen::Vector3d p = g.X_WH.translation();
  for (int a = 0; a < 3; ++a)
    if (!(std::isfinite(p[a]) && std::abs(p[a]) <= kMaxAbsCoord_m))
      throw InputError(path, field + ".position", "must be finite within +-100 m");
  if (!g.X_WH.linear().allFinite()) throw InputError(path, field + ".quaternion", "non-finite rotation");
  if (!(std::isfinite(g.width_m) && g.width_m >= 0.0 && g.width_m <= kMaxWidth_m))
    throw InputError(path, field + ".width_m", "must be finite in [0, 0.2] m");
  if (!(std::isfinite(g.grs_N) && g.grs_N >= 0.0))
    throw InputError(path, field + ".grs_N", "must be finite and >= 0 N");
  if (g.mode != GraspMode::kPrecision && g.mode != GraspMode::kPower)
    throw InputError(path, field + ".mode", "must be 0 (precision) or 1 (power)");
}

void CheckSample(const GraspSample& s, const std::string& path) {
  if (s.scenario < 1 || s.scenario > 3) throw InputError(path, "scenario", "must be 1..3");
  if (s.num_objects < 0 || s.num_objects > kMaxObjects) throw InputError(path, "num_objects", "must be 0..64");
  if (s.target_index < 0 || (s.num_objects > 0 && s.target_index >= s.num_objects))
    throw InputError(path, "target_index", "must be in [0, num_objects)");
  if (s.target_name.size() > kMaxNameBytes) throw InputError(path, "target_name", "longer than 256 bytes");
  CheckGrid(s.scene, path, "scene");
  CheckGrid(s.target, path, "target");
  if (s.grasps.size() > kMaxGrasps) throw InputError(path, "num_grasps", "more than 1000000");
  for (std::size_t i = 0; i < s.grasps.size(); ++i) CheckGrasp(s.grasps[i], path, "grasps[" + std::to_string(i) + "]");
  if (s.negative_points_W_m.size() > kMaxNegatives) throw InputError(path, "num_negatives", "more than 1000000");
  for (std::size_t i = 0; i < s.negative_points_W_m.size(); ++i)
    for (int a = 0; a < 3; ++a)
      if (!(std::isfinite(s.negative_points_W_m[i][a]) && std::abs(s.negative_points_W_m[i][a]) <= kMaxAbsCoord_m))
        throw InputError(path, "negatives[" + std::to_string(i) + "]", "must be finite within +-100 m");
}

void PutGrid(ByteWriter& w, const perception::TsdfGrid& grid) {
  for (int a = 0; a < 3; ++a) w.Put<double>(grid.origin_W_m[a]);
  w.Put<double>(grid.voxel_m);
  w.Put<std::int32_t>(grid.side);
  w.PutBytes(grid.values.data(), grid.values.size() * sizeof(float));
}

perception::TsdfGrid GetGrid(ByteReader& r, const std::string& name) {
  perception::TsdfGrid grid;
  for (int a = 0; a < 3; ++a) grid.origin_W_m[a] = r.GetFinite(name + ".origin_W_m");
  grid.voxel_m = r.GetFinite(name + ".voxel_m");
  grid.side = r.Get<std::int32_t>(name + ".side");
  if (grid.side < 1 || grid.side > kMaxSide)
    throw InputError(r.path(), name + ".side", "is " + std::to_string(grid.side) + ", allowed 1.." + std::to_string(kMaxSide));
  grid.values.resize(static_cast<std::size_t>(grid.side) * grid.side * grid.side);
  r.GetBytes(grid.values.data(), grid.values.size() * sizeof(float), name + ".values");
  CheckGrid(grid, r.path(), name);
  return grid;
}

std::string ReadWholeFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the grasp sample file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

}  // namespace

int GrsBin(double grs_N) {
  int bin = 0;
  while (bin < kNumGrsBins - 1 && grs_N >= kGrsBinEdges_N[bin]) ++bin;
  return bin;
}

void WriteGraspSample(const GraspSample& sample, const std::string& path) {
  if (!HostIsLittleEndian()) throw InputError(path, "", "this writer needs a little-endian host");
  CheckSample(sample, path);
  ByteWriter w;
  // Header.
  w.PutBytes(kMagic, 4);
  w.Put<std::uint32_t>(kGraspSampleVersion);
  w.Put<std::uint64_t>(sample.seed);
  w.Put<std::int32_t>(sample.scenario);
  w.Put<std::int32_t>(sample.num_objects);
  w.Put<std::int32_t>(sample.target_index);
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(sample.target_name.size()));
  w.PutBytes(sample.target_name.data(), sample.target_name.size());
  // Volumes.
  PutGrid(w, sample.scene);
  PutGrid(w, sample.target);
  // Grasps: position, quaternion (w, x, y, z), width, GRS, valid, mode.
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(sample.grasps.size()));
  for (const GraspLabel& g : sample.grasps) {
    const Eigen::Vector3d p = g.X_WH.translation();
    Eigen::Quaterniond q(g.X_WH.rotation());
    q.normalize();
    if (q.w() < 0) q.coeffs() *= -1.0;  // canonical sign
    for (int a = 0; a < 3; ++a) w.Put<double>(p[a]);
    w.Put<double>(q.w());
    w.Put<double>(q.x());
    w.Put<double>(q.y());
    w.Put<double>(q.z());
    w.Put<double>(g.width_m);
    w.Put<double>(g.grs_N);
    w.Put<std::uint8_t>(g.valid ? 1 : 0);
    w.Put<std::uint8_t>(static_cast<std::uint8_t>(g.mode));
  }
  // Negative points.
  w.Put<std::uint32_t>(static_cast<std::uint32_t>(sample.negative_points_W_m.size()));
  for (const Eigen::Vector3d& p : sample.negative_points_W_m)
    for (int a = 0; a < 3; ++a) w.Put<double>(p[a]);
  try {
    twin::WriteFileAtomic(path, w.bytes());
  } catch (const std::runtime_error& e) {
    throw InputError(path, "", e.what());
  }
}

GraspSample ReadGraspSample(const std::string& path) {
  if (!HostIsLittleEndian()) throw InputError(path, "", "this reader needs a little-endian host");
  const std::string bytes = ReadWholeFile(path);
  ByteReader r(path, bytes);
  GraspSample s;
  // Header.
  char magic[4];
  r.GetBytes(magic, 4, "magic");
  if (std::memcmp(magic, kMagic, 4) != 0) throw InputError(path, "magic", "not a TPGS grasp sample file");
  const std::uint32_t version = r.Get<std::uint32_t>("version");
  if (version != kGraspSampleVersion)
    throw InputError(path, "version", "is " + std::to_string(version) + ", this reader knows version " +
                                          std::to_string(kGraspSampleVersion));
  s.seed = r.Get<std::uint64_t>("seed");
  s.scenario = r.Get<std::int32_t>("scenario");
  s.num_objects = r.Get<std::int32_t>("num_objects");
  s.target_index = r.Get<std::int32_t>("target_index");
  const std::uint32_t name_len = r.Get<std::uint32_t>("target_name.length");
  if (name_len > kMaxNameBytes) throw InputError(path, "target_name.length", "allowed 0..256");
  s.target_name.resize(name_len);
  r.GetBytes(s.target_name.data(), name_len, "target_name");
  if (s.scenario < 1 || s.scenario > 3) throw InputError(path, "scenario", "must be 1..3");
  if (s.num_objects < 0 || s.num_objects > kMaxObjects) throw InputError(path, "num_objects", "must be 0..64");
  if (s.target_index < 0 || (s.num_objects > 0 && s.target_index >= s.num_objects))
    throw InputError(path, "target_index", "must be in [0, num_objects)");
  // Volumes.
  s.scene = GetGrid(r, "scene");
  s.target = GetGrid(r, "target");
  // Grasps.
  const std::uint32_t num_grasps = r.Get<std::uint32_t>("num_grasps");
  if (num_grasps > kMaxGrasps) throw InputError(path, "num_grasps", "allowed 0..1000000");
  constexpr std::size_t kGraspBytes = 9 * sizeof(double) + 2;  // p, q, width, grs, valid, mode
  if (r.remaining() < num_grasps * kGraspBytes) throw InputError(path, "grasps", "file truncated");
  s.grasps.resize(num_grasps);
  for (std::uint32_t i = 0; i < num_grasps; ++i) {
    const std::string field = "grasps[" + std::to_string(i) + "]";
    GraspLabel& g = s.grasps[i];
    Eigen::Vector3d p;
    for (int a = 0; a < 3; ++a) p[a] = r.GetFinite(field + ".position");
    const double qw = r.GetFinite(field + ".quaternion");
    const double qx = r.GetFinite(field + ".quaternion");
    const double qy = r.GetFinite(field + ".quaternion");
    const double qz = r.GetFinite(field + ".quaternion");
    const Eigen::Quaterniond q(qw, qx, qy, qz);
    if (std::abs(q.norm() - 1.0) > 1e-6) throw InputError(path, field + ".quaternion", "not a unit quaternion");
    g.X_WH = Eigen::Isometry3d::Identity();
    g.X_WH.linear() = q.toRotationMatrix();
    g.X_WH.translation() = p;
    g.width_m = r.GetFinite(field + ".width_m");
    g.grs_N = r.GetFinite(field + ".grs_N");
    const std::uint8_t valid = r.Get<std::uint8_t>(field + ".valid");
    if (valid > 1) throw InputError(path, field + ".valid", "must be 0 or 1");
    g.valid = valid == 1;
    const std::uint8_t mode = r.Get<std::uint8_t>(field + ".mode");
    if (mode > 1) throw InputError(path, field + ".mode", "must be 0 (precision) or 1 (power)");
    g.mode = static_cast<GraspMode>(mode);
    CheckGrasp(g, path, field);
  }
  // Negatives.
  const std::uint32_t num_neg = r.Get<std::uint32_t>("num_negatives");
  if (num_neg > kMaxNegatives) throw InputError(path, "num_negatives", "allowed 0..1000000");
  if (r.remaining() < num_neg * 3 * sizeof(double)) throw InputError(path, "negatives", "file truncated");
  s.negative_points_W_m.resize(num_neg);
  for (std::uint32_t i = 0; i < num_neg; ++i)
    for (int a = 0; a < 3; ++a) s.negative_points_W_m[i][a] = r.GetFinite("negatives[" + std::to_string(i) + "]");
  CheckSample(s, path);
  if (r.remaining() != 0)
    throw InputError(path, "end", std::to_string(r.remaining()) + " unexpected bytes after the negative points");
  return s;
}

std::vector<std::string> ListGraspSamples(const std::string& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) throw InputError(dir, "", "grasp sample folder not found");
  std::vector<std::string> files;
  for (const auto& entry : fs::directory_iterator(dir, ec)) {
    const std::string name = entry.path().filename().string();
    // Skip hidden names: the atomic writer's temporary files start with '.'.
    if (name.empty() || name[0] == '.') continue;
    if (entry.is_regular_file() && entry.path().extension() == ".tpgs") files.push_back(entry.path().string());
  }
  std::sort(files.begin(), files.end());
  return files;
}

}  // namespace twinpick::planner::grasp
