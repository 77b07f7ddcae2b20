#pragma once
// The 2F-85 on a 6-DoF floating base, without the arm (docs/datagen.md, "floating hand").
// Base: body "hand" on a free joint, held by a stiff weld to the mocap body "hand_target"; moving
// the mocap moves the hand along a physical path (contacts push back through the weld), and the
// hand's own weight is cancelled each step (xfrc_applied), so only the objects feel gravity.
// The gripper bodies, defaults, equalities and actuator come from mjcf/robotiq_2f85*.xml.
// Frames: W world, H hand = TCP frame (the "tcp" site: z approach, y closing axis), B hand body.
#include <string>
#include <vector>

#include <Eigen/Core>
#include <Eigen/Geometry>
#include <mujoco/mujoco.h>

#include "twin/mujoco_handles.h"

namespace twinpick::twin {

struct FloatingHandModelOptions {
  bool gravity = true;        // gravity on the objects (the hand's weight is always cancelled)
  bool with_table = true;     // the cell's table (top face z = 0)
  std::string objects_mjcf;   // <asset>/<worldbody> fragment with the objects (SceneToMjcf...)
  bool multi_contact = true;  // multiccd (several contacts per convex pair: objects resting on the table)
};

// The MJCF text of the floating hand model; includes robotiq_2f85*.xml from mjcf_dir.
std::string FloatingHandMjcf(const FloatingHandModelOptions& options);

// A compiled floating-hand model and the ids the simulations need.
class FloatingHandModel {
 public:
  // Throws InputError naming mjcf_dir when the gripper files are missing or the MJCF is malformed.
  FloatingHandModel(const std::string& mjcf_dir, const FloatingHandModelOptions& options);

  const mjModel& model() const { return *model_; }
  const Eigen::Isometry3d& X_BH() const { return X_BH_; }  // TCP in the hand body frame

  // Put the hand (mocap target and free body) at TCP pose X_WH with zero velocity; no mj_forward.
  void PlaceHand(mjData& d, const Eigen::Isometry3d& X_WH) const;
  // Move only the mocap target to TCP pose X_WH (the weld pulls the hand there).
  void SetTarget(mjData& d, const Eigen::Isometry3d& X_WH) const;
  // The TCP pose now (needs current kinematics).
  Eigen::Isometry3d X_WH(const mjData& d) const;
  // Gripper command: 0 open .. 1 closed.
  void CommandGripper(mjData& d, double command) const { d.ctrl[gripper_actuator_] = command; }
  // Distance between the pads' inner faces [m] (needs current kinematics).
  double OpeningM(const mjData& d) const;
  // Scale the gripper actuator's force limit (the grip force) by `scale` (> 0).
  void ScaleGripForce(double scale);
  // Cancel the hand's weight: xfrc_applied on every hand body (call once after mj_resetData).
  void CancelHandGravity(mjData& d) const;

  bool IsHandGeom(int geom) const;
  bool IsHandBody(int body) const;
  bool IsLeftFingerGeom(int geom) const;   // a geom of the left (+y) finger's distal phalanx
  bool IsRightFingerGeom(int geom) const;
  int BodyOfGeom(int geom) const { return model_->geom_bodyid[geom]; }
  int ObjectBody(int i) const;             // body "obj_<i>", -1 when absent
  int hand_body() const { return hand_body_; }
  int table_geom() const { return table_geom_; }

 private:
  ModelPtr model_;
  Eigen::Isometry3d X_BH_ = Eigen::Isometry3d::Identity();
  int hand_body_ = -1, mocap_id_ = -1, hand_qpos_ = -1, hand_dof_ = -1;
  int gripper_actuator_ = -1, tcp_site_ = -1, left_pad_ = -1, right_pad_ = -1, table_geom_ = -1;
  int left_follower_ = -1, right_follower_ = -1;
  std::vector<char> hand_body_mask_;       // per body: part of the floating hand
};

// Contacts (dist < -tolerance_m) between a hand geom and a geom for which accept(geom) holds;
// returns the first such other geom, or -1.
template <typename Accept>
int FirstHandContact(const FloatingHandModel& hand, const mjData& d, double tolerance_m, Accept accept) {
  for (int c = 0; c < d.ncon; ++c) {
    const mjContact& con = d.contact[c];
    if (con.dist >= -tolerance_m) continue;
    const bool h1 = hand.IsHandGeom(con.geom1), h2 = hand.IsHandGeom(con.geom2);
    if (h1 == h2) continue;
    const int other = h1 ? con.geom2 : con.geom1;
    if (accept(other)) return other;
  }
  return -1;
}

}  // namespace twinpick::twin
