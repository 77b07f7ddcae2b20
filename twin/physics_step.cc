#include "twin/physics_step.h"

#include <algorithm>
#include <cmath>

namespace twinpick::twin {
namespace {

// The dof's tree: its root dof (the first ancestor without a parent).
int RootDof(const mjModel& m, int dof) {
  while (m.dof_parentid[dof] >= 0) dof = m.dof_parentid[dof];
  return dof;
}

// d force / d (actuator velocity) of actuator u at this state: the affine bias's velocity term plus
// the affine gain's velocity term times its input (the clamped control, or the activation).
double ActuatorVelocityCoefficient(const mjModel& m, const mjData& d, int u) {
  double coefficient = 0.0;
  if (m.actuator_biastype[u] == mjBIAS_AFFINE) coefficient += m.actuator_biasprm[mjNBIAS * u + 2];
  if (m.actuator_gaintype[u] == mjGAIN_AFFINE && m.actuator_gainprm[mjNGAIN * u + 2] != 0.0) {
    double input = 0.0;
    if (m.actuator_dyntype[u] == mjDYN_NONE) {
      input = d.ctrl[u];
      if (m.actuator_ctrllimited[u] && !(m.opt.disableflags & mjDSBL_CLAMPCTRL))
        input = std::clamp(input, m.actuator_ctrlrange[2 * u], m.actuator_ctrlrange[2 * u + 1]);
    } else {
      input = d.act[u - (m.nu - m.na)];
    }
    coefficient += m.actuator_gainprm[mjNGAIN * u + 2] * input;
  }
  return coefficient;
}

// Calls f(dof, value) for every non-zero of tendon t's Jacobian (sparse or dense storage).
template <typename F>
void ForEachTendonJacobianEntry(const mjModel& m, const mjData& d, int t, F&& f) {
  if (mj_isSparse(&m)) {
    const int adr = d.ten_J_rowadr[t];
    for (int k = 0; k < d.ten_J_rownnz[t]; ++k) f(d.ten_J_colind[adr + k], d.ten_J[adr + k]);
  } else {
    for (int c = 0; c < m.nv; ++c)
      if (d.ten_J[t * m.nv + c] != 0.0) f(c, d.ten_J[t * m.nv + c]);
  }
}

// The first dof on the path from body b to the world (-1: b is welded to the world).
int BodyDof(const mjModel& m, int b) {
  for (; b > 0; b = m.body_parentid[b])
    if (m.body_dofnum[b] > 0) return m.body_dofadr[b];
  return -1;
}

// Calls mark(dof) for a dof of every tree that tendon t passes through.
template <typename F>
void MarkTendonDofs(const mjModel& m, int t, F&& mark) {
  for (int w = m.tendon_adr[t]; w < m.tendon_adr[t] + m.tendon_num[t]; ++w) {
    const int id = m.wrap_objid[w];
    switch (m.wrap_type[w]) {
      case mjWRAP_JOINT: mark(m.jnt_dofadr[id]); break;
      case mjWRAP_SITE: mark(BodyDof(m, m.site_bodyid[id])); break;
      case mjWRAP_SPHERE:
      case mjWRAP_CYLINDER: mark(BodyDof(m, m.geom_bodyid[id])); break;
      default: break;
    }
  }
}

}  // namespace

PhysicsStepper::PhysicsStepper(const mjModel& m, Integrator integrator)
    : fast_(m.opt.integrator == mjINT_IMPLICIT && integrator == Integrator::kImplicitFast), block_index_(m.nv, -1),
      qacc_(m.nv, 0.0) {
  if (!fast_) return;
  // Velocity-dependent actuators and damped tendons.
  for (int u = 0; u < m.nu; ++u) {
    const bool bias_vel = m.actuator_biastype[u] == mjBIAS_AFFINE && m.actuator_biasprm[mjNBIAS * u + 2] != 0.0;
    const bool gain_vel = m.actuator_gaintype[u] == mjGAIN_AFFINE && m.actuator_gainprm[mjNGAIN * u + 2] != 0.0;
    if (bias_vel || gain_vel) velocity_actuators_.push_back(u);
  }
  for (int t = 0; t < m.ntendon; ++t)
    if (m.tendon_damping[t] > 0.0) damped_tendons_.push_back(t);

  // Seed dofs: damped dofs and one dof of every tree those actuators and tendons act on.
  std::vector<bool> seed(m.nv, false);
  for (int i = 0; i < m.nv; ++i) seed[i] = m.dof_damping[i] > 0.0;
  const auto mark = [&](int dof) {
    if (dof >= 0) seed[dof] = true;
  };
  for (int u : velocity_actuators_) {
    const int id = m.actuator_trnid[2 * u];
    switch (m.actuator_trntype[u]) {
      case mjTRN_JOINT:
      case mjTRN_JOINTINPARENT: mark(m.jnt_dofadr[id]); break;
      case mjTRN_SLIDERCRANK:
        mark(BodyDof(m, m.site_bodyid[id]));
        mark(BodyDof(m, m.site_bodyid[m.actuator_trnid[2 * u + 1]]));
        break;
      case mjTRN_TENDON: MarkTendonDofs(m, id, mark); break;
      case mjTRN_SITE: mark(BodyDof(m, m.site_bodyid[id])); break;
      default: mark(BodyDof(m, id)); break;
    }
  }
  for (int t : damped_tendons_) MarkTendonDofs(m, t, mark);

  // The block: every dof of a tree that holds a seed (M couples a tree's dofs, not trees).
  std::vector<bool> tree_in_block(m.nv, false);
  for (int i = 0; i < m.nv; ++i)
    if (seed[i]) tree_in_block[RootDof(m, i)] = true;
  for (int i = 0; i < m.nv; ++i)
    if (tree_in_block[RootDof(m, i)]) {
      block_index_[i] = static_cast<int>(block_dofs_.size());
      block_dofs_.push_back(i);
    }
  const int k = static_cast<int>(block_dofs_.size());
  // MuJoCo 2.2.2 keeps d force / d qvel in the mass matrix's pattern (a dof and its ancestors):
  // a coupling of two branches (the 2F-85's drive tendon over both drivers) is dropped there, so here too.
  in_pattern_ = Eigen::Matrix<bool, Eigen::Dynamic, Eigen::Dynamic>::Constant(k, k, false);
  for (int a = 0; a < k; ++a) {
    in_pattern_(a, a) = true;
    for (int j = m.dof_parentid[block_dofs_[a]]; j >= 0; j = m.dof_parentid[j])
      in_pattern_(a, block_index_[j]) = in_pattern_(block_index_[j], a) = true;
  }
  H_.resize(k, k);
  llt_ = Eigen::LLT<Eigen::MatrixXd>(k);
  rhs_.resize(k);
}

void PhysicsStepper::Step(const mjModel& m, mjData& d) {
  mj_step1(&m, &d);
  Step2(m, d);
}

bool PhysicsStepper::VelocityForcesInBlock(const mjModel& m, const mjData& d) const {
  for (int u : velocity_actuators_)
    for (int c = 0; c < m.nv; ++c)
      if (block_index_[c] < 0 && d.actuator_moment[u * m.nv + c] != 0.0) return false;
  bool inside = true;
  for (int t : damped_tendons_)
    ForEachTendonJacobianEntry(m, d, t, [&](int c, double) { inside = inside && block_index_[c] >= 0; });
  return inside;
}

void PhysicsStepper::AssembleBlockMatrix(const mjModel& m, const mjData& d) {
  const double h = m.opt.timestep;
  // Mass matrix over the block, from MuJoCo's sparse rows (diagonal, then the ancestors).
  H_.setZero();
  for (int a = 0; a < static_cast<int>(block_dofs_.size()); ++a) {
    const int i = block_dofs_[a];
    int adr = m.dof_Madr[i];
    H_(a, a) = d.qM[adr];
    for (int j = m.dof_parentid[i]; j >= 0; j = m.dof_parentid[j]) {
      const int b = block_index_[j];
      H_(a, b) = H_(b, a) = d.qM[++adr];
    }
  }
  // Passive damping: joints (diagonal) and tendons (J^T b J).
  if (!(m.opt.disableflags & mjDSBL_PASSIVE)) {
    for (int a = 0; a < static_cast<int>(block_dofs_.size()); ++a) H_(a, a) += h * m.dof_damping[block_dofs_[a]];
    for (int t : damped_tendons_)
      ForEachTendonJacobianEntry(m, d, t, [&](int ci, double ji) {
        ForEachTendonJacobianEntry(m, d, t, [&](int cj, double jj) {
          const int a = block_index_[ci], b = block_index_[cj];
          if (in_pattern_(a, b)) H_(a, b) += h * m.tendon_damping[t] * ji * jj;
        });
      });
  }
  // Actuators: - h * moment^T (d force / d velocity) moment.
  if (!(m.opt.disableflags & mjDSBL_ACTUATION)) {
    for (int u : velocity_actuators_) {
      const double coefficient = ActuatorVelocityCoefficient(m, d, u);
      if (coefficient == 0.0) continue;
      const mjtNum* moment = d.actuator_moment + u * m.nv;
      for (int a = 0; a < static_cast<int>(block_dofs_.size()); ++a) {
        const double ma = moment[block_dofs_[a]];
        if (ma == 0.0) continue;
        for (int b = 0; b < static_cast<int>(block_dofs_.size()); ++b)
          if (in_pattern_(a, b)) H_(a, b) -= h * coefficient * ma * moment[block_dofs_[b]];
      }
    }
  }
}

void PhysicsStepper::Step2(const mjModel& m, mjData& d) {
  // Anything this update cannot treat (another integrator, a force outside the block): MuJoCo's own.
  if (!fast_ || !VelocityForcesInBlock(m, d)) {
    if (fast_) ++fallback_steps_;
    mj_step2(&m, &d);
    return;
  }
  // Forward dynamics: the same stages as mj_step2 before it integrates.
  mj_fwdActuation(&m, &d);
  mj_fwdAcceleration(&m, &d);
  mj_fwdConstraint(&m, &d);
  mj_sensorAcc(&m, &d);
  mj_checkAcc(&m, &d);

  // Implicit block: (M - h dF/dv) qacc = qfrc_smooth + qfrc_constraint; elsewhere MuJoCo's qacc.
  std::copy(d.qacc, d.qacc + m.nv, qacc_.begin());
  if (!block_dofs_.empty()) {
    AssembleBlockMatrix(m, d);
    for (int a = 0; a < static_cast<int>(block_dofs_.size()); ++a) {
      const int i = block_dofs_[a];
      rhs_[a] = d.qfrc_smooth[i] + d.qfrc_constraint[i];
    }
    llt_.compute(H_);
    if (llt_.info() != Eigen::Success) {
      // Not positive definite (a negative damping or gain): MuJoCo's own step from here.
      ++fallback_steps_;
      mj_step2(&m, &d);
      return;
    }
    rhs_ = llt_.solve(rhs_);
    for (int a = 0; a < static_cast<int>(block_dofs_.size()); ++a) qacc_[block_dofs_[a]] = rhs_[a];
  }

  // Advance: activations (clamped where limited), velocities, positions, time; warm start.
  const double h = m.opt.timestep;
  for (int u = m.nu - m.na; u < m.nu; ++u) {
    const int j = u - (m.nu - m.na);
    d.act[j] += h * d.act_dot[j];
    if (m.actuator_actlimited[u]) d.act[j] = std::clamp(d.act[j], m.actuator_actrange[2 * u], m.actuator_actrange[2 * u + 1]);
  }
  for (int i = 0; i < m.nv; ++i) d.qvel[i] += h * qacc_[i];
  mj_integratePos(&m, d.qpos, d.qvel, h);
  d.time += h;
  std::copy(d.qacc, d.qacc + m.nv, d.qacc_warmstart);
}

}  // namespace twinpick::twin
