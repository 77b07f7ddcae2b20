#include "twin/render/frame_io.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <nlohmann/json.hpp>

#include "twin/atomic_file.h"
#include "common/input_error.h"
#include "twin/object_json.h"
#include "twin/render/media_module.h"

namespace twinpick::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using twinpick::InputError;

constexpr int kMaxImageSide_px = 16384;   // largest width / height accepted
constexpr double kRigidTolerance = 1e-4;  // |R^T R - I| entries and |last row - (0 0 0 1)|
constexpr double kMinNorm = 1e-9;         // quaternion / axis norms below this count as zero

// "<dir>/<name>" as the error messages and the writers spell it.
std::string PathIn(const std::string& dir, const std::string& name) { return (fs::path(dir) / name).string(); }

// OpenCV type as text ("32FC1", "8UC3") for error messages.
std::string TypeName(const cv::Mat& m) {
  static const char* kDepths[] = {"8U", "8S", "16U", "16S", "32S", "32F", "64F", "16F"};
  return std::string(kDepths[m.depth()]) + "C" + std::to_string(m.channels());
}

std::string SizeText(int w, int h) { return std::to_string(w) + "x" + std::to_string(h) + " px"; }

std::string Num(double x) {
  std::ostringstream s;
  s << x;
  return s.str();
}

// A camera name is a file-name prefix: 1..64 characters of [A-Za-z0-9_.-], not starting with '.'.
void CheckCameraName(const std::string& name, const std::string& source, const std::string& field) {
  bool ok = !name.empty() && name.size() <= 64 && name[0] != '.';
  for (const char c : name) ok = ok && (std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == '.');
  if (!ok)
    throw InputError(source, field, "camera name '" + name + "' must be 1..64 characters of [A-Za-z0-9_.-], not starting with '.'");
}

// Intrinsics: image size 1..kMaxImageSide_px, finite focal lengths > 0, principal point inside the image
// ([-0.5, W - 0.5] x [-0.5, H - 0.5] px: pixel centres sit at integer coordinates).
void CheckIntrinsics(const CameraIntrinsics& k, const std::string& source) {
  const auto side = [&](int v, const char* field) {
    if (v < 1 || v > kMaxImageSide_px)
      throw InputError(source, field, "value " + std::to_string(v) + " outside the allowed range [1, " +
                                          std::to_string(kMaxImageSide_px) + "] px");
  };
  side(k.width_px, "width_px");
  side(k.height_px, "height_px");
  const auto focal = [&](double f, const char* field) {
    if (!std::isfinite(f) || f <= 0.0) throw InputError(source, field, "value " + Num(f) + " not allowed; must be finite > 0 px");
  };
  focal(k.fx_px, "fx_px");
  focal(k.fy_px, "fy_px");
  const auto centre = [&](double c, int side_px, const char* field, const char* side_name) {
    const double hi = side_px - 0.5;
    if (!std::isfinite(c) || c < -0.5 || c > hi)
      throw InputError(source, field, "value " + Num(c) + " outside the image: allowed [-0.5, " + Num(hi) + "] px (" +
                                          side_name + " - 0.5; pixel centres at integer coordinates)");
  };
  centre(k.cx_px, k.width_px, "cx_px", "width_px");
  centre(k.cy_px, k.height_px, "cy_px", "height_px");
}

// X (4x4) must be rigid: finite, rotation orthonormal with det +1 within kRigidTolerance, last row 0 0 0 1.
void CheckRigid(const Eigen::Matrix4d& X, const std::string& source, const std::string& field) {
  if (!X.allFinite()) throw InputError(source, field, "must be 16 finite numbers (row-major 4x4)");
  const Eigen::Vector4d last_row = X.row(3).transpose();
  if ((last_row - Eigen::Vector4d(0, 0, 0, 1)).cwiseAbs().maxCoeff() > kRigidTolerance)
    throw InputError(source, field, "last row must be 0 0 0 1 (within 1e-4), got " + Num(last_row[0]) + " " +
                                        Num(last_row[1]) + " " + Num(last_row[2]) + " " + Num(last_row[3]));
  const Eigen::Matrix3d R = X.topLeftCorner<3, 3>();
  const double off = (R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff();
  if (off > kRigidTolerance || R.determinant() < 0.0)
    throw InputError(source, field, "not rigid: the rotation block must be orthonormal with det +1 (|R^T R - I| <= 1e-4), got |R^T R - I| = " +
                                        Num(off) + ", det = " + Num(R.determinant()));
}

// Depth values: finite >= 0 everywhere (0 = no return); the first bad pixel is named.
void CheckDepthValues(const cv::Mat& depth_m, const std::string& source) {
  int bad = 0, bad_u = -1, bad_v = -1;
  float bad_value = 0.0f;
  for (int v = 0; v < depth_m.rows; ++v) {
    const float* row = depth_m.ptr<float>(v);
    for (int u = 0; u < depth_m.cols; ++u) {
      if (std::isfinite(row[u]) && row[u] >= 0.0f) continue;
      if (bad++ == 0) bad_u = u, bad_v = v, bad_value = row[u];
    }
  }
  if (bad == 0) return;
  const std::string what = std::isnan(bad_value) ? "NaN" : std::isinf(bad_value) ? "infinite" : "negative (" + Num(bad_value) + " m)";
  throw InputError(source, "depth_m", "pixel (" + std::to_string(bad_u) + ", " + std::to_string(bad_v) + ") is " + what +
                                          "; allowed: finite >= 0, 0 = no return (" + std::to_string(bad) + " such pixel(s))");
}

// An image's size must be w x h; other_what names where w x h came from.
void CheckSize(const cv::Mat& image, int w, int h, const std::string& source, const std::string& other_what) {
  if (image.cols != w || image.rows != h)
    throw InputError(source, "size", "image is " + SizeText(image.cols, image.rows) + " but " + other_what + " is " +
                                         SizeText(w, h) + "; they must match");
}

// A frame that can be written: known camera name, consistent images, valid intrinsics and pose, valid depth.
void CheckFrameToWrite(const SensorFrame& f, const std::string& dir) {
  CheckCameraName(f.camera_name, dir, "camera_name");
  const std::string cam = f.camera_name;
  const std::string json_path = PathIn(dir, cam + "_camera.json");
  CheckIntrinsics(f.intrinsics, json_path);
  CheckRigid(f.X_WC.matrix(), json_path, "X_WC");
  const std::string depth_path = PathIn(dir, cam + "_depth_m.tiff");
  if (f.depth_m.empty() || f.depth_m.type() != CV_32FC1)
    throw InputError(depth_path, "depth_m", "must be a non-empty CV_32FC1 image (metres), got " + TypeName(f.depth_m));
  CheckSize(f.depth_m, f.intrinsics.width_px, f.intrinsics.height_px, depth_path, "the intrinsics' width_px x height_px");
  CheckDepthValues(f.depth_m, depth_path);
  const std::string mask_path = PathIn(dir, cam + "_mask.png");
  if (f.mask.empty() || f.mask.type() != CV_16UC1)
    throw InputError(mask_path, "mask", "must be a non-empty CV_16UC1 label image, got " + TypeName(f.mask));
  CheckSize(f.mask, f.depth_m.cols, f.depth_m.rows, mask_path, "the depth image");
  if (!f.rgb.empty()) {
    const std::string rgb_path = PathIn(dir, cam + "_rgb.png");
    if (f.rgb.type() != CV_8UC3) throw InputError(rgb_path, "rgb", "must be CV_8UC3 (BGR), got " + TypeName(f.rgb));
    CheckSize(f.rgb, f.depth_m.cols, f.depth_m.rows, rgb_path, "the depth image");
  }
}

// The output folder: created when missing; an existing non-folder is an error.
void PrepareOutputDir(const std::string& dir) {
  std::error_code ec;
  if (fs::exists(dir, ec) && !fs::is_directory(dir, ec))
    throw InputError(dir, "", "output folder exists and is not a directory");
  fs::create_directories(dir, ec);
  if (ec || !fs::is_directory(dir)) throw InputError(dir, "", "cannot create output folder: " + ec.message());
}

// One output file staged under a temporary name; Commit() renames it into place.
struct StagedFile {
  std::unique_ptr<twin::AtomicOutputPath> out;
  void StageImage(const std::string& path, const cv::Mat& image) {
    out = std::make_unique<twin::AtomicOutputPath>(path);
    bool ok = false;
    try {
      ok = MediaModule().write_image(out->temp_path(), image);
    } catch (const cv::Exception& e) {
      throw std::runtime_error("cannot write image " + path + ": " + e.what());
    }
    if (!ok) throw std::runtime_error("cannot write image " + path);
  }
  void StageText(const std::string& path, const std::string& text) {
    out = std::make_unique<twin::AtomicOutputPath>(path);
    std::ofstream s(out->temp_path(), std::ios::binary | std::ios::trunc);
    s << text;
    s.close();
    if (!s) throw std::runtime_error("cannot write " + path);
  }
};

// A JSON image side: an integer in [1, kMaxImageSide_px] px.
int JsonImageSide(const json& j, const std::string& key, const std::string& source) {
  const json& v = twin::JsonRequired(j, key, source, "");
  const std::string range = "[1, " + std::to_string(kMaxImageSide_px) + "] px";
  if (!v.is_number_integer()) throw InputError(source, key, "must be an integer in " + range);
  const long long x = v.get<long long>();
  if (x < 1 || x > kMaxImageSide_px)
    throw InputError(source, key, "value " + std::to_string(x) + " outside the allowed range " + range);
  return static_cast<int>(x);
}

// A JSON number that must be finite; null (NaN as nlohmann writes it) names the field.
double JsonFinite(const json& j, const std::string& key, const std::string& source, const std::string& range) {
  const json& v = twin::JsonRequired(j, key, source, "");
  if (!v.is_number() || !std::isfinite(v.get<double>()))
    throw InputError(source, key, "must be a finite number, " + range + " (NaN is stored as null)");
  return v.get<double>();
}

// Reads an image file (IMREAD_UNCHANGED keeps its bit depth and channels); missing or undecodable files are InputErrors.
cv::Mat ReadImage(const std::string& path, int flags) {
  if (!fs::is_regular_file(path)) throw InputError(path, "", "file not found or not a regular file");
  cv::Mat image;
  try {
    image = MediaModule().read_image(path, flags);
  } catch (const cv::Exception& e) {
    throw InputError(path, "", std::string("cannot decode image: ") + e.what());
  }
  if (image.empty()) throw InputError(path, "", "cannot decode image (not a readable PNG / TIFF)");
  return image;
}

// The camera JSON: intrinsics and X_WC, validated ("objects" and the unit notes are ignored).
void ReadCameraJson(const std::string& path, SensorFrame* f) {
  const json root = twin::ReadJsonFile(path);
  if (!root.is_object()) throw InputError(path, "", "must be a JSON object");
  if (root.contains("camera") && !root["camera"].is_string()) throw InputError(path, "camera", "must be a string");
  CameraIntrinsics& k = f->intrinsics;
  k.width_px = JsonImageSide(root, "width_px", path);
  k.height_px = JsonImageSide(root, "height_px", path);
  k.fx_px = JsonFinite(root, "fx_px", path, "> 0 px");
  k.fy_px = JsonFinite(root, "fy_px", path, "> 0 px");
  k.cx_px = JsonFinite(root, "cx_px", path, "inside the image");
  k.cy_px = JsonFinite(root, "cy_px", path, "inside the image");
  CheckIntrinsics(k, path);
  // X_WC: row-major 4x4, rigid; the rotation is projected onto SO(3) (it is already within 1e-4).
  const json& x = twin::JsonRequired(root, "X_WC", path, "");
  if (!x.is_array() || x.size() != 16)
    throw InputError(path, "X_WC", "must be an array of 16 finite numbers (row-major 4x4), got " +
                                       (x.is_array() ? std::to_string(x.size()) + " element(s)" : std::string("no array")));
  const std::vector<double> a = twin::JsonNumberArray(root, "X_WC", 16, path, "");
  Eigen::Matrix4d X;
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) X(r, c) = a[4 * r + c];
  CheckRigid(X, path, "X_WC");
  const Eigen::JacobiSVD<Eigen::Matrix3d> svd(X.topLeftCorner<3, 3>(), Eigen::ComputeFullU | Eigen::ComputeFullV);
  f->X_WC = Eigen::Isometry3d::Identity();
  f->X_WC.linear() = svd.matrixU() * svd.matrixV().transpose();
  f->X_WC.translation() = X.topRightCorner<3, 1>();
}

// Depth: the float32 TIFF (metres), else the uint16 PNG (millimetres).
cv::Mat ReadDepth(const std::string& dir, const std::string& cam, std::string* source) {
  const std::string tiff = PathIn(dir, cam + "_depth_m.tiff");
  const std::string png = PathIn(dir, cam + "_depth_mm.png");
  if (fs::exists(tiff)) {
    *source = tiff;
    const cv::Mat depth = ReadImage(tiff, kImreadUnchanged);
    if (depth.type() != CV_32FC1)
      throw InputError(tiff, "depth_m", "must be a single-channel float32 TIFF (metres along the optical axis), got " + TypeName(depth));
    return depth;
  }
  if (fs::exists(png)) {
    *source = png;
    const cv::Mat depth_mm = ReadImage(png, kImreadUnchanged);
    if (depth_mm.type() != CV_16UC1)
      throw InputError(png, "depth_mm", "must be a single-channel uint16 PNG (millimetres along the optical axis), got " + TypeName(depth_mm));
    cv::Mat depth_m;
    depth_mm.convertTo(depth_m, CV_32FC1, 1e-3);
    return depth_m;
  }
  throw InputError(tiff, "", "file not found (nor the fallback " + png + "); the depth image is required");
}

// The target's fields that both the reader and the writer check.
void CheckTargetFields(const TargetSpec& t, const std::string& source) {
  CheckCameraName(t.camera, source, "camera");
  if (t.mask_label < 1) throw InputError(source, "mask_label", "value 0 outside the allowed range [1, 65535] (0 = background)");
  const Eigen::Vector3d p = t.X_WO.translation();
  static const char* kAxis[] = {"x", "y", "z"};
  for (int i = 0; i < 3; ++i) {
    if (std::isfinite(p[i]) && p[i] >= kWorkspaceMin_W_m[i] && p[i] <= kWorkspaceMax_W_m[i]) continue;
    std::ostringstream s;
    s << "position (" << p.x() << ", " << p.y() << ", " << p.z() << ") m has " << kAxis[i] << " outside the workspace box x in ["
      << kWorkspaceMin_W_m.x() << ", " << kWorkspaceMax_W_m.x() << "], y in [" << kWorkspaceMin_W_m.y() << ", "
      << kWorkspaceMax_W_m.y() << "], z in [" << kWorkspaceMin_W_m.z() << ", " << kWorkspaceMax_W_m.z() << "] m (world frame)";
    throw InputError(source, "p_WO_m", s.str());
  }
  if (!t.upright_axis_O.allFinite() || t.upright_axis_O.norm() < kMinNorm)
    throw InputError(source, "upright_axis_O", "must be 3 finite numbers with norm > 0 (the object's up axis in its own frame)");
}

}  // namespace

std::string CameraJsonText(const SensorFrame& f) {
  // The fields and formatting `twinpick scene` has always written (keys sorted, 2-space indent).
  json j;
  j["camera"] = f.camera_name;
  j["width_px"] = f.intrinsics.width_px;
  j["height_px"] = f.intrinsics.height_px;
  j["fx_px"] = f.intrinsics.fx_px;
  j["fy_px"] = f.intrinsics.fy_px;
  j["cx_px"] = f.intrinsics.cx_px;
  j["cy_px"] = f.intrinsics.cy_px;
  // X_WC: camera (OpenCV frame: x right, y down, z forward) in world, row-major 4x4.
  const Eigen::Matrix4d X = f.X_WC.matrix();
  for (int r = 0; r < 4; ++r)
    for (int c = 0; c < 4; ++c) j["X_WC"].push_back(X(r, c));
  // Ground-truth object poses: for reference only, never read back.
  for (const auto& o : f.objects) {
    j["objects"].push_back({{"index", o.index}, {"body", o.body_name}, {"mask_label", o.index + 1},
                            {"p_WO_m", {o.p_WO_m.x(), o.p_WO_m.y(), o.p_WO_m.z()}},
                            {"quat_WO_wxyz", {o.q_WO.w(), o.q_WO.x(), o.q_WO.y(), o.q_WO.z()}}});
  }
  j["depth_units"] = "depth_m.tiff: float32 metres along the optical axis; depth_mm.png: uint16 millimetres; 0 = no return";
  j["mask_units"] = "uint16: 0 = not a scene object, i + 1 = object i (body obj_<i>)";
  return j.dump(2);
}

void WriteSensorFrameFiles(const SensorFrame& frame, const std::string& dir) {
  // Check everything first, so a bad frame writes nothing.
  CheckFrameToWrite(frame, dir);
  PrepareOutputDir(dir);
  const std::string cam = frame.camera_name;
  cv::Mat depth_mm;
  frame.depth_m.convertTo(depth_mm, CV_16UC1, 1000.0);  // rounded, saturating at 65535 mm
  // Stage every file under a temporary name; a failure here removes the temporaries (destructors).
  std::vector<StagedFile> staged(5);
  staged[0].StageImage(PathIn(dir, cam + "_depth_m.tiff"), frame.depth_m);
  staged[1].StageImage(PathIn(dir, cam + "_depth_mm.png"), depth_mm);
  staged[2].StageImage(PathIn(dir, cam + "_mask.png"), frame.mask);
  staged[3].StageText(PathIn(dir, cam + "_camera.json"), CameraJsonText(frame));
  if (!frame.rgb.empty()) staged[4].StageImage(PathIn(dir, cam + "_rgb.png"), frame.rgb);
  // Rename them into place; an older <cam>_rgb.png is removed when this frame has no colour image.
  for (StagedFile& s : staged)
    if (s.out) s.out->Commit();
  if (frame.rgb.empty()) fs::remove(PathIn(dir, cam + "_rgb.png"));
}

void WriteTargetSpec(const TargetSpec& target, const std::string& dir) {
  const std::string path = PathIn(dir, "target.json");
  CheckTargetFields(target, path);
  PrepareOutputDir(dir);
  // Fields in the documented order; the quaternion from the pose's rotation, w >= 0.
  Eigen::Quaterniond q(target.X_WO.linear());
  q.normalize();
  if (q.w() < 0.0) q.coeffs() *= -1.0;
  const Eigen::Vector3d p = target.X_WO.translation();
  const Eigen::Vector3d a = target.upright_axis_O;
  const nlohmann::ordered_json j = {{"camera", target.camera},
                                    {"mask_label", target.mask_label},
                                    {"p_WO_m", {p.x(), p.y(), p.z()}},
                                    {"quat_WO_wxyz", {q.w(), q.x(), q.y(), q.z()}},
                                    {"upright_axis_O", {a.x(), a.y(), a.z()}}};
  twin::WriteFileAtomic(path, j.dump(2) + "\n");
}

SensorFrame ReadSensorFrameFiles(const std::string& dir, const std::string& camera) {
  CheckCameraName(camera, dir, "camera");
  SensorFrame f;
  f.camera_name = camera;
  // Camera JSON: intrinsics and pose.
  ReadCameraJson(PathIn(dir, camera + "_camera.json"), &f);
  // Depth: type, size against the camera JSON, values.
  std::string depth_path;
  f.depth_m = ReadDepth(dir, camera, &depth_path);
  CheckSize(f.depth_m, f.intrinsics.width_px, f.intrinsics.height_px, depth_path,
            camera + "_camera.json's width_px x height_px");
  CheckDepthValues(f.depth_m, depth_path);
  // Mask: 16-bit labels (8-bit accepted and widened), the depth's size.
  const std::string mask_path = PathIn(dir, camera + "_mask.png");
  cv::Mat mask = ReadImage(mask_path, kImreadUnchanged);
  if (mask.type() == CV_8UC1) mask.convertTo(mask, CV_16UC1);
  if (mask.type() != CV_16UC1)
    throw InputError(mask_path, "mask", "must be a single-channel uint16 (or 8-bit) PNG of labels, got " + TypeName(mask));
  CheckSize(mask, f.depth_m.cols, f.depth_m.rows, mask_path, "the depth image " + fs::path(depth_path).filename().string());
  f.mask = mask;
  // Colour: optional, BGR, the depth's size.
  const std::string rgb_path = PathIn(dir, camera + "_rgb.png");
  if (fs::exists(rgb_path)) {
    f.rgb = ReadImage(rgb_path, kImreadColor);
    CheckSize(f.rgb, f.depth_m.cols, f.depth_m.rows, rgb_path, "the depth image " + fs::path(depth_path).filename().string());
  }
  return f;
}

TargetSpec ReadTargetSpec(const std::string& dir) {
  const std::string path = PathIn(dir, "target.json");
  const json root = twin::ReadJsonFile(path);
  if (!root.is_object()) throw InputError(path, "", "must be a JSON object");
  TargetSpec t;
  // Camera: optional string.
  if (root.contains("camera")) {
    if (!root["camera"].is_string()) throw InputError(path, "camera", "must be a string naming a camera of the folder");
    t.camera = root["camera"].get<std::string>();
  }
  // Mask label: an integer in 1..65535.
  const json& label = twin::JsonRequired(root, "mask_label", path, "");
  const bool integral = label.is_number_integer() || (label.is_number_float() && std::isfinite(label.get<double>()) &&
                                                       label.get<double>() == std::floor(label.get<double>()));
  if (!integral) throw InputError(path, "mask_label", "must be an integer in [1, 65535] (the target's label in the mask)");
  const double l = label.get<double>();
  if (l < 1 || l > 65535)
    throw InputError(path, "mask_label", "value " + Num(l) + " outside the allowed range [1, 65535] (0 = background)");
  t.mask_label = static_cast<std::uint16_t>(l);
  // Pose: position and a non-zero quaternion (normalised).
  const std::vector<double> p = twin::JsonNumberArray(root, "p_WO_m", 3, path, "");
  const std::vector<double> q = twin::JsonNumberArray(root, "quat_WO_wxyz", 4, path, "");
  Eigen::Quaterniond quat(q[0], q[1], q[2], q[3]);
  if (quat.norm() < kMinNorm) throw InputError(path, "quat_WO_wxyz", "must have norm > 0 (w, x, y, z; it is normalised)");
  t.X_WO = Eigen::Isometry3d::Identity();
  t.X_WO.linear() = quat.normalized().toRotationMatrix();
  t.X_WO.translation() = Eigen::Vector3d(p[0], p[1], p[2]);
  // Upright axis: optional, non-zero (normalised).
  if (root.contains("upright_axis_O")) {
    const std::vector<double> a = twin::JsonNumberArray(root, "upright_axis_O", 3, path, "");
    t.upright_axis_O = Eigen::Vector3d(a[0], a[1], a[2]);
  }
  CheckTargetFields(t, path);
  t.upright_axis_O.normalize();
  return t;
}

void CheckTargetVisible(const SensorFrame& frame, const TargetSpec& target, const std::string& dir, int min_pixels) {
  const std::string cam = frame.camera_name.empty() ? target.camera : frame.camera_name;
  const std::string mask_path = PathIn(dir, cam + "_mask.png");
  if (!frame.camera_name.empty() && frame.camera_name != target.camera)
    throw InputError(PathIn(dir, "target.json"), "camera",
                     "names camera '" + target.camera + "' but the frame is of '" + frame.camera_name + "'");
  if (frame.mask.type() != CV_16UC1 || frame.depth_m.type() != CV_32FC1 || frame.mask.size() != frame.depth_m.size())
    throw InputError(mask_path, "mask", "the frame needs a CV_16UC1 mask and a CV_32FC1 depth image of one size");
  // Count the label's pixels with a depth return, and every label's for the message.
  const int needed = std::max(1, min_pixels);
  int count = 0;
  std::vector<int> per_label(65536, 0);
  for (int v = 0; v < frame.mask.rows; ++v) {
    const std::uint16_t* m = frame.mask.ptr<std::uint16_t>(v);
    const float* d = frame.depth_m.ptr<float>(v);
    for (int u = 0; u < frame.mask.cols; ++u) {
      if (!(d[u] > 0.0f)) continue;
      ++per_label[m[u]];
      if (m[u] == target.mask_label) ++count;
    }
  }
  if (count >= needed) return;
  std::ostringstream s;
  if (count == 0)
    s << "no pixel with label " << target.mask_label << " and depth > 0";
  else
    s << "only " << count << " pixel(s) with label " << target.mask_label << " and depth > 0";
  s << "; at least " << needed << " needed (the target must be visible). Labels with depth in the mask:";
  int listed = 0;
  for (int l = 1; l < 65536 && listed < 10; ++l)
    if (per_label[l] > 0) s << (listed++ ? ", " : " ") << l << " (" << per_label[l] << " px)";
  if (listed == 0) s << " none";
  throw InputError(mask_path, "mask_label", s.str());
}

}  // namespace twinpick::render
