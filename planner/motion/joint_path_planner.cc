// Joint-space paths with OMPL 1.5: a LazyPRM roadmap in RealVectorStateSpace(7) bounded by the
// joint limits, a const validity checker on the planner's collision model, path simplification
// and a final dense re-check of the returned path.
#include <algorithm>
#include <chrono>
#include <cmath>
#include <mutex>
#include <sstream>
#include <string>
#include <vector>

#include <ompl/base/MotionValidator.h>
#include <ompl/base/ProblemDefinition.h>
#include <ompl/base/SpaceInformation.h>
#include <ompl/base/StateValidityChecker.h>
#include <ompl/base/spaces/RealVectorStateSpace.h>
#include <ompl/geometric/PathGeometric.h>
#include <ompl/geometric/PathSimplifier.h>
#include <ompl/geometric/planners/prm/LazyPRM.h>
#include <ompl/util/Console.h>
#include <ompl/util/RandomNumbers.h>

#include "planner/motion/pick_place_motion.h"
#include "common/input_error.h"

namespace twinpick::planner::motion {
namespace {

namespace ob = ompl::base;
namespace og = ompl::geometric;
using Clock = std::chrono::steady_clock;

double Seconds(Clock::time_point since) { return std::chrono::duration<double>(Clock::now() - since).count(); }

// Process-wide OMPL settings: quiet console, and the global seed (only the first call counts).
void ConfigureOmplOnce(std::uint64_t seed) {
  static std::once_flag once;
  std::call_once(once, [seed] {
    ompl::msg::setLogLevel(ompl::msg::LOG_NONE);
    ompl::RNG::setSeed(static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed));
  });
}

Vector7d ToVector(const ob::State* s) {
  const auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
  Vector7d q;
  for (int j = 0; j < 7; ++j) q[j] = rv->values[j];
  return q;
}

void FromVector(const Vector7d& q, ob::State* s) {
  auto* rv = s->as<ob::RealVectorStateSpace::StateType>();
  for (int j = 0; j < 7; ++j) rv->values[j] = q[j];
}

bool WithinLimits(const kinematics::ArmKinematics& kin, const Vector7d& q) {
  return (q - kin.q_min_rad()).minCoeff() >= 0.0 && (kin.q_max_rad() - q).minCoeff() >= 0.0;
}

// Environment pairs at env_margin_m, self pairs at self_margin_m: one early-exit InCollision at
// the smaller margin, then the kind with the larger margin on its own.
bool FramesFree(const kinematics::CollisionModel& collision, const kinematics::ArmKinematics::Frames& frames,
                double env_margin_m, double self_margin_m) {
  if (collision.InCollision(frames, std::min(env_margin_m, self_margin_m))) return false;
  if (env_margin_m > self_margin_m) return collision.ClosePairs(frames, env_margin_m).empty();
  if (self_margin_m > env_margin_m) return collision.CloseSelfPairs(frames, self_margin_m).empty();
  return true;
}

// Valid = inside the joint limits, TCP above the floor, collision-free at the margins.
// Const and free of shared scratch: safe to call from several threads.
class ArmValidityChecker : public ob::StateValidityChecker {
 public:
  ArmValidityChecker(const ob::SpaceInformationPtr& si, const kinematics::ArmKinematics& kin,
                     const kinematics::CollisionModel& collision, const PrmOptions& o)
      : ob::StateValidityChecker(si), kin_(kin), collision_(collision), env_margin_m_(o.collision_margin_m),
        self_margin_m_(o.self_margin_m), tcp_floor_z_m_(o.tcp_floor_z_m), carried_(o.carried) {}

  bool isValid(const ob::State* state) const override { return Valid(ToVector(state)); }

  bool Valid(const Vector7d& q) const {
    if (!WithinLimits(kin_, q)) return false;
    kinematics::ArmKinematics::Frames frames;
    kin_.ComputeFrames(q, &frames);
    if (frames.X_WT.translation().z() < tcp_floor_z_m_) return false;
    if (!FramesFree(collision_, frames, env_margin_m_, self_margin_m_)) return false;
    // The carried object's capsules move with the TCP.
    for (const CarriedCapsule& c : carried_.capsules_T)
      if (collision_.CapsuleInCollision(frames.X_WT * c.a_T_m, frames.X_WT * c.b_T_m, c.radius_m, carried_.margin_m,
                                        carried_.ignored_shape))
        return false;
    return true;
  }

 private:
  const kinematics::ArmKinematics& kin_;
  const kinematics::CollisionModel& collision_;
  double env_margin_m_, self_margin_m_;
  double tcp_floor_z_m_;
  CarriedObject carried_;
};

// Samples of the straight joint-space edge q1 -> q2 at <= step_rad per joint: q1 + (q2 - q1) k / n,
// k = 0..n. The motion validator and the final re-check use exactly these states.
int EdgeSteps(const Vector7d& q1, const Vector7d& q2, double step_rad) {
  return std::max(1, static_cast<int>(std::ceil((q2 - q1).cwiseAbs().maxCoeff() / step_rad)));
}
Vector7d EdgeSample(const Vector7d& q1, const Vector7d& q2, int k, int n) {
  return q1 + (q2 - q1) * (static_cast<double>(k) / n);
}

// OMPL motion validator on those samples (s1 assumed valid): s2 first, then the interior in
// bisection order, so that blocked edges are found early.
class JointStepMotionValidator : public ob::MotionValidator {
 public:
  JointStepMotionValidator(const ob::SpaceInformationPtr& si, std::shared_ptr<const ArmValidityChecker> checker,
                           double step_rad)
      : ob::MotionValidator(si), checker_(std::move(checker)), step_rad_(step_rad) {}

  bool checkMotion(const ob::State* s1, const ob::State* s2) const override {
    const Vector7d q1 = ToVector(s1), q2 = ToVector(s2);
    const int n = EdgeSteps(q1, q2, step_rad_);
    if (!checker_->Valid(q2)) return false;
    std::vector<std::pair<int, int>> intervals = {{0, n}};
    for (size_t i = 0; i < intervals.size(); ++i) {
      const auto [lo, hi] = intervals[i];
      if (hi - lo < 2) continue;
      const int mid = (lo + hi) / 2;
      if (!checker_->Valid(EdgeSample(q1, q2, mid, n))) return false;
      intervals.push_back({lo, mid});
      intervals.push_back({mid, hi});
    }
    return true;
  }

  bool checkMotion(const ob::State* s1, const ob::State* s2, std::pair<ob::State*, double>& last_valid) const override {
    const Vector7d q1 = ToVector(s1), q2 = ToVector(s2);
    const int n = EdgeSteps(q1, q2, step_rad_);
    for (int k = 1; k <= n; ++k) {
      if (checker_->Valid(EdgeSample(q1, q2, k, n))) continue;
      last_valid.second = static_cast<double>(k - 1) / n;
      if (last_valid.first != nullptr) FromVector(EdgeSample(q1, q2, k - 1, n), last_valid.first);
      return false;
    }
    return true;
  }

 private:
  std::shared_ptr<const ArmValidityChecker> checker_;
  double step_rad_;
};

// OMPL draws every sampler's and simplifier's seed from one process-wide sequence, so a second
// plan in the same process would sample differently from the first. These two take the planner's
// own seed instead: the same request gives the same roadmap and path in any process.
class SeededJointSampler : public ob::RealVectorStateSampler {
 public:
  SeededJointSampler(const ob::StateSpace* space, std::uint_fast32_t seed) : ob::RealVectorStateSampler(space) {
    rng_.setLocalSeed(seed);
  }
};
class SeededPathSimplifier : public og::PathSimplifier {
 public:
  SeededPathSimplifier(const ob::SpaceInformationPtr& si, std::uint_fast32_t seed) : og::PathSimplifier(si) {
    rng_.setLocalSeed(seed);
  }
};
// time_s of wall time, or until stop_when (when given) says stop.
ob::PlannerTerminationCondition Budget(double time_s, const std::function<bool()>& stop_when) {
  if (!stop_when) return ob::timedPlannerTerminationCondition(time_s);
  return ob::plannerOrTerminationCondition(ob::timedPlannerTerminationCondition(time_s),
                                           ob::PlannerTerminationCondition(stop_when));
}

std::uint_fast32_t OmplSeed(std::uint64_t seed) { return static_cast<std::uint_fast32_t>(seed == 0 ? 1 : seed); }

// LazyPRM with a separate roadmap-growing step whose milestones are checked (and marked valid)
// up front; edges stay lazy.
class RoadmapLazyPrm : public og::LazyPRM {
 public:
  using og::LazyPRM::LazyPRM;

  void Grow(const ob::PlannerTerminationCondition& ptc, unsigned long max_milestones) {
    if (!sampler_) sampler_ = si_->allocStateSampler();
    ob::State* work = si_->allocState();
    while (!ptc && milestoneCount() < max_milestones) {
      sampler_->sampleUniform(work);
      if (!si_->isValid(work)) continue;
      const Vertex v = addMilestone(si_->cloneState(work));
      vertexValidityProperty_[v] = VALIDITY_TRUE;
    }
    si_->freeState(work);
  }
};

void CheckOptions(const PrmOptions& o) {
  const auto check = [](bool ok, const char* field, const char* range) {
    if (!ok) throw twinpick::InputError("prm options", field, range);
  };
  check(o.roadmap_time_s >= 0.0 && o.roadmap_time_s <= 600.0, "roadmap_time_s", "must be in [0, 600] s");
  check(o.solve_time_s > 0.0 && o.solve_time_s <= 600.0, "solve_time_s", "must be in (0, 600] s");
  check(o.collision_margin_m >= 0.0 && o.collision_margin_m < 0.5, "collision_margin_m", "must be in [0, 0.5) m");
  check(o.edge_resolution_rad > 1e-4 && o.edge_resolution_rad <= 0.5, "edge_resolution_rad", "must be in (0.0001, 0.5] rad");
  check(!std::isnan(o.tcp_floor_z_m), "tcp_floor_z_m", "must not be NaN");
  check(o.roadmap_milestones >= 0, "roadmap_milestones", "must be >= 0");
  check(o.self_margin_m >= 0.0 && o.self_margin_m < 0.5, "self_margin_m", "must be in [0, 0.5) m");
}

std::string Mm(double m) {
  std::ostringstream s;
  s.precision(1);
  s << std::fixed << m * 1000.0;
  return s.str();
}

}  // namespace

bool ConfigurationFree(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                       const Vector7d& q_rad, double env_margin_m, double self_margin_m) {
  if (!WithinLimits(kin, q_rad)) return false;
  kinematics::ArmKinematics::Frames frames;
  kin.ComputeFrames(q_rad, &frames);
  return FramesFree(collision, frames, env_margin_m, self_margin_m);
}

// Why the validity test refuses q: the arm's pairs, the TCP floor, the carried object.
static std::string WhyInvalid(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                              const Vector7d& q, const PrmOptions& o) {
  std::string why = DescribeCollision(kin, collision, q, o.collision_margin_m, o.self_margin_m);
  const auto add = [&why](const std::string& part) { why += (why.empty() ? "" : "; ") + part; };
  const Eigen::Isometry3d X_WT = kin.TcpPose(q);
  if (X_WT.translation().z() < o.tcp_floor_z_m) add("TCP below the floor");
  for (const CarriedCapsule& c : o.carried.capsules_T)
    if (collision.CapsuleInCollision(X_WT * c.a_T_m, X_WT * c.b_T_m, c.radius_m, o.carried.margin_m, o.carried.ignored_shape))
      add("the carried object (its covering capsule) within " + std::to_string(o.carried.margin_m * 1000.0).substr(0, 4) +
          " mm of the environment");
  return why;
}

std::string DescribeCollision(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                              const Vector7d& q_rad, double env_margin_m, double self_margin_m) {
  std::vector<std::string> parts;
  for (int j = 0; j < 7; ++j)
    if (q_rad[j] < kin.q_min_rad()[j] || q_rad[j] > kin.q_max_rad()[j])
      parts.push_back("joint " + std::to_string(j + 1) + " outside its range");
  kinematics::ArmKinematics::Frames frames;
  kin.ComputeFrames(q_rad, &frames);
  const auto& proxies = kin.proxies();
  for (const auto& p : collision.ClosePairs(frames, env_margin_m))
    parts.push_back(proxies[p.proxy].geom_name + " vs " + collision.shape_name(p.shape) + " at " + Mm(p.distance_m) + " mm");
  for (const auto& p : collision.CloseSelfPairs(frames, self_margin_m))
    parts.push_back("self " + proxies[p.proxy_a].geom_name + " vs " + proxies[p.proxy_b].geom_name + " at " +
                    Mm(p.distance_m) + " mm");
  std::string out;
  for (size_t i = 0; i < parts.size(); ++i) out += (i ? "; " : "") + parts[i];
  if (out.empty() && !FramesFree(collision, frames, env_margin_m, self_margin_m)) out = "in collision (pair not named)";
  return out;
}

struct JointPathPlanner::Impl {
  const kinematics::ArmKinematics& kin;
  const kinematics::CollisionModel& collision;
  PrmOptions options;
  ob::SpaceInformationPtr si;
  std::shared_ptr<ArmValidityChecker> checker;
  std::shared_ptr<RoadmapLazyPrm> prm;
  double resolution_fraction = 0.0;

  Impl(const kinematics::ArmKinematics& k, const kinematics::CollisionModel& c, const PrmOptions& o)
      : kin(k), collision(c), options(o) {
    CheckOptions(o);
    ConfigureOmplOnce(o.seed);
    // The space: 7 joints bounded by their limits.
    auto space = std::make_shared<ob::RealVectorStateSpace>(7);
    ob::RealVectorBounds bounds(7);
    for (int j = 0; j < 7; ++j) {
      bounds.setLow(j, kin.q_min_rad()[j]);
      bounds.setHigh(j, kin.q_max_rad()[j]);
    }
    space->setBounds(bounds);
    const std::uint_fast32_t seed = OmplSeed(o.seed);
    space->setStateSamplerAllocator(
        [seed](const ob::StateSpace* s) { return std::make_shared<SeededJointSampler>(s, seed); });
    si = std::make_shared<ob::SpaceInformation>(space);
    checker = std::make_shared<ArmValidityChecker>(si, kin, collision, o);
    si->setStateValidityChecker(checker);
    // Edge checks every edge_resolution_rad per joint (our motion validator); OMPL's own
    // resolution (used e.g. for path interpolation) is set to the same step relative to the extent.
    resolution_fraction = o.edge_resolution_rad / space->getMaximumExtent();
    si->setStateValidityCheckingResolution(resolution_fraction);
    si->setMotionValidator(std::make_shared<JointStepMotionValidator>(si, checker, o.edge_resolution_rad));
    si->setup();
    // The planner needs a problem definition before setup (its cost objective comes from it).
    prm = std::make_shared<RoadmapLazyPrm>(si);
    prm->setProblemDefinition(std::make_shared<ob::ProblemDefinition>(si));
    prm->setup();
  }

  // Every state along the path at <= edge_resolution_rad per joint is valid.
  bool DenseCheck(const std::vector<Vector7d>& path, std::string* why) const {
    for (size_t i = 0; i + 1 < path.size(); ++i) {
      const int n = EdgeSteps(path[i], path[i + 1], options.edge_resolution_rad);
      for (int k = 0; k <= n; ++k) {
        const Vector7d q = EdgeSample(path[i], path[i + 1], k, n);
        if (!checker->Valid(q)) {
          *why = "dense re-check failed on segment " + std::to_string(i) + " at " + std::to_string(k) + "/" +
                 std::to_string(n) + ": " + DescribeCollision(kin, collision, q, options.collision_margin_m, options.self_margin_m);
          return false;
        }
      }
    }
    return true;
  }
};

JointPathPlanner::JointPathPlanner(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                                   const PrmOptions& options)
    : impl_(std::make_unique<Impl>(kin, collision, options)) {}

JointPathPlanner::~JointPathPlanner() = default;

int JointPathPlanner::GrowRoadmap(double time_s) {
  const unsigned long cap = impl_->prm->milestoneCount() + static_cast<unsigned long>(impl_->options.roadmap_milestones);
  if (time_s > 0.0 && impl_->options.roadmap_milestones > 0) impl_->prm->Grow(Budget(time_s, impl_->options.stop_when), cap);
  return roadmap_vertices();
}

void JointPathPlanner::ResetValidity() { impl_->prm->clearValidity(); }

int JointPathPlanner::roadmap_vertices() const { return static_cast<int>(impl_->prm->milestoneCount()); }

PrmResult JointPathPlanner::Plan(const Vector7d& q_from, const Vector7d& q_to) {
  const auto t0 = Clock::now();
  Impl& im = *impl_;
  PrmResult result;
  const auto finish = [&](bool ok, const std::string& message) {
    result.ok = ok;
    result.message = message;
    result.planning_time_s = Seconds(t0);
    result.roadmap_vertices = roadmap_vertices();
    return result;
  };
  if (!q_from.allFinite() || !q_to.allFinite()) throw twinpick::InputError("prm query", "q_from/q_to", "must be finite");

  // Start and goal must be valid themselves; say which pair is the problem.
  if (!im.checker->Valid(q_from))
    return finish(false, "start configuration invalid: " + WhyInvalid(im.kin, im.collision, q_from, im.options));
  if (!im.checker->Valid(q_to))
    return finish(false, "goal configuration invalid: " + WhyInvalid(im.kin, im.collision, q_to, im.options));

  ob::ScopedState<> from(im.si->getStateSpace()), to(im.si->getStateSpace());
  FromVector(q_from, from.get());
  FromVector(q_to, to.get());

  // The straight joint-space motion first: no roadmap needed when it is free.
  std::vector<Vector7d> path;
  if (im.si->checkMotion(from.get(), to.get())) {
    path = {q_from, q_to};
  } else {
    // Roadmap query (the roadmap is grown on first need).
    if (roadmap_vertices() == 0) GrowRoadmap(im.options.roadmap_time_s);
    auto pdef = std::make_shared<ob::ProblemDefinition>(im.si);
    pdef->setStartAndGoalStates(from, to);
    im.prm->clearQuery();
    im.prm->setProblemDefinition(pdef);
    const ob::PlannerStatus status = im.prm->solve(Budget(im.options.solve_time_s, im.options.stop_when));
    if (status != ob::PlannerStatus::EXACT_SOLUTION || !pdef->hasExactSolution()) {
      std::ostringstream m;
      m << "no joint path within " << im.options.solve_time_s << " s (" << status.asString() << ", roadmap "
        << roadmap_vertices() << " milestones)";
      return finish(false, m.str());
    }
    og::PathGeometric geometric = *pdef->getSolutionPath()->as<og::PathGeometric>();
    // Simplify (shortcut, vertex reduction, B-spline smoothing); keep the raw path if it fails.
    if (im.options.simplify) {
      og::PathGeometric simplified = geometric;
      SeededPathSimplifier simplifier(im.si, OmplSeed(im.options.seed));
      if (simplifier.simplifyMax(simplified) && simplified.check()) geometric = simplified;
    }
    for (std::size_t i = 0; i < geometric.getStateCount(); ++i) path.push_back(ToVector(geometric.getState(i)));
    path.front() = q_from;  // exact endpoints (the planner copies them)
    path.back() = q_to;
  }

  // Final dense re-check at the edge resolution per joint.
  std::string why;
  if (!im.DenseCheck(path, &why)) return finish(false, why);
  result.q_path = std::move(path);
  return finish(true, result.q_path.size() == 2 ? "direct joint-space motion" :
                          "roadmap path with " + std::to_string(result.q_path.size()) + " waypoints");
}

PrmResult PlanJointPath(const kinematics::ArmKinematics& kin, const kinematics::CollisionModel& collision,
                        const Vector7d& q_from, const Vector7d& q_to, const PrmOptions& options) {
  const auto t0 = Clock::now();
  JointPathPlanner planner(kin, collision, options);
  PrmResult result = planner.Plan(q_from, q_to);
  result.planning_time_s = Seconds(t0);
  return result;
}

}  // namespace twinpick::planner::motion
