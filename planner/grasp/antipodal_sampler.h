#pragma once
// Antipodal grasp candidates for the 2F-85 on a target's ground-truth mesh, ranked by a
// simple score. Reused later for grasp labels. Frames: W world, H hand = TCP frame (z =
// approach direction out of the gripper, y = closing axis, origin at the pad centre).
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>

namespace twinpick::planner::grasp {

// A triangle mesh in the world frame.
struct MeshW {
  std::vector<Eigen::Vector3d> vertices_W;
  std::vector<Eigen::Vector3i> faces;
};

// Gripper geometry used for the candidates' feasibility checks (docs/cell_model.md).
struct GripperGeometry {
  double max_width_m = 0.080;       // usable opening (85 mm stroke minus margin)
  double min_width_m = 0.005;
  double pad_length_m = 0.030;      // along the approach axis (TCP z), centred on the TCP
  double pad_width_m = 0.020;       // along TCP x
  double finger_depth_m = 0.045;    // from the TCP back to the palm along -z: object may not reach past it
  double palm_half_width_m = 0.045; // palm/housing half-extent across y
  double finger_thickness_m = 0.012;// each finger's thickness outside the pads, along y
  // Added by the grasp sampler (planner/grasp/antipodal_sampler.cc):
  double palm_length_m = 0.060;     // palm box depth behind finger_depth along -z
  bool IsValid(std::string* why) const;
};

// Weights of the score terms, each term in [0, 1] (docs/grasp_sampler.md).
struct GraspScoreWeights {
  double antipodal = 0.30;          // 1 - worst normal angle / friction-cone half-angle
  double com = 0.30;                // 1 - |grasp centre - COM| / com_scale_m, clipped at 0
  double vertical = 0.25;           // -approach_W.z clipped at 0 (1: straight down)
  double support = 0.15;            // fraction of pad probe lines that meet the object at the pad
};

struct AntipodalOptions {
  int num_surface_samples = 400;    // surface points tried as first contact
  int approach_angles = 12;         // approach directions around the closing axis per contact pair
  double friction_coefficient = 0.6;// friction cone for the antipodal test
  double table_z_m = 0.0;           // fingers must stay above this (+ clearance)
  double table_clearance_m = 0.008;
  double min_approach_up = 0.0;     // require approach_W.z <= -min_approach_up (0: horizontal allowed)
  std::uint64_t seed = 1;
  int max_candidates = 64;
  // Added by the grasp sampler:
  double contact_slack_m = 0.002;   // the object may reach this far past a pad plane (contact patch)
  double support_tolerance_m = 0.003;// a pad probe line counts as supported within this of the pad
  double com_scale_m = 0.10;        // COM distance at which the COM term reaches 0
  double dedup_distance_m = 0.004;  // candidates closer than this ...
  double dedup_angle_rad = 0.1745;  // ... and turned by less than this (10 deg) are merged
  // Low objects (issue 12): when the hand at the contact centre reaches the table, back it out
  // along -z in 5 mm steps up to this, so the contacts sit toward the fingertips (0..0.012 m;
  // 0 = the contact centre only). The first feasible offset is kept.
  double max_pad_offset_m = 0.0;
  GraspScoreWeights weights;
  bool IsValid(std::string* why) const;
};

struct GraspCandidate {
  Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();  // TCP pose at the grasp
  double width_m = 0.0;             // distance between the two contacts
  Eigen::Vector3d p_contact1_W = Eigen::Vector3d::Zero();
  Eigen::Vector3d p_contact2_W = Eigen::Vector3d::Zero();
  double antipodal_angle_rad = 0.0; // worst angle between a contact normal and the closing line
  double score = 0.0;               // higher is better
  // Added by the grasp sampler: the score's terms, each in [0, 1].
  double antipodal_quality = 0.0;
  double com_quality = 0.0;
  double vertical_quality = 0.0;
  double support_quality = 0.0;
};

// Candidates sorted by score (best first); empty when none is feasible. Deterministic for a
// fixed options.seed. Throws twinpick::InputError for invalid options/geometry or a broken mesh
// (no faces, face index out of range, non-finite vertex) or a non-finite com_W.
std::vector<GraspCandidate> SampleAntipodalGrasps(const MeshW& mesh, const Eigen::Vector3d& com_W,
                                                  const GripperGeometry& gripper,
                                                  const AntipodalOptions& options);

}  // namespace twinpick::planner::grasp
