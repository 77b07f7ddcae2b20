// Gravity-less grasp simulation in the floating 2F-85: held boxes resist measurable forces in
// every hand direction, thin air holds nothing, a hand inside the object is a collision, and
// power (deeper) differs from precision.
#include "twin/grasp_simulation.h"

#include <chrono>
#include <cstdio>

#include <gtest/gtest.h>

#include "twin/data_paths.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

// A box mesh centred on the object origin [m].
TriangleMesh BoxMesh(double hx, double hy, double hz) {
  TriangleMesh mesh;
  for (int i = 0; i < 8; ++i)
    mesh.vertices_m.emplace_back((i & 1 ? hx : -hx), (i & 2 ? hy : -hy), (i & 4 ? hz : -hz));
  const int f[12][3] = {{0, 2, 1}, {1, 2, 3}, {4, 5, 6}, {5, 7, 6}, {0, 1, 4}, {1, 5, 4},
                        {2, 6, 3}, {3, 6, 7}, {0, 4, 2}, {2, 4, 6}, {1, 3, 5}, {3, 7, 5}};
  for (const auto& t : f) mesh.faces.emplace_back(t[0], t[1], t[2]);
  return mesh;
}

ObjectDescriptor BoxDescriptor() {
  ObjectDescriptor o;
  o.name = "test_box";
  o.category = "box";
  o.mass_kg = 0.2;
  o.friction = 0.8;
  return o;
}

// Top grasp: approach -z_O, closing along x_O, TCP at height z_O.
Eigen::Isometry3d TopGrasp(double z_O) {
  Eigen::Matrix3d R;
  R.col(1) = Eigen::Vector3d::UnitX();
  R.col(2) = -Eigen::Vector3d::UnitZ();
  R.col(0) = R.col(1).cross(R.col(2));
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = R;
  X.translation() = Eigen::Vector3d(0, 0, z_O);
  return X;
}

class GraspSimulationTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    sim_ = new ObjectGraspSimulator(BoxDescriptor(), BoxMesh(0.025, 0.03, 0.05), MjcfDir());
  }
  static void TearDownTestSuite() {
    delete sim_;
    sim_ = nullptr;
  }
  static ObjectGraspSimulator* sim_;
};
ObjectGraspSimulator* GraspSimulationTest::sim_ = nullptr;

void Print(const char* label, const GraspSimulationResult& r, double ms) {
  std::printf("[ %s ] %s opening %.1f mm, forces N: %.0f %.0f %.0f %.0f %.0f %.0f, %d steps, %.0f ms\n", label,
              ToString(r.status), r.opening_m * 1e3, r.rejection_force_N[0], r.rejection_force_N[1],
              r.rejection_force_N[2], r.rejection_force_N[3], r.rejection_force_N[4], r.rejection_force_N[5], r.steps,
              ms);
}

GraspSimulationResult Timed(ObjectGraspSimulator& sim, const Eigen::Isometry3d& X_OH, const char* label,
                            double preclose_width_m = 0.0) {
  const auto t0 = std::chrono::steady_clock::now();
  GraspSimulationResult r = sim.Simulate(X_OH, preclose_width_m);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  Print(label, r, ms);
  return r;
}

TEST_F(GraspSimulationTest, PrecisionGraspOfABoxResistsEveryDirection) {
  const GraspSimulationResult r = Timed(*sim_, TopGrasp(0.03), "precision");
  ASSERT_EQ(r.status, GraspSimStatus::kHeld) << r.message;
  // The box is 50 mm along the closing axis: the pads stop there.
  EXPECT_NEAR(r.opening_m, 0.050, 0.004);
  for (int i = 0; i < kNumDisturbanceDirections; ++i) EXPECT_GT(r.rejection_force_N[i], 1.0) << "direction " << i;
  // The ramp tops out at force_max_N: nothing exceeds it.
  for (double f : r.rejection_force_N) EXPECT_LE(f, 100.0);
  // Starting the close part-way (the candidate's width known) gives nearly the same grasp.
  const GraspSimulationResult pre = Timed(*sim_, TopGrasp(0.03), "precision, preclosed", 0.050);
  ASSERT_EQ(pre.status, GraspSimStatus::kHeld) << pre.message;
  EXPECT_LT(pre.steps, r.steps);
  EXPECT_NEAR(pre.opening_m, r.opening_m, 0.002);
  for (int i = 0; i < kNumDisturbanceDirections; ++i)
    EXPECT_NEAR(pre.rejection_force_N[i], r.rejection_force_N[i], 0.25 * r.rejection_force_N[i] + 2.0) << i;
}

TEST_F(GraspSimulationTest, ThinAirHoldsNothing) {
  const GraspSimulationResult r = Timed(*sim_, TopGrasp(0.20), "thin air");
  EXPECT_EQ(r.status, GraspSimStatus::kNoGrasp);
  EXPECT_LT(r.opening_m, 0.01);
  for (double f : r.rejection_force_N) EXPECT_EQ(f, 0.0);
}

TEST_F(GraspSimulationTest, HandInsideTheObjectIsACollision) {
  // Closing axis along y_O (60 mm) but the TCP at the box centre with the housing inside it.
  const GraspSimulationResult r = sim_->Simulate(TopGrasp(-0.06));
  EXPECT_EQ(r.status, GraspSimStatus::kCollision) << r.message;
  for (double f : r.rejection_force_N) EXPECT_EQ(f, 0.0);
}

TEST_F(GraspSimulationTest, PowerDiffersFromPrecision) {
  const GraspSimulationResult precision = sim_->Simulate(TopGrasp(0.03));
  const GraspSimulationResult power = Timed(*sim_, TopGrasp(0.03 - 0.018), "power");
  ASSERT_EQ(precision.status, GraspSimStatus::kHeld);
  ASSERT_EQ(power.status, GraspSimStatus::kHeld) << power.message;
  // The object sits deeper in the hand and the forces differ somewhere.
  EXPECT_GT(precision.X_HO_grasped.translation().z() - power.X_HO_grasped.translation().z(), 0.010);
  double diff = 0.0;
  for (int i = 0; i < kNumDisturbanceDirections; ++i)
    diff += std::abs(power.rejection_force_N[i] - precision.rejection_force_N[i]);
  EXPECT_GT(diff, 1.0);
}

TEST_F(GraspSimulationTest, DeterministicAndOffCentreGraspsResistLess) {
  const GraspSimulationResult a = sim_->Simulate(TopGrasp(0.03));
  const GraspSimulationResult b = sim_->Simulate(TopGrasp(0.03));
  EXPECT_EQ(a.rejection_force_N, b.rejection_force_N);
  // A grasp near the box's end (COM 40 mm away along the approach) turns under forces across it.
  Eigen::Isometry3d X = TopGrasp(0.045);
  const GraspSimulationResult end = Timed(*sim_, X, "near the end");
  ASSERT_EQ(end.status, GraspSimStatus::kHeld);
  const double sum_centre = a.rejection_force_N[0] + a.rejection_force_N[1];
  const double sum_end = end.rejection_force_N[0] + end.rejection_force_N[1];
  EXPECT_LE(sum_end, sum_centre);
}

TEST(GraspSimulationOptionsTest, RejectsBadOptions) {
  GraspSimulationOptions o;
  std::string why;
  EXPECT_TRUE(o.IsValid(&why));
  o.force_max_N = -1;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("force_max_N"), std::string::npos);
  EXPECT_THROW(ObjectGraspSimulator(BoxDescriptor(), BoxMesh(0.02, 0.02, 0.02), MjcfDir(), o), InputError);
}

}  // namespace
}  // namespace twinpick::twin
