// The JSON log: exact round trip, NaN/Inf refused, strict reading with field names in errors.
#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <functional>
#include <limits>
#include <stdexcept>

#include "common/input_error.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// Bit equality: distinguishes -0.0 from 0.0 and any last-digit rounding.
bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

#define EXPECT_BITS(a, b) EXPECT_TRUE(SameBits((a), (b))) << #a << " = " << (a) << " vs " << (b)

template <std::size_t N>
void ExpectSameArray(const std::array<double, N>& a, const std::array<double, N>& b) {
  for (std::size_t i = 0; i < N; ++i) EXPECT_BITS(a[i], b[i]);
}

void ExpectSamePose(const PoseWxyz& a, const PoseWxyz& b) {
  ExpectSameArray(a.p_m, b.p_m);
  ExpectSameArray(a.quat_wxyz, b.quat_wxyz);
}

// Field-by-field comparison of two logs.
void ExpectSameLog(const TrajectoryLog& a, const TrajectoryLog& b) {
  EXPECT_EQ(a.schema, b.schema);
  EXPECT_EQ(a.version, b.version);
  EXPECT_EQ(a.meta.run_id, b.meta.run_id);
  EXPECT_EQ(a.meta.created_utc, b.meta.created_utc);
  EXPECT_EQ(a.meta.model_hash, b.meta.model_hash);
  EXPECT_EQ(a.meta.seed, b.meta.seed);
  EXPECT_EQ(a.meta.scenario, b.meta.scenario);
  EXPECT_EQ(a.meta.scene_file, b.meta.scene_file);
  EXPECT_EQ(a.meta.planner, b.meta.planner);
  EXPECT_EQ(a.meta.planner_version, b.meta.planner_version);
  EXPECT_EQ(a.meta.target_object, b.meta.target_object);
  ASSERT_EQ(a.meta.timings_s.size(), b.meta.timings_s.size());
  for (const auto& [name, secs] : a.meta.timings_s) {
    ASSERT_EQ(b.meta.timings_s.count(name), 1u) << name;
    EXPECT_BITS(secs, b.meta.timings_s.at(name));
  }
  ASSERT_EQ(a.planned.size(), b.planned.size());
  for (std::size_t i = 0; i < a.planned.size(); ++i) {
    EXPECT_BITS(a.planned[i].t_s, b.planned[i].t_s);
    ExpectSameArray(a.planned[i].q_rad, b.planned[i].q_rad);
    EXPECT_BITS(a.planned[i].gripper, b.planned[i].gripper);
  }
  ASSERT_EQ(a.executed.size(), b.executed.size());
  for (std::size_t i = 0; i < a.executed.size(); ++i) {
    const ExecutedSample& x = a.executed[i];
    const ExecutedSample& y = b.executed[i];
    EXPECT_BITS(x.t_s, y.t_s);
    ExpectSameArray(x.q_rad, y.q_rad);
    ExpectSameArray(x.qd_rad_s, y.qd_rad_s);
    EXPECT_BITS(x.gripper_cmd, y.gripper_cmd);
    EXPECT_BITS(x.gripper_opening_m, y.gripper_opening_m);
    EXPECT_EQ(x.has_finger_q, y.has_finger_q);
    ExpectSameArray(x.finger_q_rad, y.finger_q_rad);
    ExpectSamePose(x.X_WT, y.X_WT);
    ASSERT_EQ(x.X_WO.size(), y.X_WO.size());
    for (std::size_t k = 0; k < x.X_WO.size(); ++k) ExpectSamePose(x.X_WO[k], y.X_WO[k]);
  }
  ASSERT_EQ(a.contacts.size(), b.contacts.size());
  for (std::size_t i = 0; i < a.contacts.size(); ++i) {
    EXPECT_BITS(a.contacts[i].t_s, b.contacts[i].t_s);
    EXPECT_EQ(a.contacts[i].body_a, b.contacts[i].body_a);
    EXPECT_EQ(a.contacts[i].body_b, b.contacts[i].body_b);
    EXPECT_EQ(a.contacts[i].begin, b.contacts[i].begin);
  }
  const Verdict& v = a.verdict;
  const Verdict& w = b.verdict;
  EXPECT_EQ(v.evaluated, w.evaluated);
  EXPECT_EQ(v.success, w.success);
  EXPECT_EQ(v.reason, w.reason);
  EXPECT_BITS(v.tilt_deg, w.tilt_deg);
  EXPECT_BITS(v.place_error_m, w.place_error_m);
  EXPECT_EQ(v.on_rack, w.on_rack);
  EXPECT_EQ(v.touching_gripper, w.touching_gripper);
  EXPECT_EQ(v.dropped, w.dropped);
  EXPECT_EQ(v.arm_contacts, w.arm_contacts);
  EXPECT_EQ(v.joint_limit_violations, w.joint_limit_violations);
  EXPECT_EQ(v.contact_buffer_overflows, w.contact_buffer_overflows);
  EXPECT_EQ(v.constraint_buffer_overflows, w.constraint_buffer_overflows);
  EXPECT_EQ(v.findings, w.findings);
}

// Doubles that break naive formatting: thirds, subnormals, extremes, -0.0, long mantissas.
double Awkward(std::size_t k) {
  static const double kValues[] = {1.0 / 3.0,
                                   -2.0 / 3.0,
                                   1e-300,
                                   -0.0,
                                   std::numeric_limits<double>::denorm_min(),
                                   std::numeric_limits<double>::max(),
                                   -std::numeric_limits<double>::lowest() / 3.0,
                                   0.1 + 0.2,
                                   123456789.123456789,
                                   std::nextafter(1.0, 2.0),
                                   2.0,
                                   -1e-310,
                                   3.141592653589793,
                                   std::ldexp(1.0, -1074 + 52)};
  const std::size_t n = sizeof(kValues) / sizeof(kValues[0]);
  // Vary beyond the table: k-dependent values with full 53-bit mantissas.
  return k < n ? kValues[k] : kValues[k % n] / (1.0 + static_cast<double>(k) / 7.0);
}

TrajectoryLog AwkwardLog() {
  TrajectoryLog log;
  log.meta.run_id = "20240501T123456Z_test_abcdef";
  log.meta.created_utc = "2024-05-01T12:34:56.789Z";
  log.meta.model_hash = "cbf29ce484222325";
  log.meta.seed = std::numeric_limits<std::uint64_t>::max();
  log.meta.scenario = 3;
  log.meta.scene_file = "scenes/s3 \"quoted\" \\ ünïcode.json";
  log.meta.planner = "oracle";
  log.meta.planner_version = "0.1.0";
  log.meta.target_object = 4;
  log.meta.timings_s = {{"plan", 1.0 / 3.0}, {"execute", 1e-300}, {"render video", 12.5}};
  std::size_t k = 0;
  for (int i = 0; i < 50; ++i) {
    TrajectoryPoint p;
    p.t_s = 0.1 * i + Awkward(k++) * 1e-9;
    for (double& q : p.q_rad) q = Awkward(k++);
    p.gripper = (i % 2) ? 1.0 / 3.0 : -0.0;
    log.planned.push_back(p);
  }
  for (int i = 0; i < 400; ++i) {
    ExecutedSample s;
    s.t_s = 0.002 * i;
    for (double& q : s.q_rad) q = Awkward(k++);
    for (double& qd : s.qd_rad_s) qd = Awkward(k++);
    s.gripper_cmd = Awkward(k++);
    s.gripper_opening_m = Awkward(k++);
    s.has_finger_q = i % 3 != 0;  // optional: some samples without (as in logs before issue 16)
    if (s.has_finger_q)
      for (double& q : s.finger_q_rad) q = Awkward(k++);
    for (double& x : s.X_WT.p_m) x = Awkward(k++);
    for (double& x : s.X_WT.quat_wxyz) x = Awkward(k++);
    for (int o = 0; o < 3; ++o) {
      PoseWxyz X;
      for (double& x : X.p_m) x = Awkward(k++);
      for (double& x : X.quat_wxyz) x = Awkward(k++);
      s.X_WO.push_back(X);
    }
    log.executed.push_back(s);
  }
  log.contacts = {{1.0 / 3.0, "gripper_left_pad", "obj_0", true},
                  {0.7, "panda_link6", "obstacle_1", true},
                  {2.0 / 3.0, "gripper_left_pad", "obj_0", false}};
  log.verdict.evaluated = true;
  log.verdict.success = false;
  log.verdict.reason = "object tilted 31.2 deg on the rack";
  log.verdict.tilt_deg = 31.2;
  log.verdict.place_error_m = 1.0 / 3.0 * 0.1;
  log.verdict.on_rack = true;
  log.verdict.touching_gripper = false;
  log.verdict.dropped = true;
  log.verdict.arm_contacts = 2;
  log.verdict.joint_limit_violations = 1;
  log.verdict.contact_buffer_overflows = 0;
  log.verdict.constraint_buffer_overflows = 7;
  log.verdict.findings = {"tilt 31.2 deg > 15 deg", "panda_link6 touched obstacle_1 at t=0.7 s", ""};
  return log;
}

// A temporary directory per test.
class LogJsonTest : public ::testing::Test {
 protected:
  void SetUp() override {
    const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
    dir_ = fs::temp_directory_path() / ("twinpick_logjson_" + std::to_string(::getpid()) + "_" + info->name());
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  void TearDown() override { fs::remove_all(dir_); }

  std::string WriteText(const std::string& name, const std::string& text) {
    const std::string path = (dir_ / name).string();
    std::ofstream(path, std::ios::binary) << text;
    return path;
  }

  fs::path dir_;
};

// The error message of an InputError from f, or "" when f does not throw one.
template <typename F>
std::string InputErrorOf(F&& f) {
  try {
    f();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST_F(LogJsonTest, FileRoundTripIsBitExact) {
  const TrajectoryLog log = AwkwardLog();
  const std::string path = (dir_ / "log.json").string();
  WriteLogJson(log, path);
  const TrajectoryLog back = ReadLogJson(path);
  ExpectSameLog(log, back);
  // Writing the read-back log gives the same bytes again.
  const std::string path2 = (dir_ / "log2.json").string();
  WriteLogJson(back, path2);
  std::ifstream a(path), b(path2);
  EXPECT_EQ(std::string(std::istreambuf_iterator<char>(a), {}), std::string(std::istreambuf_iterator<char>(b), {}));
}

TEST_F(LogJsonTest, NegativeZeroSurvives) {
  TrajectoryLog log = AwkwardLog();
  log.executed[0].q_rad[0] = -0.0;
  const TrajectoryLog back = LogFromJson(json::parse(LogToJson(log).dump()), "mem");
  EXPECT_TRUE(std::signbit(back.executed[0].q_rad[0]));
  EXPECT_EQ(back.executed[0].q_rad[0], 0.0);
}

TEST_F(LogJsonTest, NanAndInfAreRefusedOnWriteWithTheFieldName) {
  TrajectoryLog log = AwkwardLog();
  log.executed[12].qd_rad_s[3] = std::numeric_limits<double>::quiet_NaN();
  const std::string path = (dir_ / "log.json").string();
  try {
    WriteLogJson(log, path);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "executed[12].qd_rad_s[3]")) << e.what();
    EXPECT_TRUE(Contains(e.what(), path)) << e.what();
    EXPECT_TRUE(Contains(e.what(), "NaN")) << e.what();
  }
  EXPECT_FALSE(fs::exists(path));
  EXPECT_TRUE(fs::is_empty(dir_));

  TrajectoryLog inf_log = AwkwardLog();
  inf_log.meta.timings_s["plan"] = std::numeric_limits<double>::infinity();
  try {
    LogToJson(inf_log);
    FAIL() << "expected std::runtime_error";
  } catch (const std::runtime_error& e) {
    EXPECT_TRUE(Contains(e.what(), "meta.timings_s.plan")) << e.what();
  }
  TrajectoryLog pose_log = AwkwardLog();
  pose_log.executed[2].X_WO[1].quat_wxyz[2] = -std::numeric_limits<double>::infinity();
  EXPECT_THROW(LogToJson(pose_log), std::runtime_error);
}

TEST_F(LogJsonTest, NonFiniteNumbersAreRefusedOnRead) {
  json j = LogToJson(AwkwardLog());
  j["planned"][2]["gripper"] = std::numeric_limits<double>::quiet_NaN();
  EXPECT_TRUE(Contains(InputErrorOf([&] { LogFromJson(j, "mem.json"); }), "field 'planned[2].gripper'"));
  // JSON text with an overflowing number is not a valid log either.
  const std::string path = WriteText("big.json", R"({"schema":"twinpick.log","version":1,"x":1e400})");
  EXPECT_TRUE(Contains(InputErrorOf([&] { ReadLogJson(path); }), path));
}

TEST_F(LogJsonTest, PlanFileWithoutExecutionPartsReads) {
  json j = LogToJson(AwkwardLog());
  j.erase("executed");
  j.erase("contacts");
  j.erase("verdict");
  const TrajectoryLog plan = LogFromJson(j, "plan.json");
  EXPECT_EQ(plan.planned.size(), 50u);
  EXPECT_TRUE(plan.executed.empty());
  EXPECT_TRUE(plan.contacts.empty());
  EXPECT_FALSE(plan.verdict.evaluated);
}

TEST_F(LogJsonTest, WrongSchemaNameIsAnInputError) {
  json j = LogToJson(AwkwardLog());
  j["schema"] = "twinpick.plan";
  const std::string msg = InputErrorOf([&] { LogFromJson(j, "plan.json"); });
  EXPECT_TRUE(Contains(msg, "plan.json: field 'schema'")) << msg;
  EXPECT_TRUE(Contains(msg, "twinpick.log")) << msg;
}

TEST_F(LogJsonTest, UnknownVersionNamesFileFieldAndSupportedVersion) {
  json j = LogToJson(AwkwardLog());
  j["version"] = 2;
  j["new_in_v2"] = true;  // the version error comes first, not an unknown-field error
  const std::string path = WriteText("v2.json", j.dump());
  const std::string msg = InputErrorOf([&] { ReadLogJson(path); });
  EXPECT_TRUE(Contains(msg, path + ": field 'version'")) << msg;
  EXPECT_TRUE(Contains(msg, "version 2")) << msg;
  EXPECT_TRUE(Contains(msg, "reads version 1")) << msg;
  j["version"] = "1";
  EXPECT_TRUE(Contains(InputErrorOf([&] { LogFromJson(j, "s.json"); }), "field 'version'"));
}

TEST_F(LogJsonTest, WrongJointCountNamesThePoint) {
  json j = LogToJson(AwkwardLog());
  j["planned"][3]["q_rad"].erase(6);
  const std::string msg = InputErrorOf([&] { LogFromJson(j, "plan.json"); });
  EXPECT_TRUE(Contains(msg, "field 'planned[3].q_rad'")) << msg;
  EXPECT_TRUE(Contains(msg, "wrong joint count")) << msg;
  EXPECT_TRUE(Contains(msg, "expected 7 values, got 6")) << msg;

  json k = LogToJson(AwkwardLog());
  k["executed"][5]["qd_rad_s"].push_back(0.0);
  EXPECT_TRUE(Contains(InputErrorOf([&] { LogFromJson(k, "log.json"); }), "field 'executed[5].qd_rad_s'"));
  json p = LogToJson(AwkwardLog());
  p["executed"][1]["X_WO"][2]["quat_wxyz"].erase(0);
  EXPECT_TRUE(Contains(InputErrorOf([&] { LogFromJson(p, "log.json"); }),
                       "field 'executed[1].X_WO[2].quat_wxyz': wrong quaternion length: expected 4 values, got 3"));
}

TEST_F(LogJsonTest, MissingFieldsAreNamed) {
  const json good = LogToJson(AwkwardLog());
  const auto missing = [&](const std::function<void(json&)>& drop) {
    json j = good;
    drop(j);
    return InputErrorOf([&] { LogFromJson(j, "log.json"); });
  };
  EXPECT_TRUE(Contains(missing([](json& j) { j.erase("meta"); }), "field 'meta': missing required field"));
  EXPECT_TRUE(Contains(missing([](json& j) { j.erase("planned"); }), "field 'planned': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j.erase("schema"); }), "field 'schema': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j.erase("version"); }), "field 'version': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j["meta"].erase("seed"); }), "field 'meta.seed': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j["planned"][7].erase("t_s"); }), "field 'planned[7].t_s': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j["executed"][9]["X_WT"].erase("p_m"); }),
                       "field 'executed[9].X_WT.p_m': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j["contacts"][1].erase("begin"); }), "field 'contacts[1].begin': missing"));
  EXPECT_TRUE(Contains(missing([](json& j) { j["verdict"].erase("findings"); }), "field 'verdict.findings': missing"));
}

TEST_F(LogJsonTest, WrongTypesRangesAndUnknownFieldsAreNamed) {
  const json good = LogToJson(AwkwardLog());
  const auto broken = [&](const std::function<void(json&)>& edit) {
    json j = good;
    edit(j);
    return InputErrorOf([&] { LogFromJson(j, "log.json"); });
  };
  EXPECT_TRUE(Contains(broken([](json& j) { j["planned"][0]["t_s"] = "0.0"; }),
                       "field 'planned[0].t_s': expected a number, got string"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["meta"]["seed"] = -1; }), "field 'meta.seed'"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["meta"]["scenario"] = 1.5; }), "field 'meta.scenario': expected an integer"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["verdict"]["arm_contacts"] = -2; }), "field 'verdict.arm_contacts'"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["verdict"]["arm_contacts"] = 1ll << 40; }), "field 'verdict.arm_contacts'"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["verdict"]["success"] = 1; }), "field 'verdict.success': expected true or false"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["meta"]["sed"] = 3; }), "field 'meta.sed': unknown field"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["planned"] = json::object(); }), "field 'planned': expected an array"));
  EXPECT_TRUE(Contains(broken([](json& j) { j["executed"][4]["X_WO"].erase(0); }),
                       "field 'executed[4].X_WO': expected 3 object poses (as executed[0]), got 2"));
  EXPECT_TRUE(Contains(InputErrorOf([] { LogFromJson(json::array(), "log.json"); }), "expected an object"));
}

TEST_F(LogJsonTest, UnreadableFilesAreInputErrors) {
  const std::string missing = (dir_ / "missing.json").string();
  EXPECT_TRUE(Contains(InputErrorOf([&] { ReadLogJson(missing); }), missing + ": cannot open file"));
  const std::string garbage = WriteText("garbage.json", "{\"schema\": \"twinpick.log\", ");
  EXPECT_TRUE(Contains(InputErrorOf([&] { ReadLogJson(garbage); }), garbage + ": not valid JSON"));
}

}  // namespace
}  // namespace twinpick::twin
