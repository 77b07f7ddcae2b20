#pragma once
// Loading the cell's MJCF (mjcf/*.xml) plus a scene's extra XML into one mjModel, and
// resolving the named parts every module needs.
#include <array>
#include <string>
#include <vector>

#include "twin/mujoco_handles.h"

namespace twinpick::twin {

// Compile mjcf_dir/cell.xml together with scene_xml_body (MJCF elements such as <asset> and
// <worldbody> blocks, inserted inside the top-level <mujoco>). Every *.xml in mjcf_dir is
// visible to <include>. Throws InputError naming the file and MuJoCo's message on failure.
ModelPtr LoadCellModel(const std::string& mjcf_dir, const std::string& scene_xml_body = "");

// Compile one standalone MJCF file (tests, user models). Throws InputError on failure.
ModelPtr LoadMjcfFile(const std::string& path);

// Compile MJCF text held in memory (unit tests). Throws InputError on failure.
ModelPtr LoadMjcfString(const std::string& xml, const std::string& label = "<string>");

// Ids of the named parts of the cell (see twin/cell_names.h). Built once per model.
struct CellIndex {
  std::array<int, 7> arm_joint{};     // joint ids
  std::array<int, 7> arm_qpos{};      // qpos addresses of the arm joints
  std::array<int, 7> arm_dof{};       // dof (qvel) addresses of the arm joints
  std::array<int, 7> arm_actuator{};  // actuator ids
  int gripper_actuator = -1;
  // qpos of the 2F-85's joints: left driver, coupler, spring link, follower, then the right ones
  // (-1 in a model without them).
  std::array<int, 8> finger_qpos{-1, -1, -1, -1, -1, -1, -1, -1};
  int tcp_site = -1;
  int flange_site = -1;
  int left_pad_geom = -1;
  int right_pad_geom = -1;
  int table_geom = -1;
  int rack_body = -1;
  int rack_place_site = -1;
  int pick_camera = -1;
  int rack_camera = -1;
  int overview_camera = -1;
  std::vector<int> object_bodies;    // bodies "obj_<i>" in index order
  std::vector<int> obstacle_bodies;  // bodies "obstacle_<i>"
  std::vector<int> robot_bodies;     // every arm (panda_link*) and gripper (gripper_*) body

  // Resolve every name; throws InputError("<model>", name, ...) when one is missing.
  static CellIndex Resolve(const mjModel& m);

  // True when body b is part of the arm (panda_link*) or the gripper (gripper_*).
  bool IsRobotBody(const mjModel& m, int body) const;
  bool IsGripperBody(const mjModel& m, int body) const;
};

// Stable fingerprint of a compiled model (FNV-1a over its binary mj_saveModel image), hex.
std::string ModelHash(const mjModel& m);

}  // namespace twinpick::twin
