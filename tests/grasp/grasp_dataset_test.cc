// TPGS sample files: exact round trip, GRS bins, and every corruption rejected with the field named.
#include "planner/grasp/grasp_dataset.h"

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include <gtest/gtest.h>

#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

namespace fs = std::filesystem;

// A fresh temporary folder per test.
class GraspDatasetTest : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::temp_directory_path() /
           ("tpgs_test_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) + "_" +
            ::testing::UnitTest::GetInstance()->current_test_info()->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }
  std::string Path(const std::string& name) const { return (dir_ / name).string(); }
  fs::path dir_;
};

perception::TsdfGrid RandomGrid(std::mt19937& rng, int side, const Eigen::Vector3d& origin) {
  std::uniform_real_distribution<float> u(-1.f, 1.f);
  perception::TsdfGrid g;
  g.side = side;
  g.voxel_m = 0.0075;
  g.origin_W_m = origin;
  g.values.resize(side * side * side);
  for (float& v : g.values) v = u(rng);
  return g;
}

GraspSample MakeSample(int side = 8) {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  GraspSample s;
  s.seed = 0x1234567890abcdefULL;
  s.scenario = 2;
  s.num_objects = 4;
  s.target_index = 3;
  s.target_name = "mug_07";
  s.scene = RandomGrid(rng, side, Eigen::Vector3d(0.35, 0.0, 0.0));
  s.target = RandomGrid(rng, side, Eigen::Vector3d(0.35, 0.0, 0.0));
  for (int i = 0; i < 5; ++i) {
    GraspLabel g;
    g.X_WH = Eigen::Isometry3d::Identity();
    g.X_WH.linear() = Eigen::Quaterniond(Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng)).normalized()).toRotationMatrix();
    g.X_WH.translation() = Eigen::Vector3d(u(rng), u(rng), u(rng)) * 0.3;
    g.width_m = 0.04 + 0.01 * i;
    g.grs_N = 7.5 * i;
    g.valid = i % 2 == 0;
    g.mode = i % 3 == 0 ? GraspMode::kPower : GraspMode::kPrecision;
    s.grasps.push_back(g);
  }
  for (int i = 0; i < 7; ++i) s.negative_points_W_m.emplace_back(u(rng), u(rng), u(rng));
  return s;
}

std::string ReadBytes(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}
void WriteBytes(const std::string& path, const std::string& bytes) {
  std::ofstream out(path, std::ios::binary | std::ios::trunc);
  out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
}

// Expects ReadGraspSample to throw InputError whose message names the file and contains `field`.
void ExpectRejected(const std::string& path, const std::string& field) {
  try {
    ReadGraspSample(path);
    FAIL() << "corrupted file accepted, expected an error about " << field;
  } catch (const twinpick::InputError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find(path), std::string::npos) << what;
    EXPECT_NE(what.find(field), std::string::npos) << what;
  }
}

// Byte offsets of the format (docs/grasp_dataset.md) for the sample above.
constexpr std::size_t kNameOffset = 4 + 4 + 8 + 4 + 4 + 4 + 4;  // after the name length
std::size_t GridBytes(int side) { return 4 * 8 + 4 + static_cast<std::size_t>(side) * side * side * 4; }

TEST(GrsBinTest, BinEdges) {
  EXPECT_EQ(GrsBin(0.0), 0);
  EXPECT_EQ(GrsBin(14.99), 0);
  EXPECT_EQ(GrsBin(15.0), 1);
  EXPECT_EQ(GrsBin(29.9), 1);
  EXPECT_EQ(GrsBin(30.0), 2);
  EXPECT_EQ(GrsBin(500.0), 2);
}

TEST_F(GraspDatasetTest, ExactRoundTrip) {
  const GraspSample s = MakeSample();
  const std::string path = Path("scene_1.tpgs");
  WriteGraspSample(s, path);
  const GraspSample r = ReadGraspSample(path);
  EXPECT_EQ(r.seed, s.seed);
  EXPECT_EQ(r.scenario, s.scenario);
  EXPECT_EQ(r.num_objects, s.num_objects);
  EXPECT_EQ(r.target_index, s.target_index);
  EXPECT_EQ(r.target_name, s.target_name);
  for (const auto* pair : {&r.scene, &r.target}) {
    const perception::TsdfGrid& want = pair == &r.scene ? s.scene : s.target;
    EXPECT_EQ(pair->side, want.side);
    EXPECT_EQ(pair->voxel_m, want.voxel_m);
    EXPECT_EQ(pair->origin_W_m, want.origin_W_m);
    EXPECT_EQ(pair->values, want.values);  // bit-exact floats
  }
  ASSERT_EQ(r.grasps.size(), s.grasps.size());
  for (std::size_t i = 0; i < s.grasps.size(); ++i) {
    EXPECT_EQ(r.grasps[i].X_WH.translation(), s.grasps[i].X_WH.translation());
    EXPECT_LT((r.grasps[i].X_WH.linear() - s.grasps[i].X_WH.linear()).norm(), 1e-12);
    EXPECT_EQ(r.grasps[i].width_m, s.grasps[i].width_m);
    EXPECT_EQ(r.grasps[i].grs_N, s.grasps[i].grs_N);
    EXPECT_EQ(r.grasps[i].valid, s.grasps[i].valid);
    EXPECT_EQ(r.grasps[i].mode, s.grasps[i].mode);
  }
  EXPECT_EQ(r.negative_points_W_m, s.negative_points_W_m);
  // The byte size is exactly what the documented layout says.
  const std::size_t expected = kNameOffset + s.target_name.size() + 2 * GridBytes(8) + 4 + 5 * (9 * 8 + 2) + 4 + 7 * 24;
  EXPECT_EQ(fs::file_size(path), expected);
  // The same sample written again gives identical bytes (deterministic).
  const std::string path2 = Path("scene_2.tpgs");
  WriteGraspSample(s, path2);
  EXPECT_TRUE(ReadBytes(path) == ReadBytes(path2));
}

TEST_F(GraspDatasetTest, EmptyGraspsAndNegativesRoundTrip) {
  GraspSample s = MakeSample(4);
  s.grasps.clear();
  s.negative_points_W_m.clear();
  const std::string path = Path("empty.tpgs");
  WriteGraspSample(s, path);
  const GraspSample r = ReadGraspSample(path);
  EXPECT_TRUE(r.grasps.empty());
  EXPECT_TRUE(r.negative_points_W_m.empty());
  EXPECT_EQ(r.scene.values, s.scene.values);
}

TEST_F(GraspDatasetTest, WriterRejectsBadSampleAndLeavesNoFile) {
  GraspSample s = MakeSample(4);
  s.scene.values.pop_back();
  const std::string path = Path("bad.tpgs");
  EXPECT_THROW(WriteGraspSample(s, path), twinpick::InputError);
  EXPECT_FALSE(fs::exists(path));
  s = MakeSample(4);
  s.grasps[1].grs_N = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(WriteGraspSample(s, path), twinpick::InputError);
  EXPECT_FALSE(fs::exists(path));
  // A missing folder: InputError, nothing written.
  EXPECT_THROW(WriteGraspSample(MakeSample(4), Path("nope/x.tpgs")), twinpick::InputError);
}

TEST_F(GraspDatasetTest, MissingFileRejected) { ExpectRejected(Path("missing.tpgs"), "cannot open"); }

TEST_F(GraspDatasetTest, EachCorruptionRejected) {
  const GraspSample s = MakeSample();
  const std::string good = Path("good.tpgs");
  WriteGraspSample(s, good);
  const std::string bytes = ReadBytes(good);
  const std::string bad = Path("bad.tpgs");
  const std::size_t scene_grid = kNameOffset + s.target_name.size();
  const std::size_t grasps = scene_grid + 2 * GridBytes(8);  // num_grasps field
  const std::size_t negatives = grasps + 4 + 5 * 74;         // num_negatives field
  auto corrupt = [&](std::size_t offset, const void* data, std::size_t n, const std::string& field) {
    std::string b = bytes;
    std::memcpy(&b[offset], data, n);
    WriteBytes(bad, b);
    ExpectRejected(bad, field);
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const float fnan = std::numeric_limits<float>::infinity();
  const std::uint32_t big = 0xffffffffu;
  const std::int32_t zero = 0, huge_side = 100000, scenario = 9;
  corrupt(0, "TPGX", 4, "magic");
  const std::uint32_t v2 = 2;
  corrupt(4, &v2, 4, "version");
  corrupt(16, &scenario, 4, "scenario");
  corrupt(28, &big, 4, "target_name.length");
  corrupt(scene_grid, &nan, 8, "scene.origin_W_m");
  corrupt(scene_grid + 24, &nan, 8, "scene.voxel_m");
  corrupt(scene_grid + 32, &zero, 4, "scene.side");
  corrupt(scene_grid + 32, &huge_side, 4, "scene.side");
  corrupt(scene_grid + 36 + 4 * 10, &fnan, 4, "scene.values");
  corrupt(scene_grid + GridBytes(8) + 36, &fnan, 4, "target.values");
  corrupt(grasps, &big, 4, "num_grasps");
  corrupt(grasps + 4 + 74 + 8, &nan, 8, "grasps[1].position");
  const double two = 2.0;
  corrupt(grasps + 4 + 24, &two, 8, "grasps[0].quaternion");
  corrupt(grasps + 4 + 56, &nan, 8, "grasps[0].width_m");
  const double neg = -1.0;
  corrupt(grasps + 4 + 64, &neg, 8, "grasps[0].grs_N");
  const std::uint8_t three = 3;
  corrupt(grasps + 4 + 72, &three, 1, "grasps[0].valid");
  corrupt(grasps + 4 + 73, &three, 1, "grasps[0].mode");
  corrupt(negatives, &big, 4, "num_negatives");
  corrupt(negatives + 4 + 24 * 2, &nan, 8, "negatives[2]");
  // Truncation anywhere: the reader names the truncated field.
  for (std::size_t cut : {std::size_t{2}, std::size_t{10}, scene_grid + 100, grasps + 2, grasps + 50, negatives + 30,
                          bytes.size() - 1}) {
    WriteBytes(bad, bytes.substr(0, cut));
    ExpectRejected(bad, "truncated");
  }
  // Trailing garbage.
  WriteBytes(bad, bytes + "xx");
  ExpectRejected(bad, "end");
}

TEST_F(GraspDatasetTest, ListSortedAndSkipsTemporaries) {
  WriteGraspSample(MakeSample(4), Path("scene_2.tpgs"));
  WriteGraspSample(MakeSample(4), Path("scene_10.tpgs"));
  WriteBytes(Path(".scene_3.tmp-0123456789abcdef.tpgs"), "partial");
  WriteBytes(Path("card.json"), "{}");
  const std::vector<std::string> files = ListGraspSamples(dir_.string());
  ASSERT_EQ(files.size(), 2u);
  EXPECT_EQ(fs::path(files[0]).filename(), "scene_10.tpgs");
  EXPECT_EQ(fs::path(files[1]).filename(), "scene_2.tpgs");
  EXPECT_THROW(ListGraspSamples(Path("missing")), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::grasp
