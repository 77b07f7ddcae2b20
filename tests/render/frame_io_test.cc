// Camera frames on disk (twin/render/frame_io.h): a synthetic 64x48 frame (no EGL) written and read
// back exactly, the millimetre PNG fallback, and every bad input rejected with its file and field.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <initializer_list>
#include <iterator>
#include <limits>
#include <random>
#include <set>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>

#include "common/input_error.h"
#include "twin/render/frame_io.h"

namespace twinpick::render {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

constexpr int kW = 64, kH = 48;
constexpr std::uint16_t kLabel = 3;

// A table plane at 0.70 m with a 10x10 px box top at 0.65 m (label 3), two no-return pixels and a
// second object (label 5) of 4 px; camera above the table looking down, slightly yawed.
SensorFrame SyntheticFrame() {
  SensorFrame f;
  f.camera_name = "cam_pick";
  f.time_s = 1.25;
  f.depth_m = cv::Mat(kH, kW, CV_32FC1, cv::Scalar(0.70f));
  f.mask = cv::Mat(kH, kW, CV_16UC1, cv::Scalar(0));
  for (int v = 15; v < 25; ++v)
    for (int u = 20; u < 30; ++u) {
      f.depth_m.at<float>(v, u) = 0.65f + 0.0001f * static_cast<float>(u - 20);
      f.mask.at<std::uint16_t>(v, u) = kLabel;
    }
  for (int v = 40; v < 42; ++v)
    for (int u = 50; u < 52; ++u) f.mask.at<std::uint16_t>(v, u) = 5;
  f.depth_m.at<float>(0, 0) = 0.0f;
  f.depth_m.at<float>(47, 63) = 0.0f;
  f.rgb = cv::Mat(kH, kW, CV_8UC3);
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u) f.rgb.at<cv::Vec3b>(v, u) = cv::Vec3b(u * 4, v * 5, (u + v) % 256);
  f.intrinsics = {kW, kH, 55.425625842204074, 55.425625842204074, 31.5, 23.5};
  // Camera frame: x right, y down, z forward (down onto the table), yawed by 0.3 rad.
  const Eigen::Matrix3d R_down = Eigen::AngleAxisd(M_PI, Eigen::Vector3d::UnitX()).toRotationMatrix();
  f.X_WC = Eigen::Isometry3d::Identity();
  f.X_WC.linear() = Eigen::AngleAxisd(0.3, Eigen::Vector3d::UnitZ()).toRotationMatrix() * R_down;
  f.X_WC.translation() = Eigen::Vector3d(0.5123456789, -0.0312345678, 0.8);
  ObjectPose o;
  o.index = 2;
  o.body_id = 7;
  o.body_name = "obj_2";
  o.p_WO_m = Eigen::Vector3d(0.5, 0.02, 0.05);
  f.objects.push_back(o);
  return f;
}

TargetSpec SyntheticTarget() {
  TargetSpec t;
  t.camera = "cam_pick";
  t.mask_label = kLabel;
  t.X_WO = Eigen::Isometry3d::Identity();
  t.X_WO.linear() = Eigen::AngleAxisd(0.7, Eigen::Vector3d(0.2, 0.3, 0.9).normalized()).toRotationMatrix();
  t.X_WO.translation() = Eigen::Vector3d(0.5, 0.02, 0.05);
  t.upright_axis_O = Eigen::Vector3d::UnitZ();
  return t;
}

class FrameIoTest : public ::testing::Test {
 protected:
  void SetUp() override {
    std::random_device rd;
    dir_ = fs::temp_directory_path() / ("twinpick_frame_io_" + std::to_string(rd()) + "_" + std::to_string(rd()));
    fs::create_directories(dir_);
    frames_ = (dir_ / "frames").string();
  }
  void TearDown() override { fs::remove_all(dir_); }

  // A valid folder: the synthetic frame and target written by the library.
  void WriteGoodFolder() {
    WriteSensorFrameFiles(SyntheticFrame(), frames_);
    WriteTargetSpec(SyntheticTarget(), frames_);
  }
  std::string File(const std::string& name) const { return (fs::path(frames_) / name).string(); }

  json ReadJson(const std::string& name) const {
    std::ifstream in(File(name));
    return json::parse(in);
  }
  void WriteJson(const std::string& name, const json& j) const {
    std::ofstream out(File(name), std::ios::trunc);
    out << j.dump(2);
  }
  // Rewrites one field of a JSON file of the folder.
  void SetJsonField(const std::string& name, const std::string& key, const json& value) const {
    json j = ReadJson(name);
    j[key] = value;
    WriteJson(name, j);
  }

  fs::path dir_;
  std::string frames_;
};

// fn must throw twinpick::InputError whose message contains every one of parts.
void ExpectInputError(const std::function<void()>& fn, std::initializer_list<std::string> parts) {
  try {
    fn();
    ADD_FAILURE() << "no twinpick::InputError thrown; expected one mentioning '" << *parts.begin() << "'";
  } catch (const twinpick::InputError& e) {
    const std::string what = e.what();
    for (const std::string& p : parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
  } catch (const std::exception& e) {
    ADD_FAILURE() << "threw another exception type: " << e.what();
  }
}

bool BitwiseEqual(const cv::Mat& a, const cv::Mat& b) {
  if (a.type() != b.type() || a.size() != b.size()) return false;
  for (int v = 0; v < a.rows; ++v)
    if (std::memcmp(a.ptr(v), b.ptr(v), a.cols * a.elemSize()) != 0) return false;
  return true;
}

TEST_F(FrameIoTest, RoundTripIsExact) {
  const SensorFrame f = SyntheticFrame();
  WriteGoodFolder();
  const SensorFrame back = ReadSensorFrameFiles(frames_, "cam_pick");
  EXPECT_EQ(back.camera_name, "cam_pick");
  EXPECT_TRUE(BitwiseEqual(back.depth_m, f.depth_m)) << "TIFF depth must round-trip bit for bit";
  EXPECT_TRUE(BitwiseEqual(back.mask, f.mask));
  EXPECT_TRUE(BitwiseEqual(back.rgb, f.rgb));
  EXPECT_EQ(back.intrinsics.width_px, kW);
  EXPECT_EQ(back.intrinsics.height_px, kH);
  EXPECT_EQ(back.intrinsics.fx_px, f.intrinsics.fx_px);
  EXPECT_EQ(back.intrinsics.fy_px, f.intrinsics.fy_px);
  EXPECT_EQ(back.intrinsics.cx_px, f.intrinsics.cx_px);
  EXPECT_EQ(back.intrinsics.cy_px, f.intrinsics.cy_px);
  EXPECT_LT((back.X_WC.matrix() - f.X_WC.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_TRUE(back.objects.empty()) << "ground truth is never read from a frames folder";
  // The target round-trips too.
  const TargetSpec t = SyntheticTarget();
  const TargetSpec tb = ReadTargetSpec(frames_);
  EXPECT_EQ(tb.camera, t.camera);
  EXPECT_EQ(tb.mask_label, t.mask_label);
  EXPECT_LT((tb.X_WO.matrix() - t.X_WO.matrix()).cwiseAbs().maxCoeff(), 1e-12);
  EXPECT_LT((tb.upright_axis_O - t.upright_axis_O).norm(), 1e-15);
  EXPECT_NO_THROW(CheckTargetVisible(back, tb, frames_));
}

TEST_F(FrameIoTest, WritesTheSceneCommandsFilesAndFields) {
  WriteGoodFolder();
  for (const char* name : {"cam_pick_rgb.png", "cam_pick_depth_m.tiff", "cam_pick_depth_mm.png", "cam_pick_mask.png",
                           "cam_pick_camera.json", "target.json"})
    EXPECT_TRUE(fs::is_regular_file(File(name))) << name;
  // No temporary files are left behind.
  for (const auto& e : fs::directory_iterator(frames_))
    EXPECT_NE(e.path().filename().string()[0], '.') << e.path();
  // The camera JSON has exactly the fields `twinpick scene` writes.
  const json j = ReadJson("cam_pick_camera.json");
  EXPECT_EQ(j.dump(2), CameraJsonText(SyntheticFrame()));
  std::set<std::string> keys;
  for (const auto& [k, v] : j.items()) keys.insert(k);
  EXPECT_EQ(keys, (std::set<std::string>{"camera", "width_px", "height_px", "fx_px", "fy_px", "cx_px", "cy_px", "X_WC",
                                         "objects", "depth_units", "mask_units"}));
  EXPECT_EQ(j["camera"], "cam_pick");
  ASSERT_EQ(j["X_WC"].size(), 16u);
  EXPECT_EQ(j["X_WC"][15], 1.0);
  ASSERT_EQ(j["objects"].size(), 1u);
  EXPECT_EQ(j["objects"][0]["index"], 2);
  EXPECT_EQ(j["objects"][0]["body"], "obj_2");
  EXPECT_EQ(j["objects"][0]["mask_label"], 3);
  EXPECT_EQ(j["objects"][0]["p_WO_m"].size(), 3u);
  EXPECT_EQ(j["objects"][0]["quat_WO_wxyz"].size(), 4u);
  // The millimetre PNG is uint16 and the mask uint16.
  EXPECT_EQ(cv::imread(File("cam_pick_depth_mm.png"), cv::IMREAD_UNCHANGED).type(), CV_16UC1);
  EXPECT_EQ(cv::imread(File("cam_pick_mask.png"), cv::IMREAD_UNCHANGED).type(), CV_16UC1);
  EXPECT_EQ(cv::imread(File("cam_pick_depth_m.tiff"), cv::IMREAD_UNCHANGED).type(), CV_32FC1);
}

TEST_F(FrameIoTest, WithoutTheTiffDepthComesFromTheMillimetrePng) {
  const SensorFrame f = SyntheticFrame();
  WriteGoodFolder();
  fs::remove(File("cam_pick_depth_m.tiff"));
  const SensorFrame back = ReadSensorFrameFiles(frames_, "cam_pick");
  ASSERT_EQ(back.depth_m.type(), CV_32FC1);
  ASSERT_EQ(back.depth_m.size(), f.depth_m.size());
  double max_error_m = 0.0;
  for (int v = 0; v < kH; ++v)
    for (int u = 0; u < kW; ++u)
      max_error_m = std::max(max_error_m, std::abs(double(back.depth_m.at<float>(v, u)) - f.depth_m.at<float>(v, u)));
  EXPECT_LE(max_error_m, 0.0005 + 1e-6) << "millimetre rounding";
  EXPECT_EQ(back.depth_m.at<float>(0, 0), 0.0f) << "no return stays 0";
  EXPECT_FLOAT_EQ(back.depth_m.at<float>(5, 5), 0.70f);
  // Without either depth file the error names both.
  fs::remove(File("cam_pick_depth_mm.png"));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); },
                   {"cam_pick_depth_m.tiff", "cam_pick_depth_mm.png", "not found"});
}

TEST_F(FrameIoTest, AnEightBitMaskIsWidened) {
  WriteGoodFolder();
  const SensorFrame f = SyntheticFrame();
  cv::Mat mask8;
  f.mask.convertTo(mask8, CV_8UC1);
  ASSERT_TRUE(cv::imwrite(File("cam_pick_mask.png"), mask8));
  ASSERT_EQ(cv::imread(File("cam_pick_mask.png"), cv::IMREAD_UNCHANGED).type(), CV_8UC1);
  const SensorFrame back = ReadSensorFrameFiles(frames_, "cam_pick");
  EXPECT_TRUE(BitwiseEqual(back.mask, f.mask));
}

TEST_F(FrameIoTest, MissingFilesNameTheFile) {
  WriteGoodFolder();
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_rack"); }, {"cam_rack_camera.json", "not found"});
  fs::remove(File("cam_pick_mask.png"));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_mask.png", "not found"});
  fs::remove(File("target.json"));
  ExpectInputError([&] { ReadTargetSpec(frames_); }, {"target.json", "not found"});
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "../cam_pick"); }, {"camera", "[A-Za-z0-9_.-]"});
}

TEST_F(FrameIoTest, DepthOfTheWrongTypeOrSizeIsRejected) {
  WriteGoodFolder();
  // A 16-bit TIFF where float32 metres belong.
  cv::Mat depth16(kH, kW, CV_16UC1, cv::Scalar(700));
  ASSERT_TRUE(cv::imwrite(File("cam_pick_depth_m.tiff"), depth16));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_depth_m.tiff", "'depth_m'", "float32", "16UC1"});
  // A float TIFF of another size than the camera JSON says.
  ASSERT_TRUE(cv::imwrite(File("cam_pick_depth_m.tiff"), cv::Mat(24, 32, CV_32FC1, cv::Scalar(0.7f))));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); },
                   {"cam_pick_depth_m.tiff", "'size'", "32x24", "64x48", "width_px"});
  // The millimetre PNG must be uint16.
  fs::remove(File("cam_pick_depth_m.tiff"));
  ASSERT_TRUE(cv::imwrite(File("cam_pick_depth_mm.png"), cv::Mat(kH, kW, CV_8UC1, cv::Scalar(70))));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_depth_mm.png", "'depth_mm'", "uint16"});
}

TEST_F(FrameIoTest, MaskOfAnotherSizeOrTypeIsRejected) {
  WriteGoodFolder();
  ASSERT_TRUE(cv::imwrite(File("cam_pick_mask.png"), cv::Mat(kH, kW + 1, CV_16UC1, cv::Scalar(0))));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_mask.png", "'size'", "65x48", "64x48"});
  ASSERT_TRUE(cv::imwrite(File("cam_pick_mask.png"), cv::Mat(kH, kW, CV_8UC3, cv::Scalar(1, 2, 3))));
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_mask.png", "'mask'", "8UC3"});
}

TEST_F(FrameIoTest, NanInfiniteAndNegativeDepthNameThePixel) {
  WriteGoodFolder();
  const struct {
    float value;
    const char* what;
  } cases[] = {{std::numeric_limits<float>::quiet_NaN(), "is NaN"},
               {std::numeric_limits<float>::infinity(), "is infinite"},
               {-0.25f, "is negative"}};
  for (const auto& c : cases) {
    cv::Mat depth = SyntheticFrame().depth_m.clone();
    depth.at<float>(7, 5) = c.value;   // pixel (u, v) = (5, 7)
    ASSERT_TRUE(cv::imwrite(File("cam_pick_depth_m.tiff"), depth));
    ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); },
                     {"cam_pick_depth_m.tiff", "'depth_m'", std::string("pixel (5, 7) ") + c.what, "finite >= 0, 0 = no return"});
  }
}

TEST_F(FrameIoTest, BadIntrinsicsAreRejected) {
  WriteGoodFolder();
  const json good = ReadJson("cam_pick_camera.json");
  const struct {
    const char* key;
    json value;
    const char* part;
  } cases[] = {{"fx_px", 0.0, "> 0"},        {"fy_px", -10.0, "> 0"},         {"fx_px", nullptr, "finite"},
               {"cx_px", 70.0, "outside the image"}, {"cy_px", -3.0, "outside the image"}, {"cx_px", "31.5", "finite"},
               {"width_px", 0, "[1, 16384]"}, {"height_px", 47.5, "integer"}};
  for (const auto& c : cases) {
    WriteJson("cam_pick_camera.json", good);
    SetJsonField("cam_pick_camera.json", c.key, c.value);
    ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); },
                     {"cam_pick_camera.json", std::string("'") + c.key + "'", c.part});
  }
  // A missing field is named.
  json j = good;
  j.erase("cy_px");
  WriteJson("cam_pick_camera.json", j);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_camera.json", "'cy_px'", "missing"});
  // Width in the JSON that the depth image does not have.
  WriteJson("cam_pick_camera.json", good);
  SetJsonField("cam_pick_camera.json", "width_px", 80);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_depth_m.tiff", "'size'", "80x48"});
}

TEST_F(FrameIoTest, NonRigidExtrinsicsAreRejected) {
  WriteGoodFolder();
  const json good = ReadJson("cam_pick_camera.json");
  // 15 numbers.
  json x = good["X_WC"];
  x.erase(x.size() - 1);
  SetJsonField("cam_pick_camera.json", "X_WC", x);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_camera.json", "'X_WC'", "16", "15"});
  // A scaled rotation column.
  x = good["X_WC"];
  x[0] = 2.0 * x[0].get<double>();
  x[4] = 2.0 * x[4].get<double>();
  x[8] = 2.0 * x[8].get<double>();
  SetJsonField("cam_pick_camera.json", "X_WC", x);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_camera.json", "'X_WC'", "not rigid"});
  // A reflection (det -1).
  x = good["X_WC"];
  for (int r = 0; r < 3; ++r) x[4 * r] = -x[4 * r].get<double>();
  SetJsonField("cam_pick_camera.json", "X_WC", x);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_camera.json", "'X_WC'", "det"});
  // A last row other than 0 0 0 1.
  x = good["X_WC"];
  x[12] = 0.1;
  SetJsonField("cam_pick_camera.json", "X_WC", x);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_camera.json", "'X_WC'", "0 0 0 1"});
  // A null (NaN) entry.
  x = good["X_WC"];
  x[3] = nullptr;
  SetJsonField("cam_pick_camera.json", "X_WC", x);
  ExpectInputError([&] { ReadSensorFrameFiles(frames_, "cam_pick"); }, {"cam_pick_camera.json", "'X_WC[3]'", "finite"});
  // Within the 1e-4 tolerance the rotation is accepted and made orthonormal.
  x = good["X_WC"];
  x[0] = x[0].get<double>() + 2e-5;
  SetJsonField("cam_pick_camera.json", "X_WC", x);
  const SensorFrame f = ReadSensorFrameFiles(frames_, "cam_pick");
  const Eigen::Matrix3d R = f.X_WC.linear();
  EXPECT_LT((R.transpose() * R - Eigen::Matrix3d::Identity()).cwiseAbs().maxCoeff(), 1e-12);
}

TEST_F(FrameIoTest, BadTargetFieldsAreRejected) {
  WriteGoodFolder();
  const json good = ReadJson("target.json");
  const struct {
    const char* key;
    json value;
    std::vector<std::string> parts;
  } cases[] = {
      {"mask_label", 0, {"[1, 65535]"}},
      {"mask_label", 65536, {"[1, 65535]"}},
      {"mask_label", -2, {"[1, 65535]"}},
      {"mask_label", 2.5, {"integer"}},
      {"quat_WO_wxyz", json::array({0.0, 0.0, 0.0, 0.0}), {"norm > 0"}},
      {"quat_WO_wxyz", json::array({1.0, nullptr, 0.0, 0.0}), {"quat_WO_wxyz[1]", "finite"}},
      {"quat_WO_wxyz", json::array({1.0, 0.0, 0.0}), {"4 finite numbers"}},
      {"p_WO_m", json::array({1.5, 0.0, 0.05}), {"workspace box", "x in [0.15, 0.9]", "y in [-0.45, 0.45]", "z in [-0.05, 0.4]"}},
      {"p_WO_m", json::array({0.5, 0.0, -0.2}), {"workspace box", "has z outside"}},
      {"upright_axis_O", json::array({0.0, 0.0, 0.0}), {"norm > 0"}},
      {"camera", 7, {"string"}},
  };
  for (const auto& c : cases) {
    WriteJson("target.json", good);
    SetJsonField("target.json", c.key, c.value);
    try {
      ReadTargetSpec(frames_);
      ADD_FAILURE() << c.key << " = " << c.value.dump() << " accepted";
    } catch (const twinpick::InputError& e) {
      const std::string what = e.what();
      EXPECT_NE(what.find("target.json"), std::string::npos) << what;
      EXPECT_NE(what.find(std::string("'") + c.key), std::string::npos) << what;
      for (const std::string& p : c.parts) EXPECT_NE(what.find(p), std::string::npos) << "'" << p << "' not in: " << what;
    }
  }
  // Optional fields default; the quaternion and axis are normalised.
  json j = good;
  j.erase("camera");
  j.erase("upright_axis_O");
  j["quat_WO_wxyz"] = json::array({2.0, 0.0, 0.0, 0.0});
  WriteJson("target.json", j);
  const TargetSpec t = ReadTargetSpec(frames_);
  EXPECT_EQ(t.camera, "cam_pick");
  EXPECT_LT((t.X_WO.linear() - Eigen::Matrix3d::Identity()).norm(), 1e-15);
  EXPECT_EQ((t.upright_axis_O - Eigen::Vector3d::UnitZ()).norm(), 0.0);
  j["upright_axis_O"] = json::array({0.0, 2.0, 0.0});
  WriteJson("target.json", j);
  EXPECT_EQ((ReadTargetSpec(frames_).upright_axis_O - Eigen::Vector3d::UnitY()).norm(), 0.0);
  // Malformed JSON names the file.
  std::ofstream(File("target.json"), std::ios::trunc) << "{\"mask_label\": 3,";
  ExpectInputError([&] { ReadTargetSpec(frames_); }, {"target.json", "malformed"});
}

TEST_F(FrameIoTest, TargetMustBeVisibleWithDepth) {
  WriteGoodFolder();
  SensorFrame f = ReadSensorFrameFiles(frames_, "cam_pick");
  TargetSpec t = ReadTargetSpec(frames_);
  EXPECT_NO_THROW(CheckTargetVisible(f, t, frames_));            // 100 px of label 3
  EXPECT_NO_THROW(CheckTargetVisible(f, t, frames_, 100));
  ExpectInputError([&] { CheckTargetVisible(f, t, frames_, 101); },
                   {"cam_pick_mask.png", "'mask_label'", "only 100 pixel(s) with label 3", "at least 101"});
  // A label that is not in the mask; the message lists the labels that are.
  t.mask_label = 9;
  ExpectInputError([&] { CheckTargetVisible(f, t, frames_); },
                   {"cam_pick_mask.png", "'mask_label'", "no pixel with label 9", "3 (100 px)", "5 (4 px)"});
  // Label 5 has 4 px: enough for min_pixels 4, not for the default 20.
  t.mask_label = 5;
  EXPECT_NO_THROW(CheckTargetVisible(f, t, frames_, 4));
  ExpectInputError([&] { CheckTargetVisible(f, t, frames_); }, {"only 4 pixel(s) with label 5"});
  // Label pixels without a depth return do not count.
  t.mask_label = kLabel;
  f.depth_m(cv::Rect(20, 15, 10, 10)).setTo(0.0f);
  ExpectInputError([&] { CheckTargetVisible(f, t, frames_); }, {"no pixel with label 3 and depth > 0"});
  // A target that names another camera than the frame's.
  t.camera = "cam_rack";
  ExpectInputError([&] { CheckTargetVisible(f, t, frames_); }, {"target.json", "'camera'", "cam_rack"});
}

TEST_F(FrameIoTest, FailedWritesLeaveNothingBehind) {
  // The output folder's name is taken by a file: it throws and the file is untouched.
  const std::string taken = (dir_ / "taken").string();
  std::ofstream(taken) << "keep me";
  EXPECT_THROW(WriteSensorFrameFiles(SyntheticFrame(), taken), std::runtime_error);
  EXPECT_THROW(WriteTargetSpec(SyntheticTarget(), taken), std::runtime_error);
  EXPECT_TRUE(fs::is_regular_file(taken));
  std::ifstream in(taken);
  std::string text;
  std::getline(in, text);
  EXPECT_EQ(text, "keep me");
  // A folder below a file cannot be created either.
  EXPECT_THROW(WriteSensorFrameFiles(SyntheticFrame(), taken + "/sub"), std::runtime_error);
  // A bad frame (mask of another size, NaN depth, non-rigid pose) writes no file at all.
  SensorFrame bad_mask = SyntheticFrame();
  bad_mask.mask = cv::Mat(kH - 1, kW, CV_16UC1, cv::Scalar(0));
  ExpectInputError([&] { WriteSensorFrameFiles(bad_mask, frames_); }, {"cam_pick_mask.png", "'size'"});
  SensorFrame bad_depth = SyntheticFrame();
  bad_depth.depth_m.at<float>(2, 1) = std::numeric_limits<float>::quiet_NaN();
  ExpectInputError([&] { WriteSensorFrameFiles(bad_depth, frames_); }, {"cam_pick_depth_m.tiff", "pixel (1, 2) is NaN"});
  SensorFrame bad_pose = SyntheticFrame();
  bad_pose.X_WC.linear() *= 1.01;
  ExpectInputError([&] { WriteSensorFrameFiles(bad_pose, frames_); }, {"cam_pick_camera.json", "'X_WC'", "not rigid"});
  TargetSpec bad_target = SyntheticTarget();
  bad_target.X_WO.translation().y() = 0.9;
  ExpectInputError([&] { WriteTargetSpec(bad_target, frames_); }, {"target.json", "'p_WO_m'", "workspace box"});
  std::size_t entries = 0;
  if (fs::exists(frames_)) entries = std::distance(fs::directory_iterator(frames_), fs::directory_iterator());
  EXPECT_EQ(entries, 0u);
  // Rewriting a folder without colour removes its stale colour image.
  WriteGoodFolder();
  SensorFrame no_rgb = SyntheticFrame();
  no_rgb.rgb = cv::Mat();
  WriteSensorFrameFiles(no_rgb, frames_);
  EXPECT_FALSE(fs::exists(File("cam_pick_rgb.png")));
  EXPECT_TRUE(ReadSensorFrameFiles(frames_, "cam_pick").rgb.empty());
}

}  // namespace
}  // namespace twinpick::render
