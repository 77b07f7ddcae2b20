#pragma once
// Owning handles for MuJoCo's C structs: one immutable mjModel, one mjData per rollout.
#include <memory>

#include <mujoco/mujoco.h>

namespace twinpick::twin {

struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};
struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};
using ModelPtr = std::unique_ptr<mjModel, ModelDeleter>;
using DataPtr = std::unique_ptr<mjData, DataDeleter>;

// A fresh mjData for the model, reset to the model's initial state.
inline DataPtr MakeData(const mjModel& m) { return DataPtr(mj_makeData(&m)); }

}  // namespace twinpick::twin
