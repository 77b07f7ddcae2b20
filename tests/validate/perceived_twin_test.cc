// The perceived twin (issue 14): built from a frames folder written by `twinpick scene` (noisy
// depth, mask, pose estimate), it holds one body per seen object near where the object really
// is, with a plausible mass, the target where the estimate says; a plan from the same frames is
// validated in it by the CLI, with Monte Carlo, and bad flags are bad input.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "common/input_error.h"
#include "tests/app/run_twinpick.h"
#include "twin/scene.h"
#include "workflows/validation/perceived_twin.h"

namespace twinpick {
namespace {

namespace fs = std::filesystem;
using testing::RunResult;
using testing::RunTwinpick;

class PerceivedTwinTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = (fs::temp_directory_path() / ("twinpick_perceived_test_" + std::to_string(::getpid()))).string();
    fs::remove_all(dir_);
    const RunResult scene = RunTwinpick("scene --scenario 1 --seed 3 --out " + dir_ + "/frames --depth-noise kinect --pose-error default");
    ASSERT_EQ(scene.exit_code, 0) << scene.output;
  }
  static void TearDownTestSuite() { fs::remove_all(dir_); }
  static std::string dir_;
};
std::string PerceivedTwinTest::dir_;

TEST_F(PerceivedTwinTest, OneBodyPerSeenObjectNearTheTruth) {
  const twin::Scene truth = twin::LoadSceneJson(dir_ + "/frames/scene.json");
  const workflows::PerceivedTwin twin = workflows::BuildPerceivedTwin(dir_ + "/frames", 1, dir_ + "/meshes");
  ASSERT_EQ(twin.scene.objects.size(), truth.objects.size());
  for (size_t i = 0; i < twin.scene.objects.size(); ++i) {
    const auto& o = twin.scene.objects[i];
    const int label = twin.labels[i];
    const auto& real = truth.objects[static_cast<size_t>(label - 1)];  // `twinpick scene` labels object i as i + 1
    EXPECT_TRUE(fs::is_regular_file(o.descriptor.mesh_path));
    EXPECT_GT(o.descriptor.mass_kg, 0.01);
    EXPECT_LE(o.descriptor.mass_kg, 5.0);
    // The hull's frame is the estimate (target) or its base centre: within a few cm of the truth.
    EXPECT_LT((o.p_WO_m.head<2>() - real.p_WO_m.head<2>()).norm(), 0.04) << o.descriptor.name;
  }
  EXPECT_EQ(twin.labels[static_cast<size_t>(twin.scene.target_object)], truth.target_object + 1);
  // No ground truth inside: the bodies are named by label and made of the frame's meshes.
  for (const auto& o : twin.scene.objects) EXPECT_EQ(o.descriptor.category, "perceived");
}

TEST_F(PerceivedTwinTest, CliValidatesAFramesPlanWithMonteCarloAndRefusesBadFlags) {
  const RunResult plan = RunTwinpick("plan --planner diffusion --scenario 1 --frames " + dir_ + "/frames --threads 1 --out " +
                                     dir_ + "/plan.json");
  ASSERT_EQ(plan.exit_code, 0) << plan.output;
  const RunResult v = RunTwinpick("validate " + dir_ + "/plan.json --frames " + dir_ + "/frames --scenario 1 --trials 4 --threads 2 --report " +
                                  dir_ + "/report.json");
  EXPECT_TRUE(v.exit_code == 0 || v.exit_code == 1) << v.output;
  EXPECT_NE(v.output.find("perceived twin from"), std::string::npos) << v.output;
  EXPECT_NE(v.output.find("Monte Carlo: "), std::string::npos) << v.output;
  std::ifstream in(dir_ + "/report.json");
  const std::string report((std::istreambuf_iterator<char>(in)), {});
  EXPECT_NE(report.find("\"monte_carlo\""), std::string::npos);
  // The pre-flight report in the perceived twin, with its robustness section.
  const RunResult pre = RunTwinpick("preflight --plan " + dir_ + "/plan.json --frames " + dir_ + "/frames --scenario 1 --trials 3 " +
                                    "--width 320 --height 240 --fps 10 -o " + dir_ + "/preflight.html");
  EXPECT_TRUE(pre.exit_code == 0 || pre.exit_code == 1) << pre.output;
  const std::string html = testing::ReadText(dir_ + "/preflight.html");
  EXPECT_NE(html.find("pre-flight in the perceived twin from"), std::string::npos);
  EXPECT_NE(html.find("id=\"robustness\""), std::string::npos);
  EXPECT_EQ(RunTwinpick("preflight --frames " + dir_ + "/frames --scenario 1 -o " + dir_ + "/x.html").exit_code, 2);  // no --plan
  EXPECT_FALSE(fs::exists(dir_ + "/x.html"));

  // Bad input: exit 2 naming the flag or the file's field, no report written.
  std::ofstream(dir_ + "/bad_uncertainty.json") << R"({"object_yaw_sigma_deg": 90})";
  for (const auto& [args, what] : std::vector<std::pair<std::string, std::string>>{
           {"--frames " + dir_ + "/frames", "--scenario"},
           {"--frames " + dir_ + "/frames --scenario 1 --trials -3", "--trials"},
           {"--frames " + dir_ + "/frames --scenario 1 --trials 2 --min-success 1.5", "--min-success"},
           {"--frames " + dir_ + "/frames --scenario 1 --trials 2 --uncertainty " + dir_ + "/bad_uncertainty.json", "object_yaw_sigma_deg"},
           {"--frames " + dir_ + "/nowhere --scenario 1", "nowhere"}}) {
    const RunResult bad = RunTwinpick("validate " + dir_ + "/plan.json " + args + " --report " + dir_ + "/bad_report.json");
    EXPECT_EQ(bad.exit_code, 2) << args << "\n" << bad.output;
    EXPECT_NE(bad.output.find(what), std::string::npos) << args << "\n" << bad.output;
    EXPECT_FALSE(fs::exists(dir_ + "/bad_report.json")) << args;
  }
}

// `plan --frames --validate`: the returned plan records its validation in the perceived twin; a
// bar no candidate can pass (lower bound >= 1 from 2 runs) leaves no plan (exit 1, no file).
TEST_F(PerceivedTwinTest, PlanValidateRecordsTheValidationOrReturnsNoPlan) {
  const std::string base = "plan --planner diffusion --scenario 1 --frames " + dir_ + "/frames --threads 1 --validate ";
  const RunResult ok = RunTwinpick(base + "--validate-trials 2 --min-success 0 --max-validations 2 --out " + dir_ + "/validated.json");
  ASSERT_EQ(ok.exit_code, 0) << ok.output;
  const std::string plan = testing::ReadText(dir_ + "/validated.json");
  EXPECT_NE(plan.find("perceived twin of " + dir_ + "/frames: plan "), std::string::npos) << plan.substr(0, 2000);
  const RunResult none = RunTwinpick(base + "--validate-trials 2 --min-success 1 --max-validations 2 --out " + dir_ + "/never.json");
  EXPECT_EQ(none.exit_code, 1) << none.output;
  EXPECT_NE(none.output.find("turned down"), std::string::npos) << none.output;
  EXPECT_FALSE(fs::exists(dir_ + "/never.json"));
}

}  // namespace
}  // namespace twinpick
