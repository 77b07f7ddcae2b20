// The antipodal sampler on analytic shapes: contacts, cone, widths, table, collisions, score
// order, determinism, and input errors.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "grasp_test_meshes.h"
#include "planner/grasp/antipodal_sampler.h"
#include "planner/grasp/gripper_boxes.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

using testing::Box;
using testing::Cylinder;

// Independent checks every candidate must pass on `mesh`.
void ExpectValidCandidates(const MeshW& mesh, const std::vector<GraspCandidate>& candidates,
                           const GripperGeometry& g, const AntipodalOptions& o) {
  const double cone = std::atan(o.friction_coefficient);
  const std::vector<Eigen::Vector3d> surface = testing::DenseSurfacePoints(mesh, 0.002);
  for (size_t i = 0; i < candidates.size(); ++i) {
    SCOPED_TRACE("candidate " + std::to_string(i));
    const GraspCandidate& c = candidates[i];
    const Eigen::Matrix3d R = c.X_WH.linear();
    // A proper rotation.
    EXPECT_NEAR((R.transpose() * R - Eigen::Matrix3d::Identity()).norm(), 0.0, 1e-9);
    EXPECT_NEAR(R.determinant(), 1.0, 1e-9);
    // Width within the stroke; contacts at TCP -/+ width/2 along y.
    EXPECT_NEAR((c.p_contact2_W - c.p_contact1_W).norm(), c.width_m, 1e-9);
    EXPECT_GE(c.width_m, g.min_width_m);
    EXPECT_LE(c.width_m, g.max_width_m);
    EXPECT_NEAR((c.X_WH * Eigen::Vector3d(0, -0.5 * c.width_m, 0) - c.p_contact1_W).norm(), 0.0, 1e-9);
    EXPECT_NEAR((c.X_WH * Eigen::Vector3d(0, 0.5 * c.width_m, 0) - c.p_contact2_W).norm(), 0.0, 1e-9);
    // Contacts on the surface; their normals (any triangle there) within the cone.
    const Eigen::Vector3d y = R.col(1);
    const std::vector<int> at1 = testing::TrianglesAt(mesh, c.p_contact1_W, 1e-7);
    const std::vector<int> at2 = testing::TrianglesAt(mesh, c.p_contact2_W, 1e-7);
    ASSERT_FALSE(at1.empty());
    ASSERT_FALSE(at2.empty());
    double best1 = M_PI, best2 = M_PI;
    for (int t : at1) best1 = std::min(best1, std::acos(std::clamp(-testing::TriangleNormal(mesh, t).dot(y), -1.0, 1.0)));
    for (int t : at2) best2 = std::min(best2, std::acos(std::clamp(testing::TriangleNormal(mesh, t).dot(y), -1.0, 1.0)));
    EXPECT_LE(best1, cone + 1e-9);
    EXPECT_LE(best2, cone + 1e-9);
    EXPECT_NEAR(c.antipodal_angle_rad, std::max(best1, best2), 1e-6);
    // Nothing of the gripper below the table clearance.
    EXPECT_GE(testing::LowestTestCornerZ(testing::TestGripperBoxes(g, c.width_m, 0.0), c.X_WH),
              o.table_z_m + o.table_clearance_m - 1e-9);
    // No surface point inside a finger (past the contact slack) or the palm.
    EXPECT_EQ(testing::PointsInsideBoxes(surface, testing::TestGripperBoxes(g, c.width_m, o.contact_slack_m),
                                         c.X_WH, 1e-6),
              0);
    // Approach limit.
    EXPECT_LE(R(2, 2), -o.min_approach_up + 1e-12);
    // Score = weighted terms, each in [0, 1].
    for (double term : {c.antipodal_quality, c.com_quality, c.vertical_quality, c.support_quality}) {
      EXPECT_GE(term, 0.0);
      EXPECT_LE(term, 1.0);
    }
    const GraspScoreWeights& w = o.weights;
    EXPECT_NEAR(c.score, w.antipodal * c.antipodal_quality + w.com * c.com_quality +
                             w.vertical * c.vertical_quality + w.support * c.support_quality, 1e-12);
    EXPECT_NEAR(c.vertical_quality, std::max(0.0, -R(2, 2)), 1e-12);
    // Sorted best first.
    if (i > 0) {
      EXPECT_LE(c.score, candidates[i - 1].score);
    }
  }
  EXPECT_LE(static_cast<int>(candidates.size()), o.max_candidates);
}

TEST(AntipodalSampler, CylinderCandidatesAreValidAndSixtyMillimetresWide) {
  const MeshW mesh = Cylinder(0.030, 0.120);
  const GripperGeometry g;
  AntipodalOptions o;
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
  ASSERT_GE(candidates.size(), 10u);
  ExpectValidCandidates(mesh, candidates, g, o);
  // Facet-to-facet diameter of a 48-gon: 2 r cos(pi/48).
  for (const auto& c : candidates) EXPECT_NEAR(c.width_m, 0.060 * std::cos(M_PI / 48), 2e-4);
}

TEST(AntipodalSampler, UprightCylinderHasTopDownCandidatesFirst) {
  const MeshW mesh = Cylinder(0.030, 0.120);
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), {}, {});
  ASSERT_FALSE(candidates.empty());
  int top_down = 0;
  for (const auto& c : candidates) top_down += c.X_WH.linear()(2, 2) < -0.99;
  EXPECT_GT(top_down, 0);
  // The best one approaches within 30 degrees of straight down.
  EXPECT_LT(candidates.front().X_WH.linear()(2, 2), -std::cos(M_PI / 6));
}

TEST(AntipodalSampler, BoxOnlyTheFiftyMillimetreSidesFit) {
  const MeshW mesh = Box({-0.025, -0.045, 0.0}, {0.025, 0.045, 0.150});
  const GripperGeometry g;
  AntipodalOptions o;
  o.num_surface_samples = 600;
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
  ASSERT_GE(candidates.size(), 10u);
  ExpectValidCandidates(mesh, candidates, g, o);
  for (const auto& c : candidates) {
    EXPECT_NEAR(c.width_m, 0.050, 1e-9);
    EXPECT_NEAR(std::abs(c.X_WH.linear()(0, 1)), 1.0, 1e-9);  // closing along world x
    EXPECT_NEAR(c.antipodal_angle_rad, 0.0, 1e-9);
  }
}

TEST(AntipodalSampler, FlangedCylinderKeepsFingersOutOfTheFlange) {
  // A 60 mm body with a 90 mm flange at 80-90 mm: fingers may not pass through the flange.
  const MeshW mesh = testing::Merge(Cylinder(0.030, 0.100), testing::Frustum(0.045, 0.045, 0.080, 0.090, 48));
  const GripperGeometry g;
  AntipodalOptions o;
  o.num_surface_samples = 800;
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
  ASSERT_FALSE(candidates.empty());
  ExpectValidCandidates(mesh, candidates, g, o);
}

TEST(AntipodalSampler, FrictionConeRejectsTaperedPairs) {
  // A 10-degree taper: no line meets both sides with a normal closer than 10 degrees to it
  // (the horizontal one, found by the refinement step, is exactly 10 degrees off on both).
  const double taper = 10.0 * M_PI / 180.0;
  const double h = 0.100;
  const MeshW mesh = testing::Frustum(0.035, 0.035 - h * std::tan(taper), 0.0, h, 48);
  GripperGeometry g;
  AntipodalOptions o;
  o.friction_coefficient = 0.6;  // 31 degrees
  const auto wide_cone = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
  ASSERT_FALSE(wide_cone.empty());
  ExpectValidCandidates(mesh, wide_cone, g, o);
  int near_taper = 0;
  for (const auto& c : wide_cone) {
    EXPECT_GE(c.antipodal_angle_rad, taper - 0.01);
    near_taper += c.antipodal_angle_rad < taper + 0.01;
  }
  EXPECT_GT(near_taper, 0);
  o.friction_coefficient = 0.8 * std::tan(taper);  // 8 degrees
  EXPECT_TRUE(SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o).empty());
}

TEST(AntipodalSampler, TableClearanceHoldsForALowObject) {
  // A 60 mm puck 30 mm tall: side approaches would put the palm into the table.
  const MeshW mesh = Cylinder(0.030, 0.030);
  const GripperGeometry g;
  AntipodalOptions o;
  o.table_z_m = 0.0;
  o.table_clearance_m = 0.010;
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o);
  ASSERT_FALSE(candidates.empty());
  ExpectValidCandidates(mesh, candidates, g, o);
  // Raising the table to the puck's mid-height leaves nothing.
  o.table_z_m = 0.015;
  EXPECT_TRUE(SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), g, o).empty());
}

TEST(AntipodalSampler, PadOffsetReachesAnObjectLowerThanTheFingertips) {
  // 20 mm tall: with the TCP on the contact line the fingertips (15 mm past it) reach at most 5 mm,
  // below the 8 mm clearance; backed out 10 mm, the contacts sit toward the tips and the hand fits.
  const MeshW mesh = Box({-0.02, -0.02, 0.0}, {0.02, 0.02, 0.02});
  AntipodalOptions o;
  EXPECT_TRUE(SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), GripperGeometry{}, o).empty());
  o.max_pad_offset_m = 0.010;
  const auto c = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), GripperGeometry{}, o);
  ASSERT_FALSE(c.empty());
  for (const auto& g : c) {
    // The TCP sits behind the contact line, never past it, and by at most the offset.
    const Eigen::Vector3d mid = 0.5 * (g.p_contact1_W + g.p_contact2_W);
    const double back = (mid - g.X_WH.translation()).dot(g.X_WH.linear().col(2));
    EXPECT_GE(back, 0.005 - 1e-9);
    EXPECT_LE(back, 0.010 + 1e-9);
    EXPECT_GE(LowestCornerZ(GripperBoxes(GripperGeometry{}, g.width_m, 0.0), g.X_WH), o.table_clearance_m - 1e-9);
  }
  o.max_pad_offset_m = 0.02;
  std::string why;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("max_pad_offset_m"), std::string::npos);
}

TEST(AntipodalSampler, MinApproachUpRestrictsToDownwardApproaches) {
  const MeshW mesh = Cylinder(0.030, 0.120);
  AntipodalOptions o;
  o.min_approach_up = 0.7;
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), {}, o);
  ASSERT_FALSE(candidates.empty());
  ExpectValidCandidates(mesh, candidates, {}, o);
}

TEST(AntipodalSampler, WiderThanTheStrokeGivesNothing) {
  const MeshW mesh = Box({-0.06, -0.06, 0.0}, {0.06, 0.06, 0.12});
  EXPECT_TRUE(SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), {}, {}).empty());
  const MeshW drum = Cylinder(0.045, 0.150);
  EXPECT_TRUE(SampleAntipodalGrasps(drum, testing::VolumeCentroid(drum), {}, {}).empty());
}

TEST(AntipodalSampler, DeterministicForASeedAndDifferentForAnother) {
  const MeshW mesh = Box({-0.025, -0.045, 0.0}, {0.025, 0.045, 0.150});
  const Eigen::Vector3d com = testing::VolumeCentroid(mesh);
  AntipodalOptions o;
  o.seed = 11;
  const auto a = SampleAntipodalGrasps(mesh, com, {}, o);
  const auto b = SampleAntipodalGrasps(mesh, com, {}, o);
  ASSERT_FALSE(a.empty());
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_EQ(a[i].X_WH.matrix(), b[i].X_WH.matrix());
    EXPECT_EQ(a[i].score, b[i].score);
  }
  o.seed = 12;
  const auto c = SampleAntipodalGrasps(mesh, com, {}, o);
  ASSERT_FALSE(c.empty());
  bool differs = a.size() != c.size();
  for (size_t i = 0; !differs && i < a.size(); ++i) differs = !a[i].X_WH.isApprox(c[i].X_WH, 1e-12);
  EXPECT_TRUE(differs);
}

TEST(AntipodalSampler, CandidatesAreDeduplicatedAndCapped) {
  const MeshW mesh = Cylinder(0.030, 0.120);
  AntipodalOptions o;
  o.num_surface_samples = 1500;
  o.max_candidates = 40;
  const auto candidates = SampleAntipodalGrasps(mesh, testing::VolumeCentroid(mesh), {}, o);
  ASSERT_EQ(candidates.size(), 40u);
  for (size_t i = 0; i < candidates.size(); ++i) {
    for (size_t j = 0; j < i; ++j) {
      const double dist = (candidates[i].X_WH.translation() - candidates[j].X_WH.translation()).norm();
      const Eigen::Matrix3d Ri = candidates[i].X_WH.linear(), Rj = candidates[j].X_WH.linear();
      const Eigen::Matrix3d Rj_flip = Rj * Eigen::Vector3d(-1, -1, 1).asDiagonal();
      const double turn = std::min(Eigen::AngleAxisd(Ri.transpose() * Rj).angle(),
                                   Eigen::AngleAxisd(Ri.transpose() * Rj_flip).angle());
      EXPECT_TRUE(dist >= o.dedup_distance_m || turn >= o.dedup_angle_rad) << i << " vs " << j;
    }
  }
}

TEST(AntipodalSampler, ComTermPrefersGraspsNearTheCom) {
  // Same cylinder, COM moved to the top: the best candidate's centre follows it.
  const MeshW mesh = Cylinder(0.030, 0.150);
  AntipodalOptions o;
  const auto low = SampleAntipodalGrasps(mesh, {0, 0, 0.05}, {}, o);
  const auto high = SampleAntipodalGrasps(mesh, {0, 0, 0.13}, {}, o);
  ASSERT_FALSE(low.empty());
  ASSERT_FALSE(high.empty());
  EXPECT_LT(low.front().X_WH.translation().z(), high.front().X_WH.translation().z());
  EXPECT_NEAR(high.front().X_WH.translation().z(), 0.13, 0.02);
}

TEST(AntipodalSampler, BadInputThrows) {
  const MeshW mesh = Cylinder(0.030, 0.120);
  const Eigen::Vector3d com(0, 0, 0.06);
  AntipodalOptions o;
  o.num_surface_samples = 0;
  EXPECT_THROW(SampleAntipodalGrasps(mesh, com, {}, o), twinpick::InputError);
  o = {};
  o.friction_coefficient = -1.0;
  EXPECT_THROW(SampleAntipodalGrasps(mesh, com, {}, o), twinpick::InputError);
  GripperGeometry g;
  g.max_width_m = 0.001;  // below min_width
  EXPECT_THROW(SampleAntipodalGrasps(mesh, com, g, {}), twinpick::InputError);
  MeshW broken = mesh;
  broken.faces[3][1] = static_cast<int>(broken.vertices_W.size());
  EXPECT_THROW(SampleAntipodalGrasps(broken, com, {}, {}), twinpick::InputError);
  EXPECT_THROW(SampleAntipodalGrasps(MeshW{}, com, {}, {}), twinpick::InputError);
  EXPECT_THROW(SampleAntipodalGrasps(mesh, Eigen::Vector3d(NAN, 0, 0), {}, {}), twinpick::InputError);
  std::string why;
  o = {};
  o.approach_angles = 0;
  EXPECT_FALSE(o.IsValid(&why));
  EXPECT_NE(why.find("approach_angles"), std::string::npos);
}

}  // namespace
}  // namespace twinpick::planner::grasp
