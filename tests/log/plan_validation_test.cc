// Plan validation: every rule fires with the right field, and a good plan passes.
#include "twin/plan_validation.h"

#include <gtest/gtest.h>

#include <functional>
#include <limits>

#include "twin/data_paths.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

// Franka Panda position limits [rad] (datasheet).
const std::array<double, 7> kMin = {-2.8973, -1.7628, -2.8973, -3.0718, -2.8973, -0.0175, -2.8973};
const std::array<double, 7> kMax = {2.8973, 1.7628, 2.8973, -0.0698, 2.8973, 3.7525, 2.8973};

JointTrajectory GoodPlan() {
  JointTrajectory plan(20);
  for (int i = 0; i < 20; ++i) {
    plan[i].t_s = 0.5 * i;
    plan[i].q_rad = {0.0, -0.785, 0.0, -2.356, 0.0, 1.571, 0.785};
    plan[i].q_rad[0] = -1.0 + 0.1 * i;
    plan[i].gripper = i < 10 ? 0.0 : 1.0;
  }
  return plan;
}

// The InputError message for a plan edited by edit, or "" when it passes.
std::string ErrorOf(const std::function<void(JointTrajectory&)>& edit) {
  JointTrajectory plan = GoodPlan();
  edit(plan);
  try {
    ValidatePlan(plan, kMin, kMax, "plan.json");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

bool Contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(PlanValidationTest, GoodPlanAndBoundaryValuesPass) {
  EXPECT_NO_THROW(ValidatePlan(GoodPlan(), kMin, kMax, "plan.json"));
  // Limits are inclusive; the first time may be 0 and the last may be exactly the bound.
  EXPECT_EQ(ErrorOf([](JointTrajectory& p) {
              p[3].q_rad = kMin;
              p[4].q_rad = kMax;
              p[5].gripper = 1.0;
              p[6].gripper = 0.0;
              p.back().t_s = kMaxPlanDuration_s;
            }),
            "");
  EXPECT_EQ(ErrorOf([](JointTrajectory& p) { p.resize(2); }), "");
}

TEST(PlanValidationTest, TooFewPoints) {
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p.clear(); }),
                       "plan.json: field 'planned': a plan needs at least 2 points, got 0"));
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p.resize(1); }), "got 1"));
}

TEST(PlanValidationTest, NonFiniteValues) {
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p[5].t_s = kNaN; }), "field 'planned[5].t_s'"));
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p[12].q_rad[3] = kNaN; }), "field 'planned[12].q_rad[3]'"));
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p[12].q_rad[6] = -kInf; }),
                       "field 'planned[12].q_rad[6]': joint position must be finite"));
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p[1].gripper = kInf; }), "field 'planned[1].gripper'"));
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p.back().t_s = kInf; }), "must be finite"));
}

TEST(PlanValidationTest, NegativeFirstTime) {
  const std::string msg = ErrorOf([](JointTrajectory& p) { p[0].t_s = -0.25; });
  EXPECT_TRUE(Contains(msg, "field 'planned[0].t_s': the first time must be >= 0 s, got -0.25 s")) << msg;
}

TEST(PlanValidationTest, TimeMustIncreaseStrictly) {
  std::string msg = ErrorOf([](JointTrajectory& p) { p[7].t_s = p[6].t_s; });
  EXPECT_TRUE(Contains(msg, "field 'planned[7].t_s': time must increase strictly")) << msg;
  msg = ErrorOf([](JointTrajectory& p) { p[4].t_s = 1.0; });  // before planned[3] at 1.5 s
  EXPECT_TRUE(Contains(msg, "field 'planned[4].t_s'")) << msg;
  EXPECT_TRUE(Contains(msg, "planned[3].t_s = 1.5 s")) << msg;
}

TEST(PlanValidationTest, DurationBound) {
  const std::string msg = ErrorOf([](JointTrajectory& p) { p.back().t_s = 600.5; });
  EXPECT_TRUE(Contains(msg, "field 'planned[19].t_s'")) << msg;
  EXPECT_TRUE(Contains(msg, "maximum plan duration [0, 600] s")) << msg;
}

TEST(PlanValidationTest, JointLimitsGiveValueAndRange) {
  std::string msg = ErrorOf([](JointTrajectory& p) { p[12].q_rad[3] = -0.05; });
  EXPECT_TRUE(Contains(msg, "field 'planned[12].q_rad[3]'")) << msg;
  EXPECT_TRUE(Contains(msg, "-0.05 rad")) << msg;
  EXPECT_TRUE(Contains(msg, "panda_joint4")) << msg;
  EXPECT_TRUE(Contains(msg, "[-3.0718, -0.0698] rad")) << msg;
  // A value a hair past the limit is caught and printed distinctly from the limit.
  msg = ErrorOf([](JointTrajectory& p) { p[0].q_rad[0] = std::nextafter(kMax[0], 10.0); });
  EXPECT_TRUE(Contains(msg, "field 'planned[0].q_rad[0]': joint position 2.8973000000000004 rad")) << msg;
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p[2].q_rad[5] = -0.02; }), "field 'planned[2].q_rad[5]'"));
}

TEST(PlanValidationTest, GripperRange) {
  std::string msg = ErrorOf([](JointTrajectory& p) { p[9].gripper = 1.01; });
  EXPECT_TRUE(Contains(msg, "field 'planned[9].gripper': gripper command 1.01 is outside the allowed range [0, 1]")) << msg;
  EXPECT_TRUE(Contains(ErrorOf([](JointTrajectory& p) { p[3].gripper = -0.001; }), "field 'planned[3].gripper'"));
}

TEST(PlanValidationTest, BadLimitsAreAProgrammingError) {
  std::array<double, 7> lo = kMin;
  lo[2] = 3.0;
  EXPECT_THROW(ValidatePlan(GoodPlan(), lo, kMax, "plan.json"), std::invalid_argument);
}

TEST(PlanValidationTest, ArmJointLimitsReadTheCellModel) {
  const ModelPtr m = LoadCellModel(MjcfDir());
  const CellIndex index = CellIndex::Resolve(*m);
  const JointLimits limits = ArmJointLimits(*m, index);
  for (int j = 0; j < 7; ++j) {
    const std::string name = "panda_joint" + std::to_string(j + 1);
    const int id = mj_name2id(m.get(), mjOBJ_JOINT, name.c_str());
    ASSERT_GE(id, 0) << name;
    EXPECT_EQ(limits.q_min_rad[j], m->jnt_range[2 * id]) << name;
    EXPECT_EQ(limits.q_max_rad[j], m->jnt_range[2 * id + 1]) << name;
    EXPECT_LT(limits.q_min_rad[j], limits.q_max_rad[j]) << name;
  }
  // The limits feed ValidatePlan directly.
  JointTrajectory plan(2);
  for (auto& p : plan) {
    for (int j = 0; j < 7; ++j) p.q_rad[j] = 0.5 * (limits.q_min_rad[j] + limits.q_max_rad[j]);
  }
  plan[1].t_s = 1.0;
  EXPECT_NO_THROW(ValidatePlan(plan, limits, "plan.json"));
  plan[1].q_rad[6] = limits.q_max_rad[6] + 0.01;
  EXPECT_THROW(ValidatePlan(plan, limits, "plan.json"), InputError);
  // An arm joint without a range is refused, naming the joint.
  ModelPtr unlimited(mj_copyModel(nullptr, m.get()));
  unlimited->jnt_limited[index.arm_joint[2]] = 0;
  try {
    ArmJointLimits(*unlimited, index);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_TRUE(Contains(e.what(), "panda_joint3")) << e.what();
  }
}

}  // namespace
}  // namespace twinpick::twin
