// Antipodal grasp candidates: surface samples -> contact pairs along the inward normal ->
// approach directions around the closing axis -> feasibility -> score -> deduplication.
#include "planner/grasp/antipodal_sampler.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

#include "planner/grasp/grasp_feasibility.h"
#include "planner/grasp/gripper_boxes.h"
#include "planner/grasp/mesh_bvh.h"
#include "planner/grasp/surface_sampler.h"
#include "common/input_error.h"

namespace twinpick::planner::grasp {
namespace {

constexpr char kSource[] = "SampleAntipodalGrasps";

// Throws InputError for a mesh the sampler cannot use.
void CheckMesh(const MeshW& mesh) {
  if (mesh.faces.empty()) throw twinpick::InputError(kSource, "mesh.faces", "the mesh has no triangles");
  const int n = static_cast<int>(mesh.vertices_W.size());
  for (size_t v = 0; v < mesh.vertices_W.size(); ++v) {
    if (!mesh.vertices_W[v].allFinite()) {
      throw twinpick::InputError(kSource, "mesh.vertices_W[" + std::to_string(v) + "]", "not finite");
    }
  }
  for (size_t f = 0; f < mesh.faces.size(); ++f) {
    const Eigen::Vector3i& face = mesh.faces[f];
    if (face.minCoeff() < 0 || face.maxCoeff() >= n) {
      throw twinpick::InputError(kSource, "mesh.faces[" + std::to_string(f) + "]",
                             "vertex index outside [0, " + std::to_string(n - 1) + "]");
    }
  }
}

// A unit vector perpendicular to y_W that is as close to straight down as possible.
Eigen::Vector3d MostDownwardPerpendicular(const Eigen::Vector3d& y_W) {
  Eigen::Vector3d z = -Eigen::Vector3d::UnitZ();
  z -= z.dot(y_W) * y_W;
  if (z.norm() < 1e-6) {
    z = Eigen::Vector3d::UnitX() - y_W.x() * y_W;  // vertical closing axis: any horizontal one
  }
  return z.normalized();
}

// Rotation angle between two rotations [rad].
double RotationAngle(const Eigen::Matrix3d& R_a, const Eigen::Matrix3d& R_b) {
  const double c = 0.5 * ((R_a.transpose() * R_b).trace() - 1.0);
  return std::acos(std::clamp(c, -1.0, 1.0));
}

// Same grasp within the thresholds; the 2F-85 is symmetric under a half turn about z.
bool IsDuplicate(const GraspCandidate& a, const GraspCandidate& b, const AntipodalOptions& o) {
  if ((a.X_WH.translation() - b.X_WH.translation()).norm() >= o.dedup_distance_m) return false;
  const Eigen::Matrix3d R_a = a.X_WH.linear();
  const Eigen::Matrix3d R_b = b.X_WH.linear();
  const Eigen::Matrix3d R_b_flipped = R_b * Eigen::Vector3d(-1.0, -1.0, 1.0).asDiagonal();
  return std::min(RotationAngle(R_a, R_b), RotationAngle(R_a, R_b_flipped)) < o.dedup_angle_rad;
}

}  // namespace

std::vector<GraspCandidate> SampleAntipodalGrasps(const MeshW& mesh, const Eigen::Vector3d& com_W,
                                                  const GripperGeometry& gripper,
                                                  const AntipodalOptions& options) {
  // Inputs.
  std::string why;
  if (!gripper.IsValid(&why)) throw twinpick::InputError(kSource, "gripper", why);
  if (!options.IsValid(&why)) throw twinpick::InputError(kSource, "options", why);
  if (!com_W.allFinite()) throw twinpick::InputError(kSource, "com_W", "not finite");
  CheckMesh(mesh);

  const TriangleBvh bvh(mesh);
  const double cone_rad = std::atan(options.friction_coefficient);
  const double min_box_z = options.table_z_m + options.table_clearance_m;
  const GraspScoreWeights& w = options.weights;
  std::vector<GraspCandidate> all;
  std::vector<LineHit> hits, probe_hits;
  std::vector<int> box_scratch;

  // One contact line: its outermost crossings -> antipodal test -> approach directions.
  // Returns the two outward contact normals through *n1_W / *n2_W when there is a pair.
  auto consider_line = [&](const Eigen::Vector3d& p_W, const Eigen::Vector3d& d_W,
                           Eigen::Vector3d* n1_W, Eigen::Vector3d* n2_W) {
    bvh.IntersectLine(p_W, d_W, &hits);
    if (hits.size() < 2) return false;
    const LineHit first = hits.front();
    const LineHit last = hits.back();
    *n1_W = bvh.normal(first.triangle);
    *n2_W = bvh.normal(last.triangle);
    const double width = last.s_m - first.s_m;
    if (width < gripper.min_width_m || width > gripper.max_width_m) return true;

    // Antipodal test: each outward normal within the friction cone of the contact line.
    const double angle1 = std::acos(std::clamp(-n1_W->dot(d_W), -1.0, 1.0));
    const double angle2 = std::acos(std::clamp(n2_W->dot(d_W), -1.0, 1.0));
    const double worst_angle = std::max(angle1, angle2);
    if (worst_angle > cone_rad) return true;

    const Eigen::Vector3d p1_W = p_W + first.s_m * d_W;
    const Eigen::Vector3d p2_W = p_W + last.s_m * d_W;
    const Eigen::Vector3d centre_W = 0.5 * (p1_W + p2_W);
    const Eigen::Vector3d& y_W = d_W;
    const Eigen::Vector3d z0_W = MostDownwardPerpendicular(y_W);
    const Eigen::Vector3d z90_W = y_W.cross(z0_W);
    const std::array<HandBox, 3> collision_boxes = GripperBoxes(gripper, width, options.contact_slack_m);
    const std::array<HandBox, 3> table_boxes = GripperBoxes(gripper, width, 0.0);

    for (int k = 0; k < options.approach_angles; ++k) {
      // Approach direction k, turned about the closing axis from the most downward one.
      const double a = 2.0 * M_PI * k / options.approach_angles;
      const Eigen::Vector3d z_W = (std::cos(a) * z0_W + std::sin(a) * z90_W).normalized();
      if (z_W.z() > -options.min_approach_up) continue;
      Eigen::Isometry3d X_WH = Eigen::Isometry3d::Identity();
      X_WH.linear().col(0) = y_W.cross(z_W);
      X_WH.linear().col(1) = y_W;
      X_WH.linear().col(2) = z_W;
      // Feasibility: above the table, no finger or palm inside the object; the hand backed out
      // toward the fingertips' contact in 5 mm steps while it reaches the table.
      bool feasible = false;
      for (double offset = 0.0; offset <= options.max_pad_offset_m + 1e-9 && !feasible; offset += 0.005) {
        X_WH.translation() = centre_W - offset * z_W;
        if (LowestCornerZ(table_boxes, X_WH) < min_box_z) continue;
        feasible = !HandBoxesHitMesh(bvh, collision_boxes, X_WH, &box_scratch);
      }
      if (!feasible) continue;

      // Score terms.
      GraspCandidate c;
      c.X_WH = X_WH;
      c.width_m = width;
      c.p_contact1_W = p1_W;
      c.p_contact2_W = p2_W;
      c.antipodal_angle_rad = worst_angle;
      c.antipodal_quality = 1.0 - worst_angle / cone_rad;
      c.com_quality = std::max(0.0, 1.0 - (centre_W - com_W).norm() / options.com_scale_m);
      c.vertical_quality = std::max(0.0, -z_W.z());
      c.support_quality = PadSupportFraction(bvh, X_WH, width, gripper, options.contact_slack_m,
                                             options.support_tolerance_m, &probe_hits);
      c.score = w.antipodal * c.antipodal_quality + w.com * c.com_quality +
                w.vertical * c.vertical_quality + w.support * c.support_quality;
      all.push_back(c);
    }
    return true;
  };

  for (const SurfacePoint& sample : SampleSurfaceByArea(bvh, options.num_surface_samples, options.seed)) {
    // First line: through the sample along its inward normal.
    const Eigen::Vector3d& n_W = bvh.normal(sample.triangle);
    if (n_W.squaredNorm() == 0.0) continue;
    Eigen::Vector3d n1_W, n2_W;
    if (!consider_line(sample.p_W, -n_W, &n1_W, &n2_W)) continue;
    // Refined line: through the sample along the mean of the two inward contact normals
    // (turns a tapered or curved pair toward the symmetric, better antipodal direction).
    const Eigen::Vector3d refined_W = n2_W - n1_W;
    if (refined_W.norm() < 1e-9) continue;
    const Eigen::Vector3d d_W = refined_W.normalized();
    if (d_W.dot(-n_W) > std::cos(1e-3)) continue;  // already antipodal: same line
    consider_line(sample.p_W, d_W, &n1_W, &n2_W);
  }

  // Best first (stable: ties keep sampling order), then greedy deduplication.
  std::stable_sort(all.begin(), all.end(), [](const GraspCandidate& l, const GraspCandidate& r) {
    return l.score > r.score;
  });
  std::vector<GraspCandidate> kept;
  for (const GraspCandidate& c : all) {
    if (static_cast<int>(kept.size()) >= options.max_candidates) break;
    bool duplicate = false;
    for (const GraspCandidate& k : kept) {
      if (IsDuplicate(c, k, options)) {
        duplicate = true;
        break;
      }
    }
    if (!duplicate) kept.push_back(c);
  }
  return kept;
}

}  // namespace twinpick::planner::grasp
