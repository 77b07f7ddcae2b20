// `twinpick validate` end to end: the oracle's plan is approved (JSON and CSV alike), a plan
// for another scene and a too-fast plan are rejected with the reason, malformed input exits 2
// and writes nothing.
#include <filesystem>
#include <fstream>
#include <set>

#include <gtest/gtest.h>

#include "workflows/validation/plan_input.h"
#include "tests/app/run_twinpick.h"
#include "tests/validate/crafted_plans.h"
#include "tests/validate/validate_fixture.h"
#include "common/input_error.h"

namespace twinpick::testing {
namespace {

namespace fs = std::filesystem;

void WriteText(const std::string& path, const std::string& text) {
  std::ofstream f(path, std::ios::binary);
  f << text;
}

size_t FilesIn(const std::string& dir) {
  size_t n = 0;
  for ([[maybe_unused]] const auto& e : fs::recursive_directory_iterator(dir)) ++n;
  return n;
}

TEST(ValidateCli, OraclePlanIsApprovedAsJsonAndAsCsv) {
  ValidateWorld& w = ValidateWorld::Get();
  const std::string report = w.dir + "/report_ok.json";
  const RunResult json = RunTwinpick("validate " + w.dir + "/plan_a.json --report " + report);
  EXPECT_EQ(json.exit_code, 0) << json.output;
  EXPECT_NE(json.output.find("VERDICT: APPROVED"), std::string::npos) << json.output;
  EXPECT_NE(json.output.find("[PASS] Physics execution in the twin"), std::string::npos) << json.output;
  EXPECT_TRUE(fs::exists(report));
  const RunResult csv = RunTwinpick("validate " + w.dir + "/plan_a.csv --scene " + w.dir + "/scene_a.json");
  EXPECT_EQ(csv.exit_code, json.exit_code) << csv.output;
  EXPECT_NE(csv.output.find("VERDICT: APPROVED"), std::string::npos) << csv.output;
}

TEST(ValidateCli, TooFastPlanIsRejectedTheSameWayAsJsonAndCsv) {
  ValidateWorld& w = ValidateWorld::Get();
  twin::TrajectoryLog fast = w.plan_a;
  fast.planned = TimeScaled(fast.planned, 0.3);
  twin::WriteLogJson(fast, w.dir + "/fast.json");
  WriteText(w.dir + "/fast.csv", twin::PlannedToCsv(fast.planned));
  const RunResult json = RunTwinpick("validate " + w.dir + "/fast.json");
  const RunResult csv = RunTwinpick("validate " + w.dir + "/fast.csv --scene " + w.dir + "/scene_a.json");
  EXPECT_EQ(json.exit_code, 1) << json.output;
  EXPECT_EQ(csv.exit_code, 1) << csv.output;
  for (const auto* r : {&json, &csv}) {
    EXPECT_NE(r->output.find("VERDICT: REJECTED"), std::string::npos) << r->output;
    EXPECT_NE(r->output.find("[FAIL] Joint velocity limits"), std::string::npos) << r->output;
    EXPECT_NE(r->output.find("reason: Joint velocity limits"), std::string::npos) << r->output;
  }
}

TEST(ValidateCli, PlanForSceneAAgainstSceneBIsRejectedWithTheReason) {
  ValidateWorld& w = ValidateWorld::Get();
  const RunResult r = RunTwinpick("validate " + w.dir + "/plan_a.json --scene " + w.SceneBFile());
  EXPECT_EQ(r.exit_code, 1) << r.output;
  EXPECT_NE(r.output.find("[FAIL] Plan recorded for this scene"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("recorded for another scene"), std::string::npos) << r.output;
  EXPECT_NE(r.output.find("seed 2"), std::string::npos) << r.output;
}

TEST(ValidateCli, MalformedInputExitsTwoAndWritesNothing) {
  ValidateWorld& w = ValidateWorld::Get();
  const std::string bad = w.dir + "/bad";
  fs::create_directories(bad);
  const std::string csv_header = "t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,gripper\n";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"empty.json", ""},
      {"garbage.txt", "hello world\n"},
      {"truncated.json", "{\"schema\": \"twinpick.log\", \"version\": 1, \"meta\": {"},
      {"version2.json", "{\"schema\": \"twinpick.log\", \"version\": 2}"},
      {"one_knot.csv", csv_header + "0,0,-0.785,0,-2.356,0,1.571,0.785,0\n"},
      {"bad_number.csv", csv_header + "0,0,-0.785,0,-2.356,0,1.571,0.785,0\n0.1,0,abc,0,-2.356,0,1.571,0.785,0\n"},
      {"backwards.csv", csv_header + "0.2,0,-0.785,0,-2.356,0,1.571,0.785,0\n0.1,0,-0.785,0,-2.356,0,1.571,0.785,0\n"},
      {"nan.csv", csv_header + "0,0,-0.785,0,-2.356,0,1.571,0.785,0\n0.1,nan,-0.785,0,-2.356,0,1.571,0.785,0\n"},
      {"gripper2.csv", csv_header + "0,0,-0.785,0,-2.356,0,1.571,0.785,0\n0.1,0,-0.785,0,-2.356,0,1.571,0.785,2\n"},
      {"short_row.csv", csv_header + "0,0,-0.785,0,-2.356,0,1.571,0.785\n"},
  };
  const std::string rec = w.dir + "/bad_recordings";
  fs::create_directories(rec);
  // Every case in-process (the loader throws InputError naming the file), two through the CLI
  // (InputError -> exit 2, no report, no run directory): the program's start-up costs ~1 s.
  const std::set<std::string> via_cli = {"truncated.json", "backwards.csv"};
  for (const auto& [name, text] : cases) {
    const std::string path = bad + "/" + name;
    WriteText(path, text);
    try {
      workflows::LoadPlanFile(path);
      ADD_FAILURE() << name << ": accepted";
    } catch (const twinpick::InputError& e) {
      EXPECT_NE(std::string(e.what()).find(name), std::string::npos) << e.what();
    }
    if (!via_cli.count(name)) continue;
    const std::string report = w.dir + "/bad_report.json";
    const RunResult r = RunTwinpick("validate " + path + " --scene " + w.dir + "/scene_a.json --report " + report +
                                    " --recordings " + rec);
    EXPECT_EQ(r.exit_code, 2) << name << ": " << r.output;
    EXPECT_NE(r.output.find(name), std::string::npos) << "the message names the file: " << r.output;
    EXPECT_FALSE(fs::exists(report)) << name;
    EXPECT_EQ(FilesIn(rec), 0u) << name;
  }
  // A CSV plan needs its scene; a missing file is bad input too.
  EXPECT_EQ(RunTwinpick("validate " + w.dir + "/plan_a.csv").exit_code, 2);
  EXPECT_EQ(RunTwinpick("validate " + w.dir + "/does_not_exist.json").exit_code, 2);
}

TEST(PlanInput, DetectsTheFormatAndNamesLineAndField) {
  ValidateWorld& w = ValidateWorld::Get();
  const workflows::PlanInput json = workflows::LoadPlanFile(w.dir + "/plan_a.json");
  const workflows::PlanInput csv = workflows::LoadPlanFile(w.dir + "/plan_a.csv");
  EXPECT_EQ(json.format, workflows::PlanFormat::kLogJson);
  EXPECT_EQ(csv.format, workflows::PlanFormat::kCsv);
  ASSERT_EQ(json.plan.planned.size(), csv.plan.planned.size());
  for (size_t i = 0; i < csv.plan.planned.size(); ++i) {
    EXPECT_EQ(json.plan.planned[i].t_s, csv.plan.planned[i].t_s);
    EXPECT_EQ(json.plan.planned[i].q_rad, csv.plan.planned[i].q_rad);
    EXPECT_EQ(json.plan.planned[i].gripper, csv.plan.planned[i].gripper);
  }
  try {
    workflows::ParsePlanText("t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,gripper\n0,0,0,0,0,0,0,0,0\n1,0,0,x,0,0,0,0,0\n",
                       "p.csv");
    FAIL() << "no error";
  } catch (const twinpick::InputError& e) {
    EXPECT_NE(std::string(e.what()).find("p.csv: field 'line 3, column 4 (q3_rad)'"), std::string::npos) << e.what();
  }
  // A position outside the joint range is not bad input: the limit check rejects it later.
  EXPECT_NO_THROW(workflows::ParsePlanText(
      "t_s,q1_rad,q2_rad,q3_rad,q4_rad,q5_rad,q6_rad,q7_rad,gripper\n0,0,0,0,0,0,0,0,0\n1,9,0,0,0,0,0,0,0\n", "p.csv"));
}

}  // namespace
}  // namespace twinpick::testing
