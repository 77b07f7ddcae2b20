#pragma once
// Test helpers: the full cell with hand-placed objects (no scene generator involved).
#include <string>

#include "twin/cell_model.h"
#include "twin/data_paths.h"

namespace twinpick::testing {

// MJCF for a free cylinder body "obj_<index>" whose origin is the centre of its base.
inline std::string CylinderObjectXml(int index, double radius_m, double height_m, double mass_kg,
                                     const std::string& pos, const std::string& quat = "1 0 0 0") {
  const std::string name = "obj_" + std::to_string(index);
  return "<worldbody><body name=\"" + name + "\" pos=\"" + pos + "\" quat=\"" + quat + "\"><freejoint/>" +
         "<geom name=\"" + name + "_geom\" type=\"cylinder\" size=\"" + std::to_string(radius_m) + " " +
         std::to_string(height_m / 2) + "\" pos=\"0 0 " + std::to_string(height_m / 2) + "\" mass=\"" +
         std::to_string(mass_kg) + "\" condim=\"4\" friction=\"0.8 0.005 0.0001\" rgba=\"0.9 0.3 0.2 1\"/>" +
         "</body></worldbody>";
}

// The cell with extra scene XML, compiled.
inline twin::ModelPtr CellWith(const std::string& scene_xml) {
  return twin::LoadCellModel(twin::MjcfDir(), scene_xml);
}

}  // namespace twinpick::testing
