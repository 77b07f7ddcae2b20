#include "twin/given_scene_settle.h"

#include <cmath>
#include <sstream>

#include "common/input_error.h"
#include "twin/scene_settle.h"

namespace twinpick::twin {

GivenSceneSettleReport SettleGivenScene(Scene* scene, const std::string& mjcf_dir, const std::string& source,
                                        const GivenSceneSettleOptions& options) {
  if (!(options.max_time_s > 0.0 && options.max_time_s <= 10.0))
    throw InputError("scene settle options", "max_time_s", "must be in (0, 10] s");
  GivenSceneSettleReport report;
  if (scene->objects.empty()) return report;
  // Physics from the given poses, the robot pinned at its initial configuration.
  const ModelPtr model = LoadSceneModel(*scene, mjcf_dir);
  const SettleResult rest = SettleObjects(*model, options.max_time_s);
  report.sim_s = rest.steps * model->opt.timestep;
  if (rest.buffer_overflow)
    throw InputError(source, "objects", "MuJoCo's contact buffer overflowed while settling (objects interpenetrate?)");
  // Each object against the pose it was given.
  for (size_t i = 0; i < scene->objects.size(); ++i) {
    const SceneObject& o = scene->objects[i];
    const std::string field = "objects[" + std::to_string(i) + "]";
    const std::string name = o.descriptor.name.empty() ? field : "\"" + o.descriptor.name + "\"";
    const double shift_m = (rest.p_WO_m[i] - o.p_WO_m).norm();
    const double turn_deg = o.R_WO.normalized().angularDistance(rest.R_WO[i]) * 180.0 / M_PI;
    report.shift_m.push_back(shift_m);
    report.turn_deg.push_back(turn_deg);
    std::ostringstream why;
    if (rest.p_WO_m[i].z() < -0.05) {
      why << "object " << name << " falls off the table when released at the given pose";
    } else if (shift_m > options.max_shift_m || turn_deg > options.max_turn_deg) {
      why << "object " << name << " cannot stand as given: settling with physics moved it " << shift_m * 1000.0
          << " mm and turned it " << turn_deg << " deg (allowed: " << options.max_shift_m * 1000.0 << " mm, "
          << options.max_turn_deg << " deg); give a pose it rests in";
    }
    if (!why.str().empty()) throw InputError(source, field, why.str());
  }
  if (!rest.at_rest)
    throw InputError(source, "objects", "the objects were still moving after " + std::to_string(options.max_time_s) +
                                            " s of settling (fastest " + std::to_string(rest.max_linear_speed_m_s) +
                                            " m/s); give poses they rest in");
  // A scene that rests as given stays as given; otherwise the rest poses replace the given ones.
  report.kept_as_given = true;
  for (size_t i = 0; i < scene->objects.size(); ++i)
    report.kept_as_given &= report.shift_m[i] <= options.rest_shift_m && report.turn_deg[i] <= options.rest_turn_deg;
  if (report.kept_as_given) return report;
  for (size_t i = 0; i < scene->objects.size(); ++i) {
    scene->objects[i].p_WO_m = rest.p_WO_m[i];
    scene->objects[i].R_WO = rest.R_WO[i];
  }
  return report;
}

Scene LoadSettledSceneJson(const std::string& path, const std::string& mjcf_dir) {
  Scene scene = LoadSceneJson(path);
  SettleGivenScene(&scene, mjcf_dir, path);
  return scene;
}

}  // namespace twinpick::twin
