#pragma once
// Per-object grasp labels (FACTS §1, data pipeline): antipodal candidates on the object's mesh
// in its own frame, resting upright; each simulated gravity-less in the floating 2F-85 in two
// modes (precision: the candidate's TCP; power: pushed deeper along the approach axis as far as
// the palm allows), giving a held flag and the rejection force along the 6 hand-frame axes.
// Cached as one JSON file per object (schema "twinpick.object_grasp_labels", version 1).
// Frames: O object, H hand = TCP frame (z approach, y closing axis).
#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "planner/grasp/grasp_dataset.h"
#include "twin/grasp_simulation.h"
#include "twin/object_catalog.h"

namespace twinpick::planner::grasp {

struct ObjectGrasp {
  Eigen::Isometry3d X_OH = Eigen::Isometry3d::Identity();  // TCP pose in the object frame
  double width_m = 0.0;            // contact width of the candidate
  GraspMode mode = GraspMode::kPrecision;
  bool held = false;               // the grasp simulation held the object
  std::array<double, twin::kNumDisturbanceDirections> rejection_force_N{};  // along +x,-x,+y,-y,+z,-z of H
};

struct ObjectGraspLabelOptions {
  int num_candidates = 24;         // antipodal candidates simulated (each in both modes)
  double power_depth_m = 0.018;    // power mode: this much deeper along +z_H ...
  double min_power_depth_m = 0.006;// ... clipped by the palm; skipped when less than this fits
  double table_clearance_m = 0.003;// fingers stay this far above the resting plane in power mode
  twin::GraspSimulationOptions simulation;
  bool IsValid(std::string* why) const;
};

struct ObjectGraspLabels {
  std::string object_name;
  std::uint64_t seed = 0;
  int num_candidates = 0;          // the option used (part of the cache key)
  std::vector<ObjectGrasp> grasps; // precision and power entries, candidate order
  double compute_s = 0.0;          // wall time of the computation
};

// Compute the labels (deterministic from seed and the object). Throws twinpick::InputError for
// invalid options or an unreadable mesh.
ObjectGraspLabels ComputeObjectGraspLabels(const twin::ObjectDescriptor& object, const std::string& mjcf_dir,
                                           std::uint64_t seed, const ObjectGraspLabelOptions& options = {});

// JSON round trip (atomic write). Load throws twinpick::InputError naming the file and field.
void SaveObjectGraspLabels(const ObjectGraspLabels& labels, const std::string& path);
ObjectGraspLabels LoadObjectGraspLabels(const std::string& path);

// The labels of `object` from cache_dir/<name>.json when it exists with the same seed and
// candidate count; otherwise computed and written there (and read back: both paths give the
// same values bit for bit). *computed (optional) says which.
ObjectGraspLabels CachedObjectGraspLabels(const twin::ObjectDescriptor& object, const std::string& cache_dir,
                                          const std::string& mjcf_dir, std::uint64_t seed,
                                          const ObjectGraspLabelOptions& options = {}, bool* computed = nullptr);

}  // namespace twinpick::planner::grasp
