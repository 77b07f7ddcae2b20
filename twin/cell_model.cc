#include "twin/cell_model.h"

#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "twin/cell_names.h"
#include "twin/flat_face_contacts.h"
#include "common/input_error.h"

namespace twinpick::twin {
namespace {

namespace fs = std::filesystem;

// Owns an mjVFS on the heap (it is large) and frees its buffers on exit.
class Vfs {
 public:
  Vfs() : vfs_(new mjVFS) { mj_defaultVFS(vfs_.get()); }
  ~Vfs() { mj_deleteVFS(vfs_.get()); }
  Vfs(const Vfs&) = delete;
  Vfs& operator=(const Vfs&) = delete;

  // Add an in-memory file under its base name.
  void Add(const std::string& name, const std::string& text) {
    if (mj_makeEmptyFileVFS(vfs_.get(), name.c_str(), static_cast<int>(text.size())) != 0)
      throw InputError(name, "", "cannot add to MuJoCo's virtual file system (full or repeated name)");
    const int i = mj_findFileVFS(vfs_.get(), name.c_str());
    std::memcpy(vfs_->filedata[i], text.data(), text.size());
  }
  mjVFS* get() { return vfs_.get(); }

 private:
  std::unique_ptr<mjVFS> vfs_;
};

std::string ReadTextFile(const fs::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(path.string(), "", "cannot open file");
  std::ostringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

ModelPtr Compile(Vfs& vfs, const std::string& main_name, const std::string& label) {
  InstallFlatFaceContacts();  // before any model can step (twin/flat_face_contacts.h)
  char error[1024] = "";
  mjModel* m = mj_loadXML(main_name.c_str(), vfs.get(), error, sizeof(error));
  if (m == nullptr) throw InputError(label, "", std::string("malformed MJCF: ") + error);
  return ModelPtr(m);
}

int FindId(const mjModel& m, mjtObj type, const std::string& name, const char* kind) {
  const int id = mj_name2id(&m, type, name.c_str());
  if (id < 0) throw InputError("cell model", name, std::string("missing ") + kind + " in the MJCF");
  return id;
}

bool BodyNameStartsWith(const mjModel& m, int body, const char* prefix) {
  const char* name = mj_id2name(&m, mjOBJ_BODY, body);
  return name != nullptr && std::strncmp(name, prefix, std::strlen(prefix)) == 0;
}

}  // namespace

ModelPtr LoadCellModel(const std::string& mjcf_dir, const std::string& scene_xml_body) {
  // Every cell file goes into the VFS so that <include> finds it by base name.
  Vfs vfs;
  if (!fs::is_directory(mjcf_dir)) throw InputError(mjcf_dir, "", "MJCF directory does not exist");
  for (const auto& entry : fs::directory_iterator(mjcf_dir)) {
    if (entry.path().extension() == ".xml")
      vfs.Add(entry.path().filename().string(), ReadTextFile(entry.path()));
  }
  if (!fs::exists(fs::path(mjcf_dir) / "cell.xml"))
    throw InputError(mjcf_dir + "/cell.xml", "", "cell model file not found");
  // The scene file wraps the cell and adds the scene's own elements.
  const std::string scene = "<mujoco model=\"twinpick_scene\">\n  <include file=\"cell.xml\"/>\n" +
                            scene_xml_body + "\n</mujoco>\n";
  vfs.Add("twinpick_scene.xml", scene);
  return Compile(vfs, "twinpick_scene.xml", mjcf_dir + "/cell.xml (+ scene)");
}

ModelPtr LoadMjcfFile(const std::string& path) {
  char error[1024] = "";
  if (!fs::exists(path)) throw InputError(path, "", "MJCF file not found");
  InstallFlatFaceContacts();
  mjModel* m = mj_loadXML(path.c_str(), nullptr, error, sizeof(error));
  if (m == nullptr) throw InputError(path, "", std::string("malformed MJCF: ") + error);
  return ModelPtr(m);
}

ModelPtr LoadMjcfString(const std::string& xml, const std::string& label) {
  Vfs vfs;
  vfs.Add("model.xml", xml);
  return Compile(vfs, "model.xml", label);
}

CellIndex CellIndex::Resolve(const mjModel& m) {
  CellIndex idx;
  // Arm joints and actuators, numbered 1..7.
  for (int i = 0; i < names::kArmDof; ++i) {
    const std::string n = std::to_string(i + 1);
    idx.arm_joint[i] = FindId(m, mjOBJ_JOINT, names::kArmJointPrefix + n, "arm joint");
    idx.arm_qpos[i] = m.jnt_qposadr[idx.arm_joint[i]];
    idx.arm_dof[i] = m.jnt_dofadr[idx.arm_joint[i]];
    idx.arm_actuator[i] = FindId(m, mjOBJ_ACTUATOR, names::kArmActuatorPrefix + n, "arm actuator");
  }
  // Gripper, sites, environment and cameras.
  idx.gripper_actuator = FindId(m, mjOBJ_ACTUATOR, names::kGripperActuator, "gripper actuator");
  idx.tcp_site = FindId(m, mjOBJ_SITE, names::kTcpSite, "site");
  idx.flange_site = FindId(m, mjOBJ_SITE, names::kFlangeSite, "site");
  idx.left_pad_geom = FindId(m, mjOBJ_GEOM, names::kLeftPadGeom, "pad geom");
  idx.right_pad_geom = FindId(m, mjOBJ_GEOM, names::kRightPadGeom, "pad geom");
  idx.table_geom = FindId(m, mjOBJ_GEOM, names::kTableGeom, "geom");
  idx.rack_body = FindId(m, mjOBJ_BODY, names::kRackBody, "body");
  idx.rack_place_site = FindId(m, mjOBJ_SITE, names::kRackPlaceSite, "site");
  idx.pick_camera = FindId(m, mjOBJ_CAMERA, names::kPickCamera, "camera");
  idx.rack_camera = FindId(m, mjOBJ_CAMERA, names::kRackCamera, "camera");
  idx.overview_camera = FindId(m, mjOBJ_CAMERA, names::kOverviewCamera, "camera");
  // Scene objects and obstacles are numbered densely from 0.
  for (int i = 0;; ++i) {
    const int b = mj_name2id(&m, mjOBJ_BODY, (names::kObjectBodyPrefix + std::to_string(i)).c_str());
    if (b < 0) break;
    idx.object_bodies.push_back(b);
  }
  for (int i = 0;; ++i) {
    const int b = mj_name2id(&m, mjOBJ_BODY, (names::kObstacleBodyPrefix + std::to_string(i)).c_str());
    if (b < 0) break;
    idx.obstacle_bodies.push_back(b);
  }
  for (int b = 1; b < m.nbody; ++b)
    if (idx.IsRobotBody(m, b)) idx.robot_bodies.push_back(b);
  // The finger joints (logged for the replay); a model without them keeps -1.
  const char* kFingerJoints[8] = {"gripper_left_driver",  "gripper_left_coupler",  "gripper_left_spring_link",  "gripper_left_follower",
                                  "gripper_right_driver", "gripper_right_coupler", "gripper_right_spring_link", "gripper_right_follower"};
  for (int k = 0; k < 8; ++k) {
    const int j = mj_name2id(&m, mjOBJ_JOINT, kFingerJoints[k]);
    idx.finger_qpos[k] = j >= 0 ? m.jnt_qposadr[j] : -1;
  }
  return idx;
}

bool CellIndex::IsRobotBody(const mjModel& m, int body) const {
  return BodyNameStartsWith(m, body, names::kArmBodyPrefix) || IsGripperBody(m, body);
}

bool CellIndex::IsGripperBody(const mjModel& m, int body) const {
  return BodyNameStartsWith(m, body, names::kGripperBodyPrefix);
}

std::string ModelHash(const mjModel& m) {
  // Serialise the compiled model and hash the bytes.
  const int size = mj_sizeModel(&m);
  std::string buffer(static_cast<size_t>(size), '\0');
  mj_saveModel(&m, nullptr, buffer.data(), size);
  std::uint64_t h = 1469598103934665603ULL;
  for (unsigned char c : buffer) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  char hex[17];
  std::snprintf(hex, sizeof(hex), "%016llx", static_cast<unsigned long long>(h));
  return hex;
}

}  // namespace twinpick::twin
