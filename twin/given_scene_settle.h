#pragma once
// A scene given as JSON (a user's layout, user meshes) is settled with physics before anything
// plans against it, as generated scenes are: every object takes the pose it comes to rest in,
// and an object that cannot keep (roughly) the pose it was given is an input error naming it.
#include <string>
#include <vector>

#include "twin/scene.h"

namespace twinpick::twin {

struct GivenSceneSettleOptions {
  double max_time_s = 2.0;        // physics time allowed to come to rest
  double max_shift_m = 0.02;      // an object that moves farther than this cannot stand as given
  double max_turn_deg = 10.0;     // ... or turns more than this
  double rest_shift_m = 0.001;    // every object within this ...
  double rest_turn_deg = 1.0;     // ... and this of its given pose: the scene rests as given (kept bit for bit)
};

struct GivenSceneSettleReport {
  std::vector<double> shift_m;    // per object: how far its origin moved while settling
  std::vector<double> turn_deg;   // per object: how far it turned
  double sim_s = 0.0;             // physics time used
  bool kept_as_given = false;     // the given poses were rest poses and were kept
};

// Settles scene->objects in place: the rest poses replace the given ones, unless every object
// already rests as given (a saved or generated scene: then nothing changes, so plans made for it
// keep their model hash). Throws
// InputError(source, "objects[i]", why) when object i moved or turned beyond the limits, left
// the table, or was still moving after max_time_s; the scene is then left unchanged.
GivenSceneSettleReport SettleGivenScene(Scene* scene, const std::string& mjcf_dir, const std::string& source,
                                        const GivenSceneSettleOptions& options = {});

// LoadSceneJson(path), then SettleGivenScene (errors name the file): the scene every command
// that takes --scene plans, replays or validates against.
Scene LoadSettledSceneJson(const std::string& path, const std::string& mjcf_dir);

}  // namespace twinpick::twin
