#pragma once
// The twin's physics step: MuJoCo 2.2.2's forward dynamics, then an implicit-in-velocity update
// that differentiates only the actuator and damping forces (MuJoCo >= 2.3.3's "implicitfast").
//
// MuJoCo 2.2.2's `implicit` integrator also differentiates the bias forces (RNE: Coriolis and
// centrifugal) into a dense nv x nv matrix every step: 64 % of a 5-object cell step, for terms
// that are small at the arm's speeds. What the cell needs implicitly are the stiff velocity terms:
// the servos' kv (450 N m s/rad on a 0.1 kg m^2 armature at a 2 ms step) and the joint damping.
// Those only touch the dofs of the trees that carry an actuator or damping (the robot, 15 dofs);
// the free objects' accelerations are MuJoCo's own (M^-1 of the same forces), so their update is
// exactly what the explicit part of MuJoCo's step gives. Like MuJoCo 2.2.2, the derivative is kept
// in the mass matrix's sparsity pattern; at zero velocity (where the bias derivative vanishes) the
// update equals MuJoCo's implicit step to rounding (tests/twin/physics_step_test.cc).
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <mujoco/mujoco.h>

namespace twinpick::twin {

// Which integration the twin uses for a model whose MJCF says integrator="implicit".
enum class Integrator {
  kImplicitFast,     // this file's update (the default)
  kMuJoCoImplicit,   // MuJoCo 2.2.2's own mj_step2 (RNE derivatives included)
};

// Per-model stepper: the dofs the implicit update touches, found once from the model. One per
// model and thread (it holds scratch matrices); the model must outlive it.
class PhysicsStepper {
 public:
  explicit PhysicsStepper(const mjModel& m, Integrator integrator = Integrator::kImplicitFast);

  // mj_step with this stepper's integrator.
  void Step(const mjModel& m, mjData& d);
  // mj_step2 with this stepper's integrator (after mj_step1 and the caller's controls).
  void Step2(const mjModel& m, mjData& d);

  // The dofs integrated implicitly (sorted); the rest take MuJoCo's explicit acceleration.
  const std::vector<int>& implicit_dofs() const { return block_dofs_; }
  // Steps that fell back to mj_step2 because a velocity force reached a dof outside the block.
  long fallback_steps() const { return fallback_steps_; }

 private:
  // True when every actuator and tendon velocity force at this state stays inside the block.
  bool VelocityForcesInBlock(const mjModel& m, const mjData& d) const;
  // Fill H = M_block + h * (damping - d force / d qvel) over the block.
  void AssembleBlockMatrix(const mjModel& m, const mjData& d);

  bool fast_ = false;                // false: plain mj_step2 (other integrators or the option)
  std::vector<int> block_dofs_;      // dofs integrated implicitly
  std::vector<int> block_index_;     // nv: position in block_dofs_ or -1
  std::vector<int> velocity_actuators_;  // actuators with a velocity-dependent force
  std::vector<int> damped_tendons_;      // tendons with damping > 0
  Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic> in_pattern_;  // (a, b): a == b or ancestors
  Eigen::MatrixXd H_;                // block matrix, k x k
  Eigen::LLT<Eigen::MatrixXd> llt_;  // its factorisation (storage reused)
  Eigen::VectorXd rhs_;              // block forces, k
  std::vector<mjtNum> qacc_;         // the accelerations the update integrates, nv
  long fallback_steps_ = 0;
};

}  // namespace twinpick::twin
