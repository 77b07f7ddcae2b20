#pragma once
// Scene grasp labels (FACTS §1, data pipeline): the target's object grasps projected into the
// scene (X_WH = X_WO X_OH), a collision test of the hand against the table, the other objects,
// the obstacles and the target itself beyond the pads, the gravity rejection score (GRS) from
// the per-direction rejection forces, and the negative points for the validness head.
// Frames: W world (table top z = table_z_m), O object, H hand = TCP frame.
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/grasp/grasp_dataset.h"
#include "planner/grasp/object_grasp_labels.h"
#include "planner/perception/tsdf.h"
#include "twin/object_catalog.h"
#include "twin/scene.h"

namespace twinpick::planner::grasp {

// GRS = sum_i max(0, u . d_i)^2 F_i with u the gravity direction in the hand frame and d_i the
// 6 hand-frame axis directions (the weights sum to 1): the force along gravity the grasp rejects.
double GravityRejectionScore(const std::array<double, twin::kNumDisturbanceDirections>& rejection_force_N,
                             const Eigen::Matrix3d& R_WH, const Eigen::Vector3d& gravity_dir_W = -Eigen::Vector3d::UnitZ());

struct SceneGraspLabelOptions {
  double table_z_m = 0.0;
  double table_clearance_m = 0.002;   // the hand's boxes must stay this far above the table
  double open_width_m = 0.085;        // the fingers come in open: other objects are checked at this width
  double gravity_mps2 = 9.81;         // a valid grasp must reject at least the target's weight along gravity
  int negatives_per_grasp = 2;        // negative points per grasp (at least min_negatives)
  int min_negatives = 16;
  double negative_clearance_voxels = 2.0;  // no valid grasp TCP within this many voxels of a negative
  std::uint64_t seed = 0;             // negative point sampling
  bool IsValid(std::string* why) const;
};

struct SceneGraspLabelStats {
  int projected = 0;      // object grasps projected into the scene
  int colliding = 0;      // dropped as invalid because the hand collides
  int not_held = 0;       // invalid because the simulation did not hold the object
  int too_weak = 0;       // held, but the GRS is below the target's weight
  int valid = 0;
};

struct SceneGraspLabels {
  std::vector<GraspLabel> grasps;              // every projected grasp, valid or not
  std::vector<Eigen::Vector3d> negatives_W_m;  // voxel centres of `grid`
  SceneGraspLabelStats stats;
};

// A grasp is valid when it was held, its GRS is at least the target's weight (mass_kg x g) and
// the swept hand is collision-free. meshes_O[i]: scene object i's mesh in its object frame (twin::LoadSceneMeshes). grid: the
// TSDF cube whose voxel centres are the negative candidates. Deterministic.
SceneGraspLabels LabelSceneGrasps(const twin::Scene& scene, const std::vector<twin::TriangleMesh>& meshes_O,
                                  int target_index, const ObjectGraspLabels& target_labels,
                                  const perception::TsdfGrid& grid, const SceneGraspLabelOptions& options = {});

}  // namespace twinpick::planner::grasp
