#include "twin/perturbed_execution.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/Geometry>

#include "twin/cell_names.h"
#include "twin/mujoco_handles.h"

namespace twinpick::twin {
namespace {

// Lowest world z of body b's drawn geoms (mesh vertices; other geoms by their bounding radius) for the
// body pose (p_W, R_W).
double LowestZ(const mjModel& m, int b, const Eigen::Vector3d& p_W, const Eigen::Quaterniond& R_W) {
  double lowest = std::numeric_limits<double>::infinity();
  for (int g = m.body_geomadr[b]; g < m.body_geomadr[b] + m.body_geomnum[b]; ++g) {
    if (m.geom_group[g] == names::kCollisionOnlyGroup) continue;  // inside the drawn mesh
    const Eigen::Vector3d p_BG(m.geom_pos[3 * g], m.geom_pos[3 * g + 1], m.geom_pos[3 * g + 2]);
    const Eigen::Quaterniond R_BG(m.geom_quat[4 * g], m.geom_quat[4 * g + 1], m.geom_quat[4 * g + 2], m.geom_quat[4 * g + 3]);
    if (m.geom_type[g] == mjGEOM_MESH) {
      const int mesh = m.geom_dataid[g];
      for (int v = m.mesh_vertadr[mesh]; v < m.mesh_vertadr[mesh] + m.mesh_vertnum[mesh]; ++v) {
        const Eigen::Vector3d x(m.mesh_vert[3 * v], m.mesh_vert[3 * v + 1], m.mesh_vert[3 * v + 2]);
        lowest = std::min(lowest, (p_W + R_W * (p_BG + R_BG * x)).z());
      }
    } else {
      lowest = std::min(lowest, (p_W + R_W * p_BG).z() - m.geom_rbound[g]);
    }
  }
  return lowest;
}

// The free joint's qpos address of body b (-1 when it has none).
int FreeQposAdr(const mjModel& m, int b) {
  if (m.body_jntnum[b] < 1) return -1;
  const int j = m.body_jntadr[b];
  return m.jnt_type[j] == mjJNT_FREE ? m.jnt_qposadr[j] : -1;
}

// Model parameters: target mass and friction, pad friction, servo gains.
void PerturbModel(mjModel& m, const CellIndex& idx, int target_body, const Perturbation& p) {
  m.body_mass[target_body] *= p.object_mass_scale;
  for (int k = 0; k < 3; ++k) m.body_inertia[3 * target_body + k] *= p.object_mass_scale;
  if (p.object_friction >= 0.0)
    for (int g = m.body_geomadr[target_body]; g < m.body_geomadr[target_body] + m.body_geomnum[target_body]; ++g)
      m.geom_friction[3 * g] = p.object_friction;
  for (int pad : {idx.left_pad_geom, idx.right_pad_geom})
    if (pad >= 0) m.geom_friction[3 * pad] *= p.pad_friction_scale;
  // PD servo: gain kp, bias (0, -kp, -kv); both scaled.
  for (int j = 0; j < 7; ++j) {
    const int a = idx.arm_actuator[j];
    m.actuator_gainprm[mjNGAIN * a] *= p.servo_gain_scale[j];
    m.actuator_biasprm[mjNBIAS * a + 1] *= p.servo_gain_scale[j];
    m.actuator_biasprm[mjNBIAS * a + 2] *= p.servo_gain_scale[j];
  }
}

// Object poses in d: every object shifted by the camera error; the target also shifted, turned
// about z and tilted about its lowest point's height (raised so it does not sink into the table).
void PerturbObjects(const mjModel& m, mjData& d, const CellIndex& idx, int target_body, const Perturbation& p) {
  for (int b : idx.object_bodies) {
    const int adr = FreeQposAdr(m, b);
    if (adr < 0) continue;
    d.qpos[adr] += p.camera_shift_W_m.x();
    d.qpos[adr + 1] += p.camera_shift_W_m.y();
    if (b != target_body) continue;
    const Eigen::Vector3d p_W(d.qpos[adr], d.qpos[adr + 1], d.qpos[adr + 2]);
    const Eigen::Quaterniond R_W(d.qpos[adr + 3], d.qpos[adr + 4], d.qpos[adr + 5], d.qpos[adr + 6]);
    const Eigen::Vector3d axis(p.object_tilt_axis_W.x(), p.object_tilt_axis_W.y(), 0.0);
    const Eigen::Quaterniond turn(Eigen::AngleAxisd(p.object_yaw_rad, Eigen::Vector3d::UnitZ()) *
                                  Eigen::AngleAxisd(p.object_tilt_rad, axis.normalized()));
    const Eigen::Quaterniond R_new = (turn * R_W).normalized();
    Eigen::Vector3d p_new = p_W + Eigen::Vector3d(p.object_shift_W_m.x(), p.object_shift_W_m.y(), 0.0);
    p_new.z() += std::max(0.0, LowestZ(m, b, p_W, R_W) - LowestZ(m, b, p_new, R_new));
    d.qpos[adr] = p_new.x();
    d.qpos[adr + 1] = p_new.y();
    d.qpos[adr + 2] = p_new.z();
    d.qpos[adr + 3] = R_new.w();
    d.qpos[adr + 4] = R_new.x();
    d.qpos[adr + 5] = R_new.y();
    d.qpos[adr + 6] = R_new.z();
  }
}

}  // namespace

JointTrajectory PerturbPlan(const JointTrajectory& plan, const Perturbation& p) {
  // The gripper command in force at time t of the original plan (the latest knot at or before t).
  auto gripper_at = [&plan](double t) {
    double g = plan.front().gripper;
    for (const auto& k : plan) {
      if (k.t_s > t + 1e-12) break;
      g = k.gripper;
    }
    return g;
  };
  // Every original knot, delayed gripper; plus a knot where each command change now lands.
  JointTrajectory out;
  for (size_t i = 0; i < plan.size(); ++i) {
    if (i > 0 && p.gripper_delay_s > 0.0 && plan[i].gripper != plan[i - 1].gripper) {
      // The change commanded at t_i acts at t_i + delay (a knot there, q interpolated).
      const double t = plan[i].t_s + p.gripper_delay_s;
      size_t k = i;
      while (k + 1 < plan.size() && plan[k + 1].t_s <= t) ++k;
      if (k + 1 < plan.size() && t > plan[k].t_s + 1e-9) {
        const double a = (t - plan[k].t_s) / (plan[k + 1].t_s - plan[k].t_s);
        TrajectoryPoint x;
        x.t_s = t;
        for (int j = 0; j < 7; ++j) x.q_rad[j] = (1 - a) * plan[k].q_rad[j] + a * plan[k + 1].q_rad[j];
        x.gripper = plan[i].gripper;
        out.push_back(x);  // sorted below
      }
    }
    TrajectoryPoint x = plan[i];
    x.gripper = gripper_at(plan[i].t_s - p.gripper_delay_s);
    out.push_back(x);
  }
  std::stable_sort(out.begin(), out.end(), [](const TrajectoryPoint& a, const TrajectoryPoint& b) { return a.t_s < b.t_s; });
  for (auto& x : out)
    for (int j = 0; j < 7; ++j) x.q_rad[j] += p.joint_offset_rad[j];
  return out;
}

Verdict ExecutePerturbed(const mjModel& nominal, const CellIndex& idx, const JointTrajectory& plan,
                         const JudgeTask& task, const Perturbation& p, const FrameCallback& on_frame,
                         double frame_period_s) {
  ModelPtr model(mj_copyModel(nullptr, &nominal));
  mjModel& m = *model;
  const int target_body = idx.object_bodies.at(static_cast<size_t>(task.target_object));
  PerturbModel(m, idx, target_body, p);
  DataPtr data = MakeData(m);
  PerturbObjects(m, *data, idx, target_body, p);
  mj_forward(&m, data.get());
  const ExecutionResult exec = ExecuteTrajectory(m, *data, idx, PerturbPlan(plan, p), ExecutorOptions{}, on_frame,
                                                 frame_period_s);
  return JudgeOutcome(m, *data, idx, task, exec);
}

}  // namespace twinpick::twin
