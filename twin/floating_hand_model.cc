#include "twin/floating_hand_model.h"

#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>

#include "twin/cell_names.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;

std::string ReadText(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path, "", "cannot open the gripper MJCF file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

// Compile main_xml with the two gripper files visible to <include> (MuJoCo's VFS, by base name).
ModelPtr CompileWithGripper(const std::string& mjcf_dir, const std::string& main_xml) {
  auto vfs = std::make_unique<mjVFS>();
  mj_defaultVFS(vfs.get());
  struct VfsGuard {
    mjVFS* v;
    ~VfsGuard() { mj_deleteVFS(v); }
  } guard{vfs.get()};
  auto add = [&](const std::string& name, const std::string& text) {
    if (mj_makeEmptyFileVFS(vfs.get(), name.c_str(), static_cast<int>(text.size())) != 0)
      throw InputError(name, "", "cannot add to MuJoCo's virtual file system");
    std::memcpy(vfs->filedata[mj_findFileVFS(vfs.get(), name.c_str())], text.data(), text.size());
  };
  for (const char* name : {"robotiq_2f85.xml", "robotiq_2f85_body.xml"})
    add(name, ReadText((fs::path(mjcf_dir) / name).string()));
  add("floating_hand.xml", main_xml);
  char error[1024] = "";
  mjModel* m = mj_loadXML("floating_hand.xml", vfs.get(), error, sizeof(error));
  if (m == nullptr) throw InputError(mjcf_dir + " (floating hand model)", "", std::string("malformed MJCF: ") + error);
  return ModelPtr(m);
}

int Require(const mjModel& m, mjtObj type, const char* name) {
  const int id = mj_name2id(&m, type, name);
  if (id < 0) throw InputError("floating hand model", name, "missing in the MJCF");
  return id;
}

}  // namespace

std::string FloatingHandMjcf(const FloatingHandModelOptions& options) {
  std::string xml =
      "<mujoco model=\"twinpick_floating_hand\">\n"
      "  <compiler angle=\"radian\" autolimits=\"true\"/>\n"
      // Same solver settings as mjcf/cell.xml (stable grasps, FACTS §2).
      "  <option timestep=\"0.002\" integrator=\"implicit\" cone=\"elliptic\" impratio=\"10\" solver=\"Newton\""
      " iterations=\"50\" tolerance=\"1e-8\" gravity=\"" +
      std::string(options.gravity ? "0 0 -9.81" : "0 0 0") +
      "\">\n    <flag multiccd=\"" + std::string(options.multi_contact ? "enable" : "disable") +
      "\"/>\n  </option>\n"
      "  <size nconmax=\"300\" njmax=\"1000\" nstack=\"1000000\"/>\n"
      "  <include file=\"robotiq_2f85.xml\"/>\n"
      "  <worldbody>\n";
  // The cell's table top (mjcf/cell.xml: same box, same friction).
  if (options.with_table)
    xml += "    <geom name=\"table_top\" type=\"box\" pos=\"0.45 0 -0.025\" size=\"0.6 0.7 0.025\""
           " friction=\"0.8 0.005 0.0001\" rgba=\"0.72 0.62 0.50 1\"/>\n";
  // Floating base: a mocap target and the hand body on a free joint, welded together below.
  xml +=
      "    <body name=\"hand_target\" mocap=\"true\"/>\n"
      "    <body name=\"hand\">\n"
      "      <freejoint name=\"hand_joint\"/>\n"
      "      <inertial pos=\"0 0 0.05\" mass=\"0.2\" diaginertia=\"0.0005 0.0005 0.0005\"/>\n"
      "      <include file=\"robotiq_2f85_body.xml\"/>\n"
      "    </body>\n"
      "  </worldbody>\n" +
      options.objects_mjcf +
      "\n  <equality>\n"
      "    <weld name=\"hand_hold\" body1=\"hand_target\" body2=\"hand\" relpose=\"0 0 0 1 0 0 0\""
      " solref=\"0.004 1\" solimp=\"0.99 0.999 0.0001 0.5 2\"/>\n"
      "  </equality>\n"
      "</mujoco>\n";
  return xml;
}

FloatingHandModel::FloatingHandModel(const std::string& mjcf_dir, const FloatingHandModelOptions& options)
    : model_(CompileWithGripper(mjcf_dir, FloatingHandMjcf(options))) {
  const mjModel& m = *model_;
  hand_body_ = Require(m, mjOBJ_BODY, "hand");
  mocap_id_ = m.body_mocapid[Require(m, mjOBJ_BODY, "hand_target")];
  const int joint = Require(m, mjOBJ_JOINT, "hand_joint");
  hand_qpos_ = m.jnt_qposadr[joint];
  hand_dof_ = m.jnt_dofadr[joint];
  gripper_actuator_ = Require(m, mjOBJ_ACTUATOR, names::kGripperActuator);
  tcp_site_ = Require(m, mjOBJ_SITE, names::kTcpSite);
  left_pad_ = Require(m, mjOBJ_GEOM, names::kLeftPadGeom);
  right_pad_ = Require(m, mjOBJ_GEOM, names::kRightPadGeom);
  left_follower_ = Require(m, mjOBJ_BODY, "gripper_left_follower");
  right_follower_ = Require(m, mjOBJ_BODY, "gripper_right_follower");
  table_geom_ = mj_name2id(&m, mjOBJ_GEOM, names::kTableGeom);
  // Hand bodies: the "hand" subtree (its root is the hand body itself).
  hand_body_mask_.assign(m.nbody, 0);
  for (int b = 1; b < m.nbody; ++b) hand_body_mask_[b] = m.body_rootid[b] == hand_body_ ? 1 : 0;
  // TCP in the hand body frame: forward kinematics with the hand at the origin (qpos0).
  DataPtr d = MakeData(m);
  mj_kinematics(&m, d.get());
  Eigen::Matrix3d R;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = d->site_xmat[9 * tcp_site_ + 3 * r + c];
  X_BH_.linear() = R;
  X_BH_.translation() = Eigen::Vector3d(d->site_xpos + 3 * tcp_site_);
}

void FloatingHandModel::SetTarget(mjData& d, const Eigen::Isometry3d& X_WH) const {
  const Eigen::Isometry3d X_WB = X_WH * X_BH_.inverse();
  const Eigen::Quaterniond q(X_WB.rotation());
  for (int a = 0; a < 3; ++a) d.mocap_pos[3 * mocap_id_ + a] = X_WB.translation()[a];
  d.mocap_quat[4 * mocap_id_ + 0] = q.w();
  d.mocap_quat[4 * mocap_id_ + 1] = q.x();
  d.mocap_quat[4 * mocap_id_ + 2] = q.y();
  d.mocap_quat[4 * mocap_id_ + 3] = q.z();
}

void FloatingHandModel::PlaceHand(mjData& d, const Eigen::Isometry3d& X_WH) const {
  SetTarget(d, X_WH);
  for (int a = 0; a < 3; ++a) d.qpos[hand_qpos_ + a] = d.mocap_pos[3 * mocap_id_ + a];
  for (int a = 0; a < 4; ++a) d.qpos[hand_qpos_ + 3 + a] = d.mocap_quat[4 * mocap_id_ + a];
  for (int a = 0; a < 6; ++a) d.qvel[hand_dof_ + a] = 0.0;
}

Eigen::Isometry3d FloatingHandModel::X_WH(const mjData& d) const {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = d.site_xmat[9 * tcp_site_ + 3 * r + c];
  X.translation() = Eigen::Vector3d(d.site_xpos + 3 * tcp_site_);
  return X;
}

double FloatingHandModel::OpeningM(const mjData& d) const {
  // Pad centre gap along the closing axis (the tcp site's y) minus both pad radii.
  const mjtNum* R = d.site_xmat + 9 * tcp_site_;
  const Eigen::Vector3d y_W(R[1], R[4], R[7]);
  const Eigen::Vector3d gap = Eigen::Vector3d(d.geom_xpos + 3 * left_pad_) - Eigen::Vector3d(d.geom_xpos + 3 * right_pad_);
  return gap.dot(y_W) - model_->geom_size[3 * left_pad_] - model_->geom_size[3 * right_pad_];
}

void FloatingHandModel::ScaleGripForce(double scale) {
  model_->actuator_forcerange[2 * gripper_actuator_] *= scale;
  model_->actuator_forcerange[2 * gripper_actuator_ + 1] *= scale;
}

void FloatingHandModel::CancelHandGravity(mjData& d) const {
  const mjModel& m = *model_;
  for (int b = 1; b < m.nbody; ++b) {
    if (!hand_body_mask_[b]) continue;
    for (int a = 0; a < 3; ++a) d.xfrc_applied[6 * b + a] = -m.body_mass[b] * m.opt.gravity[a];
  }
}

bool FloatingHandModel::IsHandBody(int body) const {
  return body >= 0 && body < static_cast<int>(hand_body_mask_.size()) && hand_body_mask_[body];
}
bool FloatingHandModel::IsHandGeom(int geom) const { return IsHandBody(model_->geom_bodyid[geom]); }

// Finger sides: the distal phalanx (pad, tip) and the proximal phalanx (a power grasp's contact).
bool FloatingHandModel::IsLeftFingerGeom(int geom) const {
  const int b = model_->geom_bodyid[geom];
  return b == left_follower_ || b == model_->body_parentid[left_follower_];
}
bool FloatingHandModel::IsRightFingerGeom(int geom) const {
  const int b = model_->geom_bodyid[geom];
  return b == right_follower_ || b == model_->body_parentid[right_follower_];
}

int FloatingHandModel::ObjectBody(int i) const {
  return mj_name2id(model_.get(), mjOBJ_BODY, (std::string(names::kObjectBodyPrefix) + std::to_string(i)).c_str());
}

}  // namespace twinpick::twin
