// The constrained-denoising pick-and-place planner (see diffusion_planner.h).
#include "planner/pickplace/diffusion_planner.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <memory>
#include <mutex>
#include <random>

#include "planner/grasp/grasp_dataset.h"
#include "planner/learning/diffusion_process.h"
#include "planner/parallel/parallel_for.h"
#include "planner/pickplace/denoising_step.h"
#include "planner/pickplace/hand_region.h"
#include "planner/pickplace/initial_configurations.h"
#include "planner/pickplace/place_targets.h"
#include "planner/pickplace/planning_world.h"

namespace twinpick::planner::pickplace {
namespace {

using Clock = std::chrono::steady_clock;
double Since(Clock::time_point t0) { return std::chrono::duration<double>(Clock::now() - t0).count(); }

// Why the candidates of one bin did not yield a plan (the most advanced stage reached wins).
struct BinOutcome {
  int survivors = 0;        // and passed the validness mask
  int motion_attempts = 0;
  FailureClass motion_failure = FailureClass::kTrajectory;
  std::string message;
};

}  // namespace

VoxelScores ScoresAt(const learning::DetectorVolumes& v, const Eigen::Vector3d& p_W_m) {
  VoxelScores s;
  const Eigen::Vector3d u = (p_W_m - v.origin_W_m) / v.voxel_m;
  const int i = static_cast<int>(std::floor(u.x())), j = static_cast<int>(std::floor(u.y())),
            k = static_cast<int>(std::floor(u.z()));
  if (i < 0 || j < 0 || k < 0 || i >= v.side || j >= v.side || k >= v.side) return s;
  const size_t index = (static_cast<size_t>(i) * v.side + j) * v.side + k;
  s.inside = true;
  if (index < v.validness.size()) s.validness = v.validness[index];
  if (index < v.grs_N.size()) s.grs_N = v.grs_N[index];
  return s;
}

PickPlaceResult DiffusionPlanner::Plan(const PickPlaceRequest& request) const {
  ValidateRequest(request, true);
  const PlannerOptions& o = request.options;
  const auto t_start = Clock::now();
  PickPlaceResult result;

  const int threads = parallel::ResolveThreads(o.threads);
  // Perception: the TSDF volumes of frames[0] beside the collision world and the perceived target.
  PerceivedRequest perceived = PerceiveRequest(request, threads, &result.timings_s);
  const perception::PerceptionInput& perception = perceived.perception;
  PlanningWorld& world = perceived.world;
  auto t0 = Clock::now();
  const std::vector<ResolvedPlace> places =
      ResolvePlaceTargets(o.place, world.X_WO_pick, world.upright_axis_O, world.place_target_W_m);
  result.timings_s["world_model"] += Since(t0);

  InitialConfigurationOptions init_options;
  init_options.diffik = o.diffik;
  init_options.threads = threads;
  std::mt19937_64 rng(o.seed);
  // Detector: the encoder now (the scene embedding, all the reverse process needs), on this
  // thread (LibTorch's state is warm here), while a worker finds the seeds of the initial
  // configurations (two IKs, no network: above the target's top, the highest cloud point, and
  // above the place) and then the first bin's initial configurations (their step-K poses need
  // only the cube's centre; the generator's first draws, as if after the encoder). The decoder
  // and FF heads (validness, GRS: only the selection reads them) run on this thread beside the
  // first bin's candidates (below), up to the heads' logits on the 20^3 cells: each bin's
  // selection decodes the few voxels it reads from them.
  learning::DetectorVolumes detected;
  bool heads_pending = request.volumes == nullptr;
  const bool decode_at_candidates = heads_pending;
  Eigen::Vector3d p_top = perception.p_target_W_m;
  for (const Eigen::Vector3d& p : perception.target_cloud_W_m) p_top.z() = std::max(p_top.z(), p.z());
  // The cube of the volumes the planner reads (given, or the encoder's = the scene grid's), without
  // their contents: all SampleInitialPoses reads.
  const auto cube_of = [](const auto& grid) {
    learning::DetectorVolumes cube;
    cube.side = grid.side;
    cube.origin_W_m = grid.origin_W_m;
    cube.voxel_m = grid.voxel_m;
    return cube;
  };
  const learning::DetectorVolumes cube = request.volumes ? cube_of(*request.volumes) : cube_of(perception.scene);
  // One bin's initial configurations from the step-K poses (the generator's draws in order).
  const auto initial_configurations = [&](const InitialSeeds& s, int init_threads) {
    InitialConfigurationOptions bin_options = init_options;
    bin_options.threads = init_threads;
    const std::vector<Eigen::Isometry3d> X_init =
        request.networks ? request.networks->SampleInitialPoses(cube, o.batch, rng)
                         : HeuristicInitialPoses(cube.Centre_W(), 0.08, o.batch, 0.5, rng);
    return MakeInitialConfigurations(*world.kin, *world.collision, s, X_init, p_top, bin_options, rng);
  };
  InitialSeeds seeds;
  InitialConfigurations first_init;
  double encoder_s = 0.0, seeds_s = 0.0;  // each thread's own time (the timings map is not shared)
  const auto encoder = [&] {
    const auto t_encoder = Clock::now();
    detected = request.networks->DetectEncoder(perception.scene, perception.target);
    encoder_s = Since(t_encoder);
  };
  parallel::ParallelForBeside(heads_pending ? std::function<void()>(encoder) : nullptr, 1, threads, [&](int) {
    const auto t_seeds = Clock::now();
    seeds = MakeInitialSeeds(*world.kin, *world.collision, p_top, world.place_target_W_m, world.q_ready_rad,
                             init_options);
    first_init = initial_configurations(seeds, heads_pending ? 1 : threads);
    seeds_s = Since(t_seeds);
  });
  result.timings_s["detect"] = encoder_s;
  result.timings_s["initial_configurations"] = seeds_s;
  const learning::DetectorVolumes* volumes = heads_pending ? &detected : request.volumes;
  double heads_s = 0.0;  // the heads' own time (beside the first bin's candidates)

  std::vector<int> bins;
  if (o.ablations.bin_conditioning)
    for (int b = grasp::kNumGrsBins - 1; b >= 0; --b) bins.push_back(b);
  else
    bins.push_back(-1);
  motion::PickPlaceMotionOptions motion_options = o.motion;
  motion_options.target_shape = world.target_shape;
  motion_options.threads = threads;  // the two sides of each motion
  // The network's steps the reverse process evaluates (every k of the K-step schedule by default).
  const std::vector<int> schedule = learning::ReverseSchedule(o.denoising_steps);
  BinOutcome last;
  int total_converged = 0;

  struct Survivor {
    PlanCandidate candidate;
    int problem = -1;  // index into BinProblems::problems
  };
  // One bin's candidates; kept past the bin when some of its survivors were deferred.
  struct BinProblems {
    int bin = -1;
    std::vector<DenoisingProblem> problems;
    std::vector<char> polished;    // per problem
    std::vector<Survivor> waiting;  // failed the hand-region check, tried after the last bin
    // The waiting survivors get a second polish before theirs: until this change every candidate of
    // a bin without a motion attempt (no earlier bin having one) was polished at the bin's end,
    // for the failure count, and the waiting ones again at their turn; kept, so the plans stay the
    // same (docs/benchmarks.md, tenth session).
    bool polish_waiting_twice = false;
  };
  // Run `work` (polishing) with the target ignored by the grasping links (the pick holds the hand
  // at the object); adds its time to "polish" and returns it.
  const auto polishing = [&](const std::function<void()>& work) {
    const auto t_polish = Clock::now();
    world.collision->SetIgnored(world.target_shape, GraspIgnoredLinks(), true);
    work();
    world.collision->SetIgnored(world.target_shape, GraspIgnoredLinks(), false);
    const double polish_s = Since(t_polish);
    result.timings_s["polish"] += polish_s;
    return polish_s;
  };
  // Polish a candidate when its turn comes (the couplings and the place converge with the pick
  // held); returns the polish time.
  const auto polish = [&](BinProblems& b, int i) {
    if (b.polished[i]) return 0.0;  // polished already (a deferred survivor)
    b.polished[i] = 1;
    return polishing([&] { b.problems[i].Polish(o.polish_iterations); });
  };
  // Try survivor i of `list`: polish, then the dense motion and the caller's validation. One that
  // does not converge or misses the place spec makes way for the next. True when it is the plan.
  const auto try_survivor = [&](BinProblems& b, std::vector<Survivor>& list, size_t i, BinOutcome& outcome,
                                int& converged_tried, double& polish_in_motion_s) {
    const int problem = list[i].problem;
    polish_in_motion_s += polish(b, problem);
    PlanCandidate& c = list[i].candidate;
    c.configs = b.problems[problem].Configurations();
    c.X_WH_pick = b.problems[problem].HandPose(0);
    if (!c.configs.ok || !PlaceMeetsSpec(places[problem % places.size()], c.configs.X_WO_place, world.upright_axis_O))
      return false;
    ++converged_tried;
    ++outcome.motion_attempts;
    ++result.pick_trajectory_solves;
    ++result.place_trajectory_solves;
    motion_options.carried_capsules_T = CarriedCapsules_T(world, c.X_WH_pick);
    const motion::PickPlaceMotion motion = motion::BuildPickPlaceMotion(
        *world.kin, *world.collision, c.configs, world.q_ready_rad, world.q_ready_rad, motion_options);
    for (const auto& [stage, s] : motion.timings_s) result.timings_s["motion_" + stage] += s;
    if (!motion.ok) {
      outcome.motion_failure = IsPrmStage(motion.failed_stage) ? FailureClass::kPrm : FailureClass::kTrajectory;
      outcome.message = "motion (" + motion.failed_stage + "): " + motion.message;
      return false;
    }
    // Validate before returning: a complete plan the caller turns down makes way for the next.
    std::string why;
    if (request.accept_plan && !request.accept_plan(motion.trajectory, &why)) {
      ++result.validation_rejections;
      outcome.motion_failure = FailureClass::kValidation;
      outcome.message = "validation: " + why;
      return false;
    }
    result.ok = true;
    result.plan = motion.trajectory;
    result.chosen = c;
    for (size_t j = i + 1; j < list.size(); ++j) result.alternatives.push_back(list[j].candidate);
    result.grs_bin_used = b.bin;
    result.message = "candidate " + std::to_string(converged_tried) + " of " + std::to_string(list.size()) +
                     " survivors (bin " + std::to_string(b.bin) + "), GRS " + std::to_string(c.grs_N) +
                     " N, validness " + std::to_string(c.validness) + ", hand region " +
                     std::to_string(c.hand_region.region_points) + " / sweep " +
                     std::to_string(c.hand_region.sweep_points) + " points, pad overlap " +
                     (c.hand_region.pad_overlap_m < 0.0
                          ? std::string("unknown")
                          : std::to_string(static_cast<int>(std::lround(c.hand_region.pad_overlap_m * 1000.0))) + " mm") +
                     ", outline " +
                     (c.hand_region.outline_angle_rad < 0.0
                          ? std::string("unknown")
                          : std::to_string(static_cast<int>(std::lround(c.hand_region.outline_angle_rad * 180.0 / M_PI))) +
                                " deg") +
                     (c.hand_region.passed ? "" : " (check failed)");
    return true;
  };
  // The dense motion for `list` in order (at most max_motion_attempts), until one is the plan;
  // with `defer`, survivors that failed the hand-region check go to b.waiting instead.
  const auto try_in_order = [&](BinProblems& b, std::vector<Survivor>& list, bool defer, BinOutcome& outcome) {
    const auto t_motion = Clock::now();
    double polish_in_motion_s = 0.0;
    int converged_tried = 0;  // converged survivors reached so far
    for (size_t i = 0; i < list.size(); ++i) {
      if (outcome.motion_attempts >= o.max_motion_attempts) break;
      if (defer && !list[i].candidate.hand_region.passed) {
        b.waiting.push_back(list[i]);
        continue;
      }
      if (try_survivor(b, list, i, outcome, converged_tried, polish_in_motion_s)) break;
    }
    const double motion_s = Since(t_motion) - polish_in_motion_s;
    result.timings_s["motion"] += motion_s;
    result.trajectory_ik_s += motion_s;
  };
  // Every bin's candidates, highest bin first (deferred survivors and the failure count read them).
  std::vector<std::unique_ptr<BinProblems>> all_bins;

  // The pose critic applies after the voxel mask when the weights hold one (issue 12).
  const bool use_critic = o.ablations.validness_mask && o.ablations.pose_critic && request.networks != nullptr &&
                          request.networks->info().pose_critic;
  for (const int bin : bins) {
    BinOutcome outcome;
    // Initial configurations from the step-K poses (the first bin's found beside the encoder).
    t0 = Clock::now();
    const InitialConfigurations init = all_bins.empty() ? std::move(first_init) : initial_configurations(seeds, threads);
    auto bin_problems = std::make_unique<BinProblems>();
    bin_problems->bin = bin;
    std::vector<DenoisingProblem>& problems = bin_problems->problems;
    problems.reserve(init.q_pick_rad.size());
    for (size_t i = 0; i < init.q_pick_rad.size(); ++i) {
      const ResolvedPlace& place = places[i % places.size()];
      diffik::PickPlaceSpec spec;
      spec.X_WO_pick = world.X_WO_pick;
      spec.X_WO_place = place.X_WO_place;
      spec.place_mode = place.mode;
      spec.region_half_extent_m = place.region_half_extent_m;
      problems.emplace_back(*world.kin, world.collision.get(), spec, init.q_pick_rad[i], init.q_place_rad, o.diffik);
    }
    result.timings_s["initial_configurations"] += Since(t0);
    result.candidates += static_cast<int>(problems.size());

    // Reverse process, each candidate on its own (the thread pool): FK -> the network's twist ->
    // one coupled QP per step, then the polish. One noise generator per candidate, seeded in
    // order here, so the plan does not depend on the thread count. The detector's heads, while
    // pending, run on this thread (LibTorch's state is warm here) while the workers start.
    const int n = static_cast<int>(problems.size());
    std::vector<std::uint64_t> noise_seed(problems.size());
    for (std::uint64_t& s : noise_seed) s = rng();
    std::vector<double> network_s(problems.size(), 0.0);
    // Each candidate's hand-region check of its final pick pose, on its own thread (the selection
    // reads the survivors'); the approach distance is the specs' (PickPlaceSpec's default).
    std::vector<HandRegionCheck> hand_checks(problems.size());
    const double approach_back_m = diffik::PickPlaceSpec{}.approach_back_m;
    std::mutex twist_field_mutex;  // the test hook need not be thread-safe
    const std::unique_ptr<learning::PoseDenoiser> denoiser =
        request.twist_field ? nullptr : request.networks->MakeDenoiser(*volumes, bin);
    world.collision->SetIgnored(world.target_shape, GraspIgnoredLinks(), true);
    t0 = Clock::now();
    const auto detect_heads = [&] {
      const auto t_heads = Clock::now();
      request.networks->DetectHeadLogits(&detected);
      heads_s = Since(t_heads);
    };
    parallel::ParallelForBeside(heads_pending ? std::function<void()>(detect_heads) : nullptr, n, threads, [&](int i) {
      std::mt19937_64 noise(noise_seed[i]);
      for (size_t j = 0; j < schedule.size(); ++j) {
        const int k = schedule[j], k_next = j + 1 < schedule.size() ? schedule[j + 1] : 0;
        const auto t_net = Clock::now();
        learning::Vector6d V;
        if (denoiser) {
          V = denoiser->Twist(problems[i].HandPose(0), k, k_next, o.stochastic ? &noise : nullptr);
        } else {
          const std::lock_guard<std::mutex> lock(twist_field_mutex);
          const std::vector<learning::Vector6d> field = request.twist_field({problems[i].HandPose(0)}, k);
          V = field.empty() ? learning::Vector6d::Zero() : field[0];
        }
        network_s[i] += Since(t_net);
        // A step from k to k_next stands for k - k_next steps of the K-step schedule: as much joint
        // motion as those would allow (docs/diffusion.md, "Fewer reverse steps").
        problems[i].StepTwist(V, static_cast<double>(k - k_next));
      }
      hand_checks[i] = CheckHandRegion(problems[i].HandPose(0), o.gripper, approach_back_m,
                                       perception.target_cloud_W_m, o.hand_region);
    });
    if (heads_pending) result.timings_s["detect_heads"] = heads_s;
    heads_pending = false;
    result.timings_s["denoising"] += Since(t0);
    for (const double s : network_s) result.timings_s["denoising_network"] += s;  // thread time, summed
    world.collision->SetIgnored(world.target_shape, GraspIgnoredLinks(), false);
    // Selection before the polish (which holds the pick TCP where the reverse process left it):
    // the validness mask at the pick TCP voxel, the pose critic, the GRS sort.
    t0 = Clock::now();
    if (decode_at_candidates) {
      std::vector<Eigen::Vector3d> p_pick_W;
      for (const DenoisingProblem& p : problems) p_pick_W.push_back(p.HandPose(0).translation());
      request.networks->DecodeHeadsAt(&detected, p_pick_W);
    }
    std::vector<Survivor> survivors;  // inside the cube, voxel validness
    for (size_t i = 0; i < problems.size(); ++i) {
      PlanCandidate c;
      c.X_WH_pick = problems[i].HandPose(0);
      const VoxelScores s = ScoresAt(*volumes, c.X_WH_pick.translation());
      c.validness = s.validness;
      c.grs_N = s.grs_N;
      c.grs_bin = bin;
      c.place_index = places[i % places.size()].index;
      if (o.ablations.validness_mask && (!s.inside || s.validness < o.validness_threshold)) continue;
      survivors.push_back({c, static_cast<int>(i)});
    }
    // The pose critic on the whole pick pose (weights that hold one), in one batch.
    if (use_critic && !survivors.empty()) {
      std::vector<Eigen::Isometry3d> X;
      for (const Survivor& v : survivors) X.push_back(v.candidate.X_WH_pick);
      const std::vector<float> p = request.networks->PoseValidness(*volumes, X);
      std::vector<Survivor> passed;
      for (size_t i = 0; i < survivors.size(); ++i) {
        survivors[i].candidate.pose_validness = p[i];
        if (p[i] >= o.critic_threshold) passed.push_back(survivors[i]);
      }
      survivors = std::move(passed);
    }
    if (o.ablations.grs_sorting)
      std::stable_sort(survivors.begin(), survivors.end(),
                       [](const Survivor& a, const Survivor& b) { return a.candidate.grs_N > b.candidate.grs_N; });
    // The hand-region check on the observed target cloud (found on the candidates' threads):
    // survivors whose open hand has the target between its pads and does not run into it on the
    // approach go first; of them, those the target reaches deep into the pads before the others,
    // and within each those whose pads meet an outline square enough to the closing axis (GRS
    // order within each rank).
    for (Survivor& v : survivors) {
      v.candidate.hand_region = hand_checks[v.problem];
      if (!o.ablations.pad_overlap_order) v.candidate.hand_region.deep = false;
    }
    if (o.ablations.hand_region_order)
      std::stable_sort(survivors.begin(), survivors.end(), [](const Survivor& a, const Survivor& b) {
        return a.candidate.hand_region.Rank() > b.candidate.hand_region.Rank();
      });
    result.timings_s["selection"] += Since(t0);
    // Dense motion for the converged survivors in order; the first that passes wins. Outside the
    // last bin, survivors that failed the hand-region check wait: the next bin's that pass it come
    // first, and they are tried after the last bin (docs/pickplace.md, step 4).
    bin_problems->polished.assign(problems.size(), 0);
    const bool defer_failed = o.ablations.hand_region_order && o.ablations.hand_region_defer && bin != bins.back();
    try_in_order(*bin_problems, survivors, defer_failed, outcome);
    outcome.survivors = static_cast<int>(survivors.size());
    result.survivors += outcome.survivors;
    bin_problems->polish_waiting_twice = !result.ok && outcome.motion_attempts == 0 && last.motion_attempts == 0;
    all_bins.push_back(std::move(bin_problems));
    if (result.ok) break;
    // Keep the most advanced failure across bins.
    if (outcome.motion_attempts > 0 || last.motion_attempts == 0) last = outcome;
  }

  // No bin gave a plan: the deferred survivors, highest bin first, in their order.
  for (size_t b = 0; b < all_bins.size() && !result.ok; ++b) {
    if (all_bins[b]->waiting.empty()) continue;
    if (all_bins[b]->polish_waiting_twice)
      polishing([&] {
        for (const Survivor& v : all_bins[b]->waiting) all_bins[b]->problems[v.problem].Polish(o.polish_iterations);
      });
    BinOutcome outcome;
    try_in_order(*all_bins[b], all_bins[b]->waiting, false, outcome);
    if (!result.ok && outcome.motion_attempts > 0) last = outcome;
  }

  // No plan and no motion attempt anywhere: polish the candidates not polished yet, so that the
  // failure can say how many converged (invalid grasp) or that none did (IK). Only a failure
  // reads the count, so a plan does not wait for it.
  if (!result.ok && last.motion_attempts == 0) {
    std::vector<std::pair<BinProblems*, int>> rest;
    for (const auto& b : all_bins)
      for (int i = 0; i < static_cast<int>(b->problems.size()); ++i)
        if (!b->polished[i]) rest.emplace_back(b.get(), i);
    polishing([&] {
      parallel::ParallelFor(static_cast<int>(rest.size()), threads,
                            [&](int k) { rest[k].first->problems[rest[k].second].Polish(o.polish_iterations); });
    });
    for (const auto& b : all_bins)
      for (size_t i = 0; i < b->problems.size(); ++i) {
        const diffik::PickPlaceConfigurations configs = b->problems[i].Configurations();
        if (configs.ok && PlaceMeetsSpec(places[i % places.size()], configs.X_WO_place, world.upright_axis_O))
          ++total_converged;
      }
  }
  // The coupled QPs and steps of every candidate (reverse process and polish).
  for (const auto& b : all_bins)
    for (const DenoisingProblem& p : b->problems) {
      result.denoising_qp_solves += p.qp_solves();
      result.denoising_steps += p.steps();
    }

  if (!result.ok) {
    if (result.candidates == 0) {
      result.failure = FailureClass::kNoCandidate;
      result.message = "no initial configuration";
    } else if (last.motion_attempts > 0) {
      result.failure = last.motion_failure;
      result.message = last.message;
    } else if (total_converged > 0) {
      result.failure = FailureClass::kInvalidGrasp;
      result.message = std::to_string(total_converged) +
                       " converged candidate(s), none valid at its pick TCP voxel" +
                       (use_critic ? " and by the pose critic" : "");
    } else {
      result.failure = FailureClass::kIk;
      result.message = "no candidate's couplings and place converged";
    }
    result.message += " (" + std::to_string(result.candidates) + " candidates)";
  }
  result.timings_s["total"] = Since(t_start);
  return result;
}

}  // namespace twinpick::planner::pickplace
