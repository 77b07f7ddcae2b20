// The diffusion planner: the QP path with a fixed twist field toward a known good grasp (place
// target modes, the validness mask and its ablation), and the interface contract with untrained
// networks.
#include "planner/pickplace/diffusion_planner.h"

#include <cmath>


#include <gtest/gtest.h>

#include "known_grasp.h"
#include "planner/learning/diffusion_process.h"
#include "planner/learning/grasp_networks.h"
#include "planner/pickplace/place_targets.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

using testing::FindKnownGrasp;
using testing::KnownGrasp;
using testing::SceneFixture;

double Yaw(const Eigen::Isometry3d& X) { return std::atan2(X.linear()(1, 0), X.linear()(0, 0)); }
double AngleDiff(double a, double b) { return std::abs(std::remainder(a - b, 2.0 * 3.14159265358979)); }

class DiffusionPlannerTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixture_ = testing::MakeSceneFixture(1, 3).release();
    const auto g = FindKnownGrasp(*fixture_);
    ASSERT_TRUE(g.has_value()) << "no known good grasp on the test scene";
    grasp_ = new KnownGrasp(*g);
    volumes_ = new learning::DetectorVolumes(testing::VolumesAround(fixture_->perception, *grasp_, 0.95, 25.0, 2.5));
    world_ = new PlanningWorld(BuildPlanningWorld(testing::SceneRequest(*fixture_)));
  }
  static void TearDownTestSuite() {
    delete world_;
    delete volumes_;
    delete grasp_;
    delete fixture_;
  }

  PickPlaceRequest Request() const {
    PickPlaceRequest r = testing::SceneRequest(*fixture_);
    r.volumes = volumes_;
    const Eigen::Isometry3d X_g = grasp_->X_WH;
    r.twist_field = [X_g](const std::vector<Eigen::Isometry3d>& X, int k) { return testing::TwistsToward(X_g, X, k); };
    r.options.batch = 2;
    r.options.denoising_steps = learning::kDiffusionSteps;  // the field's fixed gain is per step of all 100
    r.options.ablations.bin_conditioning = false;  // one pass: the field ignores bins
    return r;
  }
  Eigen::Isometry3d UprightReference() const {
    return UprightPlacePose(world_->X_WO_pick, world_->upright_axis_O, world_->place_target_W_m, 0.005);
  }

  static SceneFixture* fixture_;
  static KnownGrasp* grasp_;
  static learning::DetectorVolumes* volumes_;
  static PlanningWorld* world_;
};
SceneFixture* DiffusionPlannerTest::fixture_ = nullptr;
KnownGrasp* DiffusionPlannerTest::grasp_ = nullptr;
learning::DetectorVolumes* DiffusionPlannerTest::volumes_ = nullptr;
PlanningWorld* DiffusionPlannerTest::world_ = nullptr;

TEST_F(DiffusionPlannerTest, TwistFieldReachesTheKnownGraspAndPlansAnyYaw) {
  const PickPlaceResult r = DiffusionPlanner().Plan(Request());
  ASSERT_TRUE(r.ok) << ToString(r.failure) << ": " << r.message;
  EXPECT_EQ(r.failure, FailureClass::kNone);
  EXPECT_FALSE(r.plan.empty());
  EXPECT_EQ(r.candidates, 2);
  EXPECT_GE(r.survivors, 1);
  EXPECT_GE(r.pick_trajectory_solves, 1);
  EXPECT_LT((r.chosen.X_WH_pick.translation() - grasp_->X_WH.translation()).norm(), 0.005);
  EXPECT_GT(r.chosen.validness, 0.5);
  EXPECT_NEAR(r.chosen.grs_N, 25.0, 1e-6);
  // The known grasp holds the observed target between its pads and out of its fingers' way.
  EXPECT_TRUE(r.chosen.hand_region.passed) << r.message;
  EXPECT_GE(r.chosen.hand_region.region_points, 3);
  EXPECT_NE(r.message.find("hand region"), std::string::npos) << r.message;
  // Upright at the place target; the couplings hold.
  const Eigen::Isometry3d ref = UprightReference();
  EXPECT_LT((r.chosen.configs.X_WO_place.translation() - ref.translation()).norm(), 2e-3);
  const Eigen::Vector3d up = r.chosen.configs.X_WO_place.linear() * world_->upright_axis_O;
  EXPECT_GT(up.z(), std::cos(0.02));
  EXPECT_LT(r.chosen.configs.hand_object_mismatch, 1e-3);
  for (const char* stage : {"world_model", "detect", "initial_configurations", "denoising", "polish", "selection",
                            "motion", "total"})
    EXPECT_TRUE(r.timings_s.count(stage)) << stage;
  std::cout << "any-yaw: yaw " << Yaw(r.chosen.configs.X_WO_place) << " vs reference " << Yaw(ref) << ", total "
            << r.timings_s.at("total") << " s\n";
  for (const auto& [k, v] : r.timings_s) std::cout << "  " << k << " " << v << "\n";
}

TEST_F(DiffusionPlannerTest, AShorterReverseProcessStepsThroughTheWholeSchedule) {
  // denoising_steps = 25: each candidate asks for the twist at k = 100, 96, ..., 4 (ReverseSchedule),
  // not at k = 25 .. 1, and a field of the network's form (the step's share 1 - s_{k-4} / s_k of the
  // displacement to the pre-grasp, then to the grasp) still ends on the known grasp.
  PickPlaceRequest r = Request();
  r.options.denoising_steps = 25;
  r.options.threads = 1;  // the candidates one after the other: the calls in schedule order
  const Eigen::Isometry3d X_g = grasp_->X_WH;
  std::vector<int> k_asked;
  r.twist_field = [&](const std::vector<Eigen::Isometry3d>& X, int k) {
    k_asked.push_back(k);
    const double share = 1.0 - static_cast<double>(std::max(0, k - 4)) / k;
    std::vector<learning::Vector6d> V = testing::TwistsToward(X_g, X, k);  // 0.2 x the displacement
    for (learning::Vector6d& v : V) v *= share / 0.2;
    return V;
  };
  const PickPlaceResult res = DiffusionPlanner().Plan(r);
  ASSERT_EQ(k_asked.size(), static_cast<size_t>(25 * r.options.batch));
  const std::vector<int> schedule = learning::ReverseSchedule(25);
  EXPECT_EQ(std::vector<int>(k_asked.begin(), k_asked.begin() + 25), schedule);
  EXPECT_EQ(schedule.front(), 100);
  EXPECT_EQ(schedule.back(), 4);
  ASSERT_TRUE(res.ok) << ToString(res.failure) << ": " << res.message;
  EXPECT_LT((res.chosen.X_WH_pick.translation() - grasp_->X_WH.translation()).norm(), 0.01);
  r.options.denoising_steps = 0;
  EXPECT_THROW(DiffusionPlanner().Plan(r), twinpick::InputError);
}

TEST_F(DiffusionPlannerTest, SinglePoseKeepsTheGivenYawAndAnyYawFreesIt) {
  // A single pose turned 0.5 rad from the reference yaw: the solved place is exactly that pose.
  PickPlaceRequest single = Request();
  Eigen::Isometry3d X_target = UprightReference();
  X_target.linear() = Eigen::AngleAxisd(0.5, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X_target.linear();
  single.options.place.kind = PlaceTargetKind::kSinglePose;
  single.options.place.X_WO_place = X_target;
  single.options.place.use_X_WO_place = true;
  const PickPlaceResult rs = DiffusionPlanner().Plan(single);
  ASSERT_TRUE(rs.ok) << ToString(rs.failure) << ": " << rs.message;
  const Eigen::Isometry3d& Xs = rs.chosen.configs.X_WO_place;
  EXPECT_LT((Xs.translation() - X_target.translation()).norm(), 2e-3);
  EXPECT_LT(Eigen::AngleAxisd(Xs.linear().transpose() * X_target.linear()).angle(), 0.02);
  // Any yaw: upright at the target, the yaw left to the QP (it keeps the carried yaw, not the target's).
  PickPlaceRequest any = Request();
  const PickPlaceResult ra = DiffusionPlanner().Plan(any);
  ASSERT_TRUE(ra.ok) << ToString(ra.failure) << ": " << ra.message;
  const Eigen::Isometry3d& Xa = ra.chosen.configs.X_WO_place;
  EXPECT_LT((Xa.translation() - X_target.translation()).norm(), 2e-3);
  EXPECT_GT(AngleDiff(Yaw(Xa), Yaw(X_target)), 0.05) << "any-yaw ended at the single pose's yaw";
}

TEST_F(DiffusionPlannerTest, RegionKeepsTheObjectInsideTheBounds) {
  PickPlaceRequest r = Request();
  r.options.place.kind = PlaceTargetKind::kRegion;
  r.options.place.region_half_extent_m = Eigen::Vector2d(0.03, 0.02);
  const PickPlaceResult res = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(res.ok) << ToString(res.failure) << ": " << res.message;
  const Eigen::Vector3d d = res.chosen.configs.X_WO_place.translation() - UprightReference().translation();
  EXPECT_LE(std::abs(d.x()), 0.03 + 1e-3);
  EXPECT_LE(std::abs(d.y()), 0.02 + 1e-3);
  EXPECT_LT(std::abs(d.z()), 2e-3);
  const Eigen::Vector3d up = res.chosen.configs.X_WO_place.linear() * world_->upright_axis_O;
  EXPECT_GT(up.z(), std::cos(0.02));
  std::cout << "region offset " << d.transpose() << "\n";
}

TEST_F(DiffusionPlannerTest, DiscreteSetPicksOneOfTheGivenPoses) {
  PickPlaceRequest r = Request();
  r.options.place.kind = PlaceTargetKind::kDiscretePoses;
  for (double yaw : {0.7, -0.9}) {
    Eigen::Isometry3d X = UprightReference();
    X.linear() = Eigen::AngleAxisd(yaw, Eigen::Vector3d::UnitZ()).toRotationMatrix() * X.linear();
    r.options.place.discrete_X_WO.push_back(X);
  }
  const PickPlaceResult res = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(res.ok) << ToString(res.failure) << ": " << res.message;
  ASSERT_GE(res.chosen.place_index, 0);
  ASSERT_LT(res.chosen.place_index, 2);
  const Eigen::Isometry3d& given = r.options.place.discrete_X_WO[res.chosen.place_index];
  const Eigen::Isometry3d& X = res.chosen.configs.X_WO_place;
  EXPECT_LT((X.translation() - given.translation()).norm(), 2e-3);
  EXPECT_LT(Eigen::AngleAxisd(X.linear().transpose() * given.linear()).angle(), 0.02);
}

TEST_F(DiffusionPlannerTest, ValidnessMaskDropsCandidatesOutsideValidVoxelsUnlessAblated) {
  // Volumes valid only around a point 10 cm away from where the field drives the hand.
  KnownGrasp elsewhere = *grasp_;
  elsewhere.X_WH.translation() += Eigen::Vector3d(0.0, 0.0, 0.10);
  const learning::DetectorVolumes off = testing::VolumesAround(fixture_->perception, elsewhere, 0.95, 25.0, 2.0);
  PickPlaceRequest r = Request();
  r.volumes = &off;
  const PickPlaceResult masked = DiffusionPlanner().Plan(r);
  EXPECT_FALSE(masked.ok);
  EXPECT_EQ(masked.failure, FailureClass::kInvalidGrasp) << masked.message;
  EXPECT_EQ(masked.survivors, 0);
  EXPECT_EQ(masked.pick_trajectory_solves, 0);
  r.options.ablations.validness_mask = false;
  const PickPlaceResult unmasked = DiffusionPlanner().Plan(r);
  EXPECT_TRUE(unmasked.ok) << ToString(unmasked.failure) << ": " << unmasked.message;
}

TEST_F(DiffusionPlannerTest, GrsBinsFallBackFromTheHighestBin) {
  // A field that only converges for bin 0 (others drive the hand away): the planner tries 2, 1, 0.
  PickPlaceRequest r = Request();
  r.options.ablations.bin_conditioning = true;
  std::vector<int> bins_seen;
  const Eigen::Isometry3d X_g = grasp_->X_WH;
  // The field cannot see the bin; the networks can. Use untrained networks' bins via call order:
  // each bin is one reverse process of K calls per candidate.
  int calls = 0;
  r.twist_field = [&](const std::vector<Eigen::Isometry3d>& X, int k) {
    const int pass = calls++ / (r.options.denoising_steps * r.options.batch);
    if (pass < 2) {  // bins 2 and 1: hold still far above the table (no valid voxel there)
      return std::vector<learning::Vector6d>(X.size(), learning::Vector6d::Zero());
    }
    return testing::TwistsToward(X_g, X, k);
  };
  const PickPlaceResult res = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(res.ok) << ToString(res.failure) << ": " << res.message;
  EXPECT_EQ(res.grs_bin_used, 0);
  EXPECT_EQ(res.candidates, 3 * r.options.batch);
}

TEST_F(DiffusionPlannerTest, SurvivorsThatFailTheHandRegionCheckWaitForTheLastBin) {
  // Bins 2 and 1 converge 6 cm back along the approach from the known grasp (the pads close on
  // air: the check fails, the voxel is valid), bin 0 onto the known grasp.
  PickPlaceRequest r = Request();
  r.options.ablations.bin_conditioning = true;
  const learning::DetectorVolumes wide_valid = testing::VolumesAround(fixture_->perception, *grasp_, 0.95, 25.0, 12.0);
  r.volumes = &wide_valid;
  const Eigen::Isometry3d X_g = grasp_->X_WH;
  Eigen::Isometry3d X_raised = X_g;
  X_raised.translation() -= 0.06 * X_g.linear().col(2);
  int calls = 0;
  r.twist_field = [&](const std::vector<Eigen::Isometry3d>& X, int k) {
    const int pass = calls++ / (r.options.denoising_steps * r.options.batch);
    return testing::TwistsToward(pass < 2 ? X_raised : X_g, X, k);
  };
  const PickPlaceResult deferred = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(deferred.ok) << ToString(deferred.failure) << ": " << deferred.message;
  EXPECT_EQ(deferred.grs_bin_used, 0);
  EXPECT_TRUE(deferred.chosen.hand_region.passed) << deferred.message;
  // Without the deferral bin 2 executes its survivor that closes on air.
  r.options.ablations.hand_region_defer = false;
  calls = 0;
  const PickPlaceResult at_once = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(at_once.ok) << ToString(at_once.failure) << ": " << at_once.message;
  EXPECT_EQ(at_once.grs_bin_used, 2);
  EXPECT_FALSE(at_once.chosen.hand_region.passed) << at_once.message;
  EXPECT_NE(at_once.message.find("(check failed)"), std::string::npos) << at_once.message;
  // Deferred, not dropped: when bins 1 and 0 give nothing (they end 30 cm above the grasp,
  // outside the detector's cube), bin 2's survivor is tried after the last bin.
  r.options.ablations.hand_region_defer = true;
  calls = 0;
  Eigen::Isometry3d X_away = X_g;
  X_away.translation().z() += 0.30;
  r.twist_field = [&](const std::vector<Eigen::Isometry3d>& X, int k) {
    const int pass = calls++ / (r.options.denoising_steps * r.options.batch);
    return testing::TwistsToward(pass >= 1 ? X_away : X_raised, X, k);
  };
  const PickPlaceResult late = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(late.ok) << ToString(late.failure) << ": " << late.message;
  EXPECT_EQ(late.grs_bin_used, 2);
  EXPECT_EQ(late.candidates, 3 * r.options.batch);
  EXPECT_FALSE(late.chosen.hand_region.passed) << late.message;
}

TEST_F(DiffusionPlannerTest, SamePlanWhateverTheThreadCount) {
  // The networks' reverse process with noise, every candidate on its own generator: 1, 2 and 3
  // threads give the same candidates, counts and plan (issue 13).
  const auto nets = learning::GraspNetworks::CreateUntrained(3);
  PickPlaceRequest r = testing::SceneRequest(*fixture_);
  r.networks = nets.get();
  r.volumes = volumes_;
  r.options.denoising_steps = 30;
  r.options.ablations.validness_mask = false;  // let the untrained samples reach the motion stage
  std::vector<PickPlaceResult> results;
  for (const int threads : {1, 2, 3}) {
    r.options.threads = threads;
    results.push_back(DiffusionPlanner().Plan(r));
  }
  for (size_t t = 1; t < results.size(); ++t) {
    EXPECT_EQ(results[t].ok, results[0].ok);
    EXPECT_EQ(results[t].message, results[0].message);
    EXPECT_EQ(results[t].candidates, results[0].candidates);
    EXPECT_EQ(results[t].survivors, results[0].survivors);
    EXPECT_EQ(results[t].denoising_qp_solves, results[0].denoising_qp_solves);
    EXPECT_EQ(results[t].chosen.X_WH_pick.matrix(), results[0].chosen.X_WH_pick.matrix());
    ASSERT_EQ(results[t].plan.size(), results[0].plan.size());
    for (size_t i = 0; i < results[0].plan.size(); ++i)
      ASSERT_EQ(results[t].plan[i].q_rad, results[0].plan[i].q_rad) << "knot " << i << ", run " << t;
  }
  EXPECT_GT(results[0].denoising_qp_solves, 0);
  // The detector from the frame: its heads run beside the first bin's candidates (2 threads) or
  // before them (1 thread); the same plan either way.
  r.volumes = nullptr;
  std::vector<PickPlaceResult> detected;
  for (const int threads : {1, 2}) {
    r.options.threads = threads;
    detected.push_back(DiffusionPlanner().Plan(r));
    EXPECT_GT(detected.back().timings_s.at("detect_heads"), 0.0) << threads << " threads";
  }
  EXPECT_EQ(detected[1].ok, detected[0].ok);
  EXPECT_EQ(detected[1].message, detected[0].message);
  EXPECT_EQ(detected[1].survivors, detected[0].survivors);
  EXPECT_EQ(detected[1].denoising_qp_solves, detected[0].denoising_qp_solves);
  EXPECT_EQ(detected[1].chosen.X_WH_pick.matrix(), detected[0].chosen.X_WH_pick.matrix());
  EXPECT_EQ(detected[1].chosen.validness, detected[0].chosen.validness);
  r.options.threads = -1;
  EXPECT_THROW(DiffusionPlanner().Plan(r), twinpick::InputError);
}

}  // namespace
}  // namespace twinpick::planner::pickplace
