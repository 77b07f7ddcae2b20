// CSV export of the executed and planned parts, and the strict planned-CSV reader.
#include <gtest/gtest.h>

#include <charconv>
#include <cstring>
#include <sstream>
#include <vector>

#include "common/input_error.h"
#include "twin/trajectory_log_io.h"

namespace twinpick::twin {
namespace {

std::vector<std::string> Split(const std::string& text, char sep) {
  std::vector<std::string> out;
  std::string item;
  std::istringstream in(text);
  while (std::getline(in, item, sep)) out.push_back(item);
  return out;
}

double ParseDouble(const std::string& s) {
  double v = 0.0;
  const auto res = std::from_chars(s.data(), s.data() + s.size(), v);
  EXPECT_EQ(res.ptr, s.data() + s.size()) << s;
  return v;
}

bool SameBits(double a, double b) { return std::memcmp(&a, &b, sizeof(double)) == 0; }

TrajectoryLog TwoObjectLog(int samples) {
  TrajectoryLog log;
  for (int i = 0; i < samples; ++i) {
    ExecutedSample s;
    s.t_s = 0.01 * i;
    for (int j = 0; j < 7; ++j) {
      s.q_rad[j] = (j + 1) / 3.0 + i;
      s.qd_rad_s[j] = -(j + 1) * 1e-7 * i;
    }
    s.gripper_cmd = i % 2;
    s.gripper_opening_m = 0.085 - 1e-4 * i;
    s.X_WT = {{0.5, -0.1, 0.3 + i * 1e-3}, {0.0, 1.0, 0.0, 0.0}};
    s.X_WO = {{{0.4, 0.0, 0.05}, {1.0, 0.0, 0.0, 0.0}}, {{0.45, 0.1 / 3.0, 0.05}, {0.5, 0.5, 0.5, 0.5}}};
    log.executed.push_back(s);
  }
  return log;
}

TEST(LogCsvTest, ExecutedHeaderNamesEveryColumn) {
  const std::string csv = ExecutedToCsv(TwoObjectLog(3));
  const std::string header = csv.substr(0, csv.find('\n'));
  EXPECT_EQ(header,
            "t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,"
            "qd1_rad_s,qd2_rad_s,qd3_rad_s,qd4_rad_s,qd5_rad_s,qd6_rad_s,qd7_rad_s,"
            "gripper_cmd,gripper_opening_m,tcp_x_m,tcp_y_m,tcp_z_m,tcp_qw,tcp_qx,tcp_qy,tcp_qz,"
            "obj0_x_m,obj0_y_m,obj0_z_m,obj0_qw,obj0_qx,obj0_qy,obj0_qz,"
            "obj1_x_m,obj1_y_m,obj1_z_m,obj1_qw,obj1_qx,obj1_qy,obj1_qz");
}

TEST(LogCsvTest, ExecutedHasOneRowPerSampleAndValuesParseBack) {
  const TrajectoryLog log = TwoObjectLog(25);
  const std::vector<std::string> lines = Split(ExecutedToCsv(log), '\n');
  ASSERT_EQ(lines.size(), 26u);
  const std::size_t columns = Split(lines[0], ',').size();
  EXPECT_EQ(columns, 1u + 7 + 7 + 2 + 7 + 2 * 7);
  for (std::size_t r = 1; r < lines.size(); ++r) EXPECT_EQ(Split(lines[r], ',').size(), columns) << r;
  // Row 8 is sample 7: q3 in column 3, qd7 in column 14, obj1_y_m in column 32 (0-based).
  const std::vector<std::string> row = Split(lines[8], ',');
  EXPECT_TRUE(SameBits(ParseDouble(row[3]), log.executed[7].q_rad[2])) << row[3];
  EXPECT_TRUE(SameBits(ParseDouble(row[14]), log.executed[7].qd_rad_s[6])) << row[14];
  EXPECT_TRUE(SameBits(ParseDouble(row[16]), log.executed[7].gripper_opening_m)) << row[16];
  EXPECT_TRUE(SameBits(ParseDouble(row[19]), log.executed[7].X_WT.p_m[2])) << row[19];
  EXPECT_TRUE(SameBits(ParseDouble(row[32]), log.executed[7].X_WO[1].p_m[1])) << row[32];
  EXPECT_TRUE(SameBits(ParseDouble(row[37]), log.executed[7].X_WO[1].quat_wxyz[3])) << row[37];
}

TEST(LogCsvTest, ExecutedRejectsInconsistentObjectCounts) {
  TrajectoryLog log = TwoObjectLog(4);
  log.executed[2].X_WO.pop_back();
  EXPECT_THROW(ExecutedToCsv(log), std::runtime_error);
}

JointTrajectory ThreePointPlan() {
  JointTrajectory plan(3);
  for (int i = 0; i < 3; ++i) {
    plan[i].t_s = i / 3.0;
    for (int j = 0; j < 7; ++j) plan[i].q_rad[j] = 0.1 * j - 1.0 / (i + 7.0);
    plan[i].gripper = i == 2 ? 1.0 : -0.0;
  }
  return plan;
}

TEST(LogCsvTest, PlannedRoundTripIsBitExact) {
  const JointTrajectory plan = ThreePointPlan();
  const std::string csv = PlannedToCsv(plan);
  EXPECT_EQ(csv.substr(0, csv.find('\n')), "t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,gripper");
  EXPECT_EQ(Split(csv, '\n').size(), 4u);
  const JointTrajectory back = PlannedFromCsv(csv, "plan.csv");
  ASSERT_EQ(back.size(), plan.size());
  for (std::size_t i = 0; i < plan.size(); ++i) {
    EXPECT_TRUE(SameBits(back[i].t_s, plan[i].t_s));
    for (int j = 0; j < 7; ++j) EXPECT_TRUE(SameBits(back[i].q_rad[j], plan[i].q_rad[j])) << i << "," << j;
    EXPECT_TRUE(SameBits(back[i].gripper, plan[i].gripper));
  }
}

TEST(LogCsvTest, PlannedReaderAcceptsCrlfAndSpaces) {
  const std::string text =
      "t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,gripper\r\n"
      "0, 0.1 ,0,0,-1.5,0,1.5,0.7,0\r\n"
      "2.5,0,0,0,-1.5,0,1.5,0.7,1\r\n";
  const JointTrajectory plan = PlannedFromCsv(text, "plan.csv");
  ASSERT_EQ(plan.size(), 2u);
  EXPECT_EQ(plan[0].q_rad[0], 0.1);
  EXPECT_EQ(plan[1].t_s, 2.5);
  EXPECT_EQ(plan[1].gripper, 1.0);
}

std::string CsvErrorOf(const std::string& text) {
  try {
    PlannedFromCsv(text, "plan.csv");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

TEST(LogCsvTest, PlannedReaderNamesLineAndColumn) {
  const std::string header = "t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,gripper\n";
  const std::string good_row = "0,0,0,0,-1.5,0,1.5,0.7,0\n";
  EXPECT_TRUE(Contains(CsvErrorOf(""), "plan.csv: field 'line 1 (header)'"));
  EXPECT_TRUE(Contains(CsvErrorOf("t_s,q1,q2,q3,q4,q5,q6,q7,gripper\n" + good_row), "field 'line 1 (header)'"));
  std::string msg = CsvErrorOf(header + good_row + "1,0,0,0,abc,0,1.5,0.7,0\n");
  EXPECT_TRUE(Contains(msg, "field 'line 3, column 5 (q4_rad)': expected a number, got 'abc'")) << msg;
  msg = CsvErrorOf(header + "0,0,0,0,-1.5,0,1.5,0.7\n");
  EXPECT_TRUE(Contains(msg, "field 'line 2': expected 9 columns")) << msg;
  EXPECT_TRUE(Contains(msg, "got 8")) << msg;
  EXPECT_TRUE(Contains(CsvErrorOf(header + good_row + "1,0,0,0,-1.5,0,1.5,0.7,0,5\n"), "field 'line 3'"));
  EXPECT_TRUE(Contains(CsvErrorOf(header + "nan,0,0,0,-1.5,0,1.5,0.7,0\n"), "field 'line 2, column 1 (t_s)': expected a finite"));
  EXPECT_TRUE(Contains(CsvErrorOf(header + "0,0,0,0,-1.5,0,1.5,0.7,inf\n"), "column 9 (gripper)"));
  EXPECT_TRUE(Contains(CsvErrorOf(header + "0,0,0,,-1.5,0,1.5,0.7,0\n"), "column 4 (q3_rad)"));
  EXPECT_TRUE(Contains(CsvErrorOf(header + "0,0,0,1.5x,-1.5,0,1.5,0.7,0\n"), "column 4 (q3_rad)"));
  EXPECT_TRUE(Contains(CsvErrorOf(header + good_row + "\n" + good_row), "field 'line 3'"));
}

}  // namespace
}  // namespace twinpick::twin
