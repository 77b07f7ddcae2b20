// The shared interface with untrained networks (GraspNetworks::CreateUntrained): whatever the
// networks say, a result is well formed: ok with a plan, or a classified failure with a message;
// stage timings filled; counts consistent. And bad requests throw InputError.
#include <algorithm>
#include <limits>
#include <gtest/gtest.h>

#include "pickplace_fixture.h"
#include "planner/learning/grasp_networks.h"
#include "planner/pickplace/pick_place_planner.h"
#include "common/input_error.h"

namespace twinpick::planner::pickplace {
namespace {

class PlannerContractTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    fixture_ = testing::MakeSceneFixture(1, 5).release();
    networks_ = learning::GraspNetworks::CreateUntrained(7).release();
  }
  static void TearDownTestSuite() {
    delete networks_;
    delete fixture_;
  }
  PickPlaceRequest Request() const {
    PickPlaceRequest r = testing::SceneRequest(*fixture_);
    r.networks = networks_;
    r.options.batch = 4;
    r.options.denoising_steps = 20;
    return r;
  }
  static void ExpectWellFormed(const PickPlaceResult& r, const std::vector<std::string>& stages) {
    if (r.ok) {
      EXPECT_EQ(r.failure, FailureClass::kNone);
      EXPECT_FALSE(r.plan.empty());
      EXPECT_TRUE(r.chosen.configs.ok);
    } else {
      EXPECT_NE(r.failure, FailureClass::kNone);
      EXPECT_TRUE(r.plan.empty());
    }
    EXPECT_FALSE(r.message.empty());
    EXPECT_LE(r.survivors, r.candidates);
    EXPECT_GE(r.pick_trajectory_solves, 0);
    EXPECT_LE(r.trajectory_ik_s, r.timings_s.at("total") + 1e-9);
    for (const auto& s : stages) {
      ASSERT_TRUE(r.timings_s.count(s)) << s;
      EXPECT_GE(r.timings_s.at(s), 0.0) << s;
      EXPECT_LE(r.timings_s.at(s), r.timings_s.at("total") + 1e-9) << s;
    }
  }
  static testing::SceneFixture* fixture_;
  static learning::GraspNetworks* networks_;
};
testing::SceneFixture* PlannerContractTest::fixture_ = nullptr;
learning::GraspNetworks* PlannerContractTest::networks_ = nullptr;

TEST_F(PlannerContractTest, DiffusionWithUntrainedNetworksIsWellFormed) {
  const auto planner = MakePickPlacePlanner("diffusion");
  EXPECT_EQ(planner->name(), "diffusion");
  const PickPlaceResult r = planner->Plan(Request());
  ExpectWellFormed(r, {"world_model", "detect", "initial_configurations", "denoising", "polish", "selection", "total"});
  // Without a plan every bin ran its batch; with one, at least the first.
  if (!r.ok) EXPECT_EQ(r.candidates, 3 * 4);
  else EXPECT_GE(r.candidates, 4);
  std::cout << "untrained diffusion: " << (r.ok ? "ok" : ToString(r.failure)) << " - " << r.message << "\n";
}

TEST_F(PlannerContractTest, DiffusionAblationsRunOnePassWithoutBins) {
  PickPlaceRequest req = Request();
  req.options.ablations = {false, false, false};
  const PickPlaceResult r = MakePickPlacePlanner("diffusion")->Plan(req);
  ExpectWellFormed(r, {"denoising", "total"});
  if (!r.ok) {
    EXPECT_EQ(r.candidates, 4);
  }
  // No validness mask: every converged candidate survives, so "invalid grasp" cannot occur.
  EXPECT_NE(r.failure, FailureClass::kInvalidGrasp);
}

TEST_F(PlannerContractTest, BaselineWithUntrainedNetworksIsWellFormed) {
  PickPlaceRequest req = Request();
  req.options.baseline_max_grasps = 4;
  const PickPlaceResult r = MakePickPlacePlanner("baseline")->Plan(req);
  ExpectWellFormed(r, {"world_model", "detect", "ff_detection", "total"});
  std::cout << "untrained baseline: " << (r.ok ? "ok" : ToString(r.failure)) << " - " << r.message << "\n";
}

TEST_F(PlannerContractTest, BadRequestsThrowInputError) {
  // Each malformed sensors-only request is an InputError naming the field (issue 10).
  const auto expect_field = [](const PickPlaceRequest& bad, const std::string& field) {
    for (const char* planner : {"diffusion", "baseline"}) {
      try {
        MakePickPlacePlanner(planner)->Plan(bad);
        ADD_FAILURE() << planner << ": no error for a bad " << field;
      } catch (const twinpick::InputError& e) {
        EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
      }
    }
  };
  PickPlaceRequest req = Request();
  req.cell = nullptr;
  expect_field(req, "cell");
  req = Request();
  req.frames.clear();
  expect_field(req, "frames");
  req = Request();
  std::fill(req.frames[0].mask.begin(), req.frames[0].mask.end(), 0);  // no target pixel
  expect_field(req, "frames[0].mask");
  req = Request();
  req.frames[0].mask.pop_back();  // mask does not match the image
  expect_field(req, "frames[0]");
  req = Request();
  req.frames[0].width_px += 1;  // depth of the wrong size for its intrinsics
  expect_field(req, "frames[0]");
  req = Request();
  req.frames[0].depth_m[42] = std::numeric_limits<float>::quiet_NaN();
  expect_field(req, "frames[0]");
  req = Request();
  req.target.X_WO.translation() += Eigen::Vector3d(1.0, 0.0, 0.0);  // outside the pick region
  expect_field(req, "target.X_WO");
  // The same two target problems are told without throwing (the evaluation's trial without a plan).
  EXPECT_EQ(SeenTargetProblem(req).field, "target.X_WO");
  EXPECT_NE(SeenTargetProblem(req).message.find("outside the pick region"), std::string::npos);
  std::fill(req.frames[0].mask.begin(), req.frames[0].mask.end(), 0);
  EXPECT_EQ(SeenTargetProblem(req).field, "frames[0].mask");
  EXPECT_TRUE(SeenTargetProblem(Request()).field.empty()) << SeenTargetProblem(Request()).message;
  req = Request();
  req.options.batch = 0;
  EXPECT_THROW(MakePickPlacePlanner("diffusion")->Plan(req), twinpick::InputError);
  req = Request();
  req.options.place.kind = PlaceTargetKind::kDiscretePoses;  // no poses given
  EXPECT_THROW(MakePickPlacePlanner("diffusion")->Plan(req), twinpick::InputError);
  EXPECT_THROW(MakePickPlacePlanner("nope"), twinpick::InputError);
  EXPECT_THROW(ParsePlaceTargetKind("sideways"), twinpick::InputError);
  EXPECT_EQ(ParsePlaceTargetKind("region"), PlaceTargetKind::kRegion);
}

TEST_F(PlannerContractTest, VolumesFollowTheObservedTargetWhenTheEstimateOriginIsFarFromIt) {
  // The estimate's origin as given: the cube is centred on it (as in training).
  PickPlaceRequest req = Request();
  const perception::PerceptionInput centred = RequestPerception(req);
  const Eigen::Vector3d origin_as_given = perception::CubeOriginForTarget(req.target.X_WO.translation(),
                                                                          req.cell->table_top_z_m);
  EXPECT_TRUE(centred.scene.origin_W_m.isApprox(origin_as_given, 1e-9));
  // An object whose frame origin lies 6 cm beside it (a scanned mesh): the cube follows the
  // observed object, so it lands within 2 cm of where the true origin put it.
  req.target.X_WO.translation() += Eigen::Vector3d(0.06, 0.0, 0.0);
  const perception::PerceptionInput moved = RequestPerception(req);
  EXPECT_LT((moved.scene.origin_W_m - origin_as_given).head<2>().norm(), kVolumeRecentre_m);
  EXPECT_EQ(moved.target_cloud_W_m.size(), centred.target_cloud_W_m.size());
}

}  // namespace
}  // namespace twinpick::planner::pickplace
