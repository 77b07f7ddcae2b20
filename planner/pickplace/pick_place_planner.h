#pragma once
// The interface every perception-driven pick-and-place planner shares (issue 5): the paper's
// constrained-denoising planner `diffusion` (diffusion_planner.h) and the DFS baseline
// `baseline` (baseline_planner.h). A request holds what the robot's sensors and the cell's fixed
// geometry give (issue 10): depth frames with the target's mask, the target pose *estimate*, the
// static cell (twin/static_cell.h: table, rack, obstacles; no objects), the place target, the
// networks and the options. No scene model, no object meshes, no poses of the other objects:
// this header cannot reach twin/scene.h (tests/pickplace/no_ground_truth_test.cc). A result
// carries the plan, its alternatives, the failure class, per-stage timings and the counts the
// evaluation reports. Expected failures are statuses; bad input throws twinpick::InputError.
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include "planner/diffik/diffik.h"
#include "planner/grasp/antipodal_sampler.h"
#include "planner/pickplace/hand_region.h"
#include "planner/learning/grasp_networks.h"
#include "planner/motion/pick_place_motion.h"
#include "planner/perception/depth_holes.h"
#include "planner/perception/depth_world.h"
#include "planner/perception/tsdf.h"
#include "twin/gripper_state.h"
#include "twin/static_cell.h"
#include "common/trajectory.h"

namespace twinpick::planner::pickplace {

// Where the object may go (place_targets.h turns it into per-candidate QP place specs):
// kSinglePose: exactly X_WO_place; kDiscretePoses: one of discrete_X_WO (the planner picks one);
// kUprightAnyYaw: upright at the scene's place target, the QP chooses the yaw;
// kRegion: upright, the object's x, y anywhere within +-region_half_extent_m of the target.
enum class PlaceTargetKind { kSinglePose, kDiscretePoses, kUprightAnyYaw, kRegion };
const char* ToString(PlaceTargetKind kind);
// Parses "single", "discrete", "any-yaw", "region"; InputError("--place-target", ...) otherwise.
PlaceTargetKind ParsePlaceTargetKind(const std::string& name);

struct PlaceTarget {
  PlaceTargetKind kind = PlaceTargetKind::kUprightAnyYaw;
  // kSinglePose: the object pose. When left at identity the upright pose at the scene's place
  // target with the object's current yaw is used.
  Eigen::Isometry3d X_WO_place = Eigen::Isometry3d::Identity();
  bool use_X_WO_place = false;                      // true: X_WO_place above is given
  std::vector<Eigen::Isometry3d> discrete_X_WO;     // kDiscretePoses
  Eigen::Vector2d region_half_extent_m = Eigen::Vector2d(0.02, 0.02);  // kRegion
  double clearance_m = 0.005;                       // object base above the place target at release
};

// The paper's ablations (FACTS §1) as switches; all true = the full method.
struct PlannerAblations {
  bool grs_sorting = true;       // false: survivors in the batch's order
  bool validness_mask = true;    // false: no candidate is dropped by the validness volume
  bool pose_critic = true;       // false: the pose critic (weights that hold one) is not applied
  bool bin_conditioning = true;  // false: one pass with grs_bin = -1 (no bin)
  bool hand_region_order = true; // diffusion; false: survivors are not ordered by the hand-region check
  bool pad_overlap_order = true; // diffusion; false: the hand-region order ignores the pad overlap
  bool hand_region_defer = true; // diffusion; false: a bin tries its survivors that failed the hand-region check before the next bin runs
};

struct PlannerOptions {
  PlaceTarget place;
  PlannerAblations ablations;
  grasp::GripperGeometry gripper;
  diffik::DiffIkOptions diffik;
  motion::PickPlaceMotionOptions motion;
  std::uint64_t seed = 1;
  // diffusion
  int batch = 8;                     // candidates denoised together
  // Reverse steps over the network's K-step schedule, [1, K] (learning::ReverseSchedule): 25 takes
  // every fourth k, a quarter of the steps at the SR of all 100 (docs/benchmarks.md, eighth session).
  int denoising_steps = 25;
  int polish_iterations = 60;        // coupled QP steps after denoising, pick held, to converge the couplings
  double validness_threshold = 0.5;  // validness at the pick TCP voxel needed to survive
  double critic_threshold = 0.5;     // pose critic probability of the pick pose needed to survive
  bool stochastic = true;            // add the process noise (DenoisingTwists with a generator)
  int max_motion_attempts = 8;       // survivors tried with the dense motion per bin
  // The hand-region check (planner/pickplace/hand_region.h). Baseline: a grasp needs
  // min_region_points target cloud points in its closing region ("intersects"). Diffusion:
  // survivors with that many between the open pads and fewer than min_sweep_points in the
  // fingers' approach sweep and palm are tried first, and among them those whose contact outline
  // is within max_outline_angle_rad of square to the closing axis.
  HandRegionLimits hand_region;
  // Threads (0 = the machine's cores) for the perception stage (both planners: the TSDF beside the
  // collision world) and the diffusion planner's candidates (initial configurations, denoising with
  // the detector's heads beside, the polish). The plan is the same whatever the count (each
  // candidate has its own noise generator, seeded from `seed`).
  int threads = 0;
  // baseline
  // DetectFfGrasps threshold: 0.7 since issue 12's re-tune (0.9 was tuned on the old heads;
  // docs/results.md "The baseline's detector threshold").
  double ff_quality_threshold = 0.7;
  int baseline_max_grasps = 64;
  int place_yaws = 12;
  // perception (issue 10): the collision world from the depth frames
  perception::DepthWorldOptions depth_world;   // region: set from the cell's pick square
  double pick_region_margin_m = 0.10;          // pick square grown by this for the depth world
  double carried_margin_m = 0.005;             // carried object vs the environment in the transfer
  double robot_filter_margin_m = 0.015;        // depth points this close to the arm's proxies are the arm
  int fill_depth_holes_px = perception::kPlannerFillDepthHolesPx;  // TSDF input: holes filled within this radius
  void Validate() const;             // throws twinpick::InputError("pick-place planner options", field, ...)
};

// The target pose as a pose estimator reports it: the object frame's pose and the object's
// upright axis in that frame (the estimator's canonical "up" for the object).
struct TargetPoseEstimate {
  Eigen::Isometry3d X_WO = Eigen::Isometry3d::Identity();
  Eigen::Vector3d upright_axis_O = Eigen::Vector3d::UnitZ();
};

struct PickPlaceRequest {
  // Depth frames over the pick square (metres, intrinsics, X_WC), each with a mask in which the
  // target's pixels hold target_label (other values: not the target). frames[0] feeds the TSDF
  // volumes; all frames feed the collision world.
  std::vector<perception::DepthImage> frames;
  std::uint16_t target_label = 1;
  TargetPoseEstimate target;
  // The arm's joint angles when the frames were taken (its own body is removed from them).
  Eigen::Matrix<double, 7, 1> q_capture_rad = Eigen::Map<const Eigen::Matrix<double, 7, 1>>(twin::kReadyPoseRad.data());
  const twin::StaticCell* cell = nullptr;   // the fixed cell: table, rack, obstacles, place target
  const learning::GraspNetworks* networks = nullptr;
  PlannerOptions options;
  // Test hook (and the "twist field" ablation): when set, the diffusion planner takes the pick
  // twists from here instead of GraspNetworks::DenoisingTwists; called with one candidate's pose
  // at a time (under a lock when the candidates run on several threads).
  std::function<std::vector<learning::Vector6d>(const std::vector<Eigen::Isometry3d>& X_WH, int k)> twist_field;
  // Optional precomputed detector volumes (tests with hand-made volumes; the pipeline leaves
  // it null and the planner calls GraspNetworks::Detect).
  const learning::DetectorVolumes* volumes = nullptr;
  // Validate before returning (issue 14, `plan --validate`): when set, a candidate whose motion
  // is complete is returned only if accept_plan(trajectory, &why) says yes; otherwise the next
  // survivor is tried (and the failure, when none is accepted, is kValidation with the last why).
  std::function<bool(const twinpick::JointTrajectory& plan, std::string* why)> accept_plan;
};

// Failure classes of the planning stage (drop, tipped, ... come from the twin's judge).
enum class FailureClass { kNone, kNoCandidate, kInvalidGrasp, kIk, kTrajectory, kPrm, kValidation };
const char* ToString(FailureClass failure);

// One candidate pick-and-place (six configurations solved together) and its scores.
struct PlanCandidate {
  diffik::PickPlaceConfigurations configs;
  Eigen::Isometry3d X_WH_pick = Eigen::Isometry3d::Identity();
  double width_m = 0.0;      // baseline: the detector's opening; diffusion: 0 (not predicted)
  double validness = 0.0;    // at the pick TCP voxel
  double pose_validness = -1.0;  // the pose critic's probability of the pick pose (-1: no critic)
  double grs_N = 0.0;        // at the pick TCP voxel
  int grs_bin = -1;          // bin the candidate was denoised with (-1: none)
  HandRegionCheck hand_region;  // diffusion: the hand-region check of the pick pose
  int place_index = 0;       // kDiscretePoses: which pose
};

struct PickPlaceResult {
  bool ok = false;
  FailureClass failure = FailureClass::kNone;
  std::string message;
  twinpick::JointTrajectory plan;              // the chosen plan (empty when !ok)
  PlanCandidate chosen;
  std::vector<PlanCandidate> alternatives; // the survivors after the chosen one, best first (diffusion: not polished)
  std::map<std::string, double> timings_s; // per stage, and "total"
  int candidates = 0;                      // diffusion: denoised candidates; baseline: detector grasps
  int survivors = 0;                       // after the validness mask / hand-region test
  int pick_trajectory_solves = 0;
  int place_trajectory_solves = 0;
  double trajectory_ik_s = 0.0;            // time in IK and dense trajectories (motion)
  int grs_bin_used = -1;
  int denoising_qp_solves = 0;             // diffusion: coupled QPs of the reverse process and polish
  int denoising_steps = 0;                 // diffusion: reverse + polish steps over all candidates
  int validation_rejections = 0;           // complete plans accept_plan turned down
};

// The shared interface.
class PickPlacePlanner {
 public:
  virtual ~PickPlacePlanner() = default;
  virtual std::string name() const = 0;
  // Throws twinpick::InputError for a malformed request (null pointers, bad target, bad options).
  virtual PickPlaceResult Plan(const PickPlaceRequest& request) const = 0;
};

// "diffusion" or "baseline"; InputError("--planner", ...) otherwise.
std::unique_ptr<PickPlacePlanner> MakePickPlacePlanner(const std::string& name);

// Checks the request: pointers, frames (valid, each with a mask, the target seen in frames[0]),
// a finite rigid target pose inside the cell's pick region, the options. Throws
// twinpick::InputError naming the field.
void ValidateRequest(const PickPlaceRequest& request, bool needs_networks);

// What the request's sensors say about the target that no plan can be made from: too few
// pixels of it in frames[0], or a pose estimate outside the pick square grown by
// options.pick_region_margin_m (field and message as ValidateRequest throws them; an empty field:
// none). Needs frames[0] and the cell. The evaluation asks before planning: there such a target
// is a trial without a plan, not bad input.
struct RequestTargetProblem {
  std::string field;
  std::string message;
};
RequestTargetProblem SeenTargetProblem(const PickPlaceRequest& request);

// RequestPerception re-centres the TSDF cube on the observed target when the pose estimate's
// origin lies farther than this from the centre of the target's observed top band (issue 12).
inline constexpr double kVolumeRecentre_m = 0.02;

// The TSDF input of the request: frames[0] (holes filled, options.fill_depth_holes_px)
// integrated around the target pose estimate (re-centred on the observed target, see above).
perception::PerceptionInput RequestPerception(const PickPlaceRequest& request);

// The request's detector volumes: request.volumes when given, else the networks' Detect on the
// perception input, stored in *storage.
const learning::DetectorVolumes& RequestVolumes(const PickPlaceRequest& request,
                                                const perception::PerceptionInput& perception,
                                                learning::DetectorVolumes* storage);

}  // namespace twinpick::planner::pickplace
