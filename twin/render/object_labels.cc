#include "twin/render/object_labels.h"

#include <string>

#include "twin/cell_names.h"
#include "common/input_error.h"

namespace twinpick::render {

int ObjectIndexOfBodyName(const char* name) {
  if (name == nullptr) return -1;
  const std::string text(name);
  const std::string prefix = twin::names::kObjectBodyPrefix;
  if (text.size() <= prefix.size() || text.compare(0, prefix.size(), prefix) != 0) return -1;
  // Digits only after the prefix; cap the length so the value fits an int.
  const std::string digits = text.substr(prefix.size());
  if (digits.size() > 9) return -1;
  for (char c : digits) {
    if (c < '0' || c > '9') return -1;
  }
  return std::stoi(digits);
}

std::vector<std::uint16_t> BodyObjectLabels(const mjModel& m) {
  std::vector<std::uint16_t> labels(m.nbody, 0);
  for (int b = 1; b < m.nbody; ++b) {
    // Walk up to the world; the nearest "obj_<i>" ancestor (or the body itself) decides.
    for (int a = b; a > 0; a = m.body_parentid[a]) {
      const int index = ObjectIndexOfBodyName(mj_id2name(&m, mjOBJ_BODY, a));
      if (index < 0) continue;
      if (index > 65534) {
        throw twinpick::InputError("<model>", mj_id2name(&m, mjOBJ_BODY, a),
                               "object index must be in [0, 65534] to fit a 16-bit label");
      }
      labels[b] = static_cast<std::uint16_t>(index + 1);
      break;
    }
  }
  return labels;
}

}  // namespace twinpick::render
