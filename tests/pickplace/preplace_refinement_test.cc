// Pre-place refinement: the in-hand pose estimate recovers a known X_HO offset from a rack-camera
// depth image (ray-cast with MuJoCo), and the place is re-solved for a new X_HO with the pick kept.
#include "planner/pickplace/preplace_refinement.h"

#include <gtest/gtest.h>

#include <random>

#include "known_grasp.h"
#include "planner/grasp/body_mesh.h"
#include "planner/pickplace/planning_world.h"
#include "planner/pickplace/diffusion_planner.h"

namespace twinpick::planner::pickplace {
namespace {

Eigen::Isometry3d Offset(const Eigen::Vector3d& p_m, const Eigen::Vector3d& axis, double angle_rad) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.linear() = Eigen::AngleAxisd(angle_rad, axis.normalized()).toRotationMatrix();
  X.translation() = p_m;
  return X;
}
double Angle(const Eigen::Matrix3d& R) { return Eigen::AngleAxisd(R).angle(); }

Eigen::Isometry3d BodyPose(const mjData& d, int body) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  X.translation() = Eigen::Vector3d(d.xpos[3 * body], d.xpos[3 * body + 1], d.xpos[3 * body + 2]);
  X.linear() = Eigen::Quaterniond(d.xquat[4 * body], d.xquat[4 * body + 1], d.xquat[4 * body + 2], d.xquat[4 * body + 3])
                   .toRotationMatrix();
  return X;
}

// Surface points of body `body`'s mesh geoms in the body frame (area-weighted, deterministic):
// the ICP test's exact model (the planners register against the perceived shape instead).
std::vector<Eigen::Vector3d> BodySurfacePoints_O(const mjModel& m, const mjData& d, int body, int count,
                                                 std::uint64_t seed = 1) {
  const grasp::MeshW mesh = grasp::BodyMeshW(m, d, body);
  const Eigen::Isometry3d X_OW = BodyPose(d, body).inverse();
  std::vector<double> cumulative;
  double total = 0.0;
  for (const Eigen::Vector3i& f : mesh.faces) {
    const Eigen::Vector3d &a = mesh.vertices_W[f[0]], &b = mesh.vertices_W[f[1]], &c = mesh.vertices_W[f[2]];
    total += 0.5 * (b - a).cross(c - a).norm();
    cumulative.push_back(total);
  }
  std::vector<Eigen::Vector3d> points;
  if (mesh.faces.empty() || !(total > 0.0)) return points;
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0.0, 1.0);
  for (int i = 0; i < count; ++i) {
    const size_t fi = std::min(mesh.faces.size() - 1, static_cast<size_t>(std::lower_bound(cumulative.begin(),
                                                                                            cumulative.end(), u(rng) * total) -
                                                                           cumulative.begin()));
    const Eigen::Vector3i& f = mesh.faces[fi];
    double r1 = u(rng), r2 = u(rng);
    if (r1 + r2 > 1.0) {
      r1 = 1.0 - r1;
      r2 = 1.0 - r2;
    }
    const Eigen::Vector3d p = mesh.vertices_W[f[0]] + r1 * (mesh.vertices_W[f[1]] - mesh.vertices_W[f[0]]) +
                              r2 * (mesh.vertices_W[f[2]] - mesh.vertices_W[f[0]]);
    points.push_back(X_OW * p);
  }
  return points;
}


TEST(InHandEstimate, RecoversAKnownOffsetOfTheObjectInTheHand) {
  // One box on the table, moved in front of the rack camera to where the hand would carry it.
  const twin::ObjectCatalog catalog = twin::LoadObjectCatalog(twin::AssetsDir() + "/objects/catalog.json");
  twin::Scene scene = twin::GenerateScene(1, 2, catalog, twin::MjcfDir());
  twin::SceneObject box;
  for (const auto& d : catalog.eval)
    if (d.category == "box") box.descriptor = d;
  ASSERT_FALSE(box.descriptor.name.empty()) << "no box in the eval catalog";
  box.p_WO_m = Eigen::Vector3d(0.5, 0.15, 0.0);
  scene.objects = {box};
  scene.target_object = 0;
  const twin::ModelPtr model = twin::LoadSceneModel(scene, twin::MjcfDir());
  const twin::CellIndex idx = twin::CellIndex::Resolve(*model);
  twin::DataPtr data = twin::MakeData(*model);
  twin::SetReadyPose(*model, *data, idx);
  const int body = idx.object_bodies[0];
  mj_forward(model.get(), data.get());
  const std::vector<Eigen::Vector3d> model_points = BodySurfacePoints_O(*model, *data, body, 3000);
  ASSERT_GE(model_points.size(), 3000u);

  // True and nominal in-hand poses; the hand pose follows from the true one.
  const int view = mj_name2id(model.get(), mjOBJ_BODY, "rack_view_target");
  ASSERT_GE(view, 0);
  Eigen::Isometry3d X_WO_true = Offset(Eigen::Vector3d(data->xpos[3 * view], data->xpos[3 * view + 1],
                                                       data->xpos[3 * view + 2]),
                                       Eigen::Vector3d(0.3, 0.2, 1.0), 0.6);
  const Eigen::Isometry3d X_HO_nominal = Offset(Eigen::Vector3d(0.0, 0.0, 0.04), Eigen::Vector3d::UnitX(), 3.14159265);
  const Eigen::Isometry3d X_HO_true =
      X_HO_nominal * Offset(Eigen::Vector3d(0.012, -0.008, 0.010), Eigen::Vector3d(1.0, 0.5, 0.0), 0.07);
  const Eigen::Isometry3d X_WH = X_WO_true * X_HO_true.inverse();
  const int qadr = model->jnt_qposadr[model->body_jntadr[body]];
  const Eigen::Quaterniond q(X_WO_true.linear());
  for (int i = 0; i < 3; ++i) data->qpos[qadr + i] = X_WO_true.translation()[i];
  data->qpos[qadr + 3] = q.w();
  data->qpos[qadr + 4] = q.x();
  data->qpos[qadr + 5] = q.y();
  data->qpos[qadr + 6] = q.z();
  mj_forward(model.get(), data.get());
  const perception::DepthImage image = testing::RayCastDepth(*model, *data, idx, "cam_rack", 320, 240);

  const InHandEstimate est = EstimateObjectInHand(image, 1, model_points, X_WH, X_HO_nominal);
  ASSERT_TRUE(est.ok) << est.message;
  const double nominal_error = (X_HO_nominal.translation() - X_HO_true.translation()).norm();
  const double error = (est.X_HO.translation() - X_HO_true.translation()).norm();
  EXPECT_GT(nominal_error, 0.015);
  EXPECT_LT(error, 0.003) << est.message;
  EXPECT_LT(Angle(est.X_HO.linear().transpose() * X_HO_true.linear()), 0.035) << est.message;
  EXPECT_GT(est.observed_points, 100);
  std::cout << est.message << "; error " << error * 1000.0 << " mm (nominal " << nominal_error * 1000.0 << " mm)\n";
}

TEST(InHandEstimate, TooFewPointsIsAFailureNotAnException) {
  perception::DepthImage image;
  image.width_px = 4;
  image.height_px = 4;
  image.fx_px = image.fy_px = 10.0;
  image.depth_m.assign(16, 0.5f);
  image.mask.assign(16, 0);
  const InHandEstimate est = EstimateObjectInHand(image, 1, {Eigen::Vector3d::Zero()}, Eigen::Isometry3d::Identity(),
                                                  Eigen::Isometry3d::Identity());
  EXPECT_FALSE(est.ok);
  EXPECT_FALSE(est.message.empty());
}

TEST(RefinePlace, ResolvesThePlaceForANewInHandPoseWithThePickKept) {
  const auto f = testing::MakeSceneFixture(1, 3);
  const auto g = testing::FindKnownGrasp(*f);
  ASSERT_TRUE(g.has_value());
  const learning::DetectorVolumes volumes = testing::VolumesAround(f->perception, *g, 0.95, 25.0, 2.5);
  PickPlaceRequest r = testing::SceneRequest(*f);
  r.volumes = &volumes;
  const Eigen::Isometry3d X_g = g->X_WH;
  r.twist_field = [X_g](const std::vector<Eigen::Isometry3d>& X, int k) { return testing::TwistsToward(X_g, X, k); };
  r.options.batch = 2;
  r.options.denoising_steps = learning::kDiffusionSteps;  // the field's fixed gain is per step of all 100
  r.options.ablations.bin_conditioning = false;
  const PickPlaceResult plan = DiffusionPlanner().Plan(r);
  ASSERT_TRUE(plan.ok) << plan.message;

  const auto world = BuildPlanningWorld(r);
  const auto& q = plan.chosen.configs.q_rad;
  const Eigen::Isometry3d X_HO_plan = world.kin->TcpPose(q[0]).inverse() * world.X_WO_pick;
  const Eigen::Isometry3d X_HO_new = X_HO_plan * Offset(Eigen::Vector3d(0.0, 0.01, 0.008), Eigen::Vector3d::UnitZ(), 0.1);
  const kinematics::Vector7d q_now = q[2];  // at the pick entry height, holding the object
  const PreplaceResult ref = RefinePlace(r, plan.chosen.configs, q_now, X_HO_new);
  ASSERT_TRUE(ref.ok) << ToString(ref.failure) << ": " << ref.message;
  for (int k = 0; k < 3; ++k) EXPECT_TRUE(ref.configs.q_rad[k].isApprox(q[k]));
  // The new place holds the new in-hand pose, upright at the place target.
  const Eigen::Isometry3d X_WH_place = world.kin->TcpPose(ref.configs.q_rad[3]);
  const Eigen::Isometry3d X_WO_place = X_WH_place * X_HO_new;
  EXPECT_LT((X_WO_place.translation() - ref.configs.X_WO_place.translation()).norm(), 1e-3);
  const Eigen::Isometry3d ref_pose = UprightPlacePose(world.X_WO_pick, world.upright_axis_O, world.place_target_W_m, 0.005);
  EXPECT_LT((X_WO_place.translation() - ref_pose.translation()).norm(), 2e-3);
  EXPECT_GT((X_WO_place.linear() * world.upright_axis_O).z(), std::cos(0.02));
  EXPECT_GT((X_WH_place.translation() - plan.chosen.configs.X_WH_place.translation()).norm(), 0.005);
  // The trajectory starts where the arm is, carries the object closed, and releases it.
  ASSERT_FALSE(ref.place_trajectory.empty());
  for (int j = 0; j < 7; ++j) EXPECT_NEAR(ref.place_trajectory.front().q_rad[j], q_now[j], 1e-9);
  EXPECT_EQ(ref.place_trajectory.front().gripper, 1.0);
  EXPECT_EQ(ref.place_trajectory.back().gripper, 0.0);
}

}  // namespace
}  // namespace twinpick::planner::pickplace
