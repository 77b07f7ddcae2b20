// Weights file: save (atomically) and GraspNetworks::Load with version and shape checks.
#include "planner/learning/weights_file.h"

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "planner/learning/grasp_networks_impl.h"
#include "twin/atomic_file.h"
#include "common/input_error.h"

namespace twinpick::planner::learning {

namespace {

using internal::GraspModel;

std::string ShapeText(c10::IntArrayRef sizes) {
  std::ostringstream s;
  s << "[";
  for (size_t i = 0; i < sizes.size(); ++i) s << (i ? ", " : "") << sizes[i];
  s << "]";
  return s.str();
}

// Every parameter and buffer with its module path.
std::vector<std::pair<std::string, torch::Tensor>> NamedTensors(GraspModel& model) {
  std::vector<std::pair<std::string, torch::Tensor>> out;
  for (const auto& p : model->named_parameters(true)) out.emplace_back(p.key(), p.value());
  for (const auto& b : model->named_buffers(true)) out.emplace_back(b.key(), b.value());
  return out;
}

void Write(const GraspNetworks& nets, const ModelInfo& info, const std::string& path, const WeightsFileDefect& defect) {
  const auto* impl = dynamic_cast<const internal::TorchGraspNetworks*>(&nets);
  if (impl == nullptr) throw std::logic_error("SaveGraspNetworks: networks not created by twinpick_learning");
  torch::serialize::OutputArchive archive;
  archive.write("format_version", c10::IValue(static_cast<int64_t>(defect.format_version)));
  archive.write("info.joint_training", c10::IValue(info.joint_training));
  archive.write("info.bin_conditioning", c10::IValue(info.bin_conditioning));
  archive.write("info.epochs", c10::IValue(static_cast<int64_t>(info.epochs)));
  archive.write("info.training_samples", c10::IValue(static_cast<int64_t>(info.training_samples)));
  archive.write("info.dataset", c10::IValue(info.dataset));
  archive.write("info.pose_critic", c10::IValue(info.pose_critic));
  torch::NoGradGuard no_grad;
  for (auto& [name, tensor] : NamedTensors(impl->model())) {
    if (name == defect.omit_tensor) continue;
    torch::Tensor t = tensor.detach().clone();
    if (name == defect.reshape_tensor) {
      std::vector<int64_t> sizes = t.sizes().vec();
      sizes[0] += 1;
      t = torch::zeros(sizes);
    }
    archive.write(name, t);
  }
  // Temp file in the same folder, then rename.
  const std::string temp = twin::TempSiblingName(path);
  try {
    archive.save_to(temp);
  } catch (const c10::Error& e) {
    std::remove(temp.c_str());
    throw twinpick::InputError(path, "", std::string("cannot write the weights file: ") + e.what_without_backtrace());
  }
  std::error_code ec;
  std::filesystem::rename(temp, path, ec);
  if (ec) {
    std::remove(temp.c_str());
    throw twinpick::InputError(path, "", "cannot rename the weights file into place: " + ec.message());
  }
}

template <class T>
T ReadScalar(torch::serialize::InputArchive& archive, const std::string& path, const std::string& key);

template <>
std::int64_t ReadScalar<std::int64_t>(torch::serialize::InputArchive& archive, const std::string& path,
                                      const std::string& key) {
  c10::IValue v;
  if (!archive.try_read(key, v) || !v.isInt()) throw twinpick::InputError(path, key, "missing or not an integer");
  return v.toInt();
}
template <>
bool ReadScalar<bool>(torch::serialize::InputArchive& archive, const std::string& path, const std::string& key) {
  c10::IValue v;
  if (!archive.try_read(key, v) || !v.isBool()) throw twinpick::InputError(path, key, "missing or not a boolean");
  return v.toBool();
}
template <>
std::string ReadScalar<std::string>(torch::serialize::InputArchive& archive, const std::string& path,
                                    const std::string& key) {
  c10::IValue v;
  if (!archive.try_read(key, v) || !v.isString()) throw twinpick::InputError(path, key, "missing or not a string");
  return v.toStringRef();
}

}  // namespace

namespace internal {
void SaveNetworksImpl(const GraspNetworks& nets, const ModelInfo& info, const std::string& path) {
  Write(nets, info, path, WeightsFileDefect{});
}
}  // namespace internal

namespace internal {
void SaveNetworksWithDefectImpl(const GraspNetworks& nets, const std::string& path, const WeightsFileDefect& defect) {
  Write(nets, nets.info(), path, defect);
}
}  // namespace internal

namespace internal {
std::unique_ptr<GraspNetworks> LoadNetworksImpl(const std::string& path) {
  // The file, the archive, the version, the card fields, then every tensor with its shape.
  if (!std::ifstream(path, std::ios::binary).good())
    throw twinpick::InputError(path, "", "weights file not found or unreadable (write one with `twinpick train`)");
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error& e) {
    throw twinpick::InputError(path, "", "not a twinpick weights file (LibTorch archive expected)");
  }
  const std::int64_t version = ReadScalar<std::int64_t>(archive, path, "format_version");
  if (version != kModelFormatVersion)
    throw twinpick::InputError(path, "format_version", "is " + std::to_string(version) + ", this build reads version " +
                                                       std::to_string(kModelFormatVersion));
  ModelInfo info;
  info.format_version = static_cast<int>(version);
  info.joint_training = ReadScalar<bool>(archive, path, "info.joint_training");
  info.bin_conditioning = ReadScalar<bool>(archive, path, "info.bin_conditioning");
  info.epochs = static_cast<int>(ReadScalar<std::int64_t>(archive, path, "info.epochs"));
  info.training_samples = ReadScalar<std::int64_t>(archive, path, "info.training_samples");
  info.dataset = ReadScalar<std::string>(archive, path, "info.dataset");
  internal::SetDefaultTorchThreadsOnce();
  GraspModel model = internal::MakeModel(0);
  torch::NoGradGuard no_grad;
  // The pose critic (issue 12) is optional: files written before it hold none of its tensors.
  int critic_found = 0, critic_missing = 0;
  std::string first_missing_critic;
  for (auto& [name, tensor] : NamedTensors(model)) {
    torch::Tensor stored;
    bool found = false;
    try {
      found = archive.try_read(name, stored);
    } catch (const c10::Error&) {
      found = false;
    }
    const bool critic = name.rfind("critic.", 0) == 0;
    if (critic && !found) {
      if (first_missing_critic.empty()) first_missing_critic = name;
      ++critic_missing;
      continue;
    }
    if (critic) ++critic_found;
    if (!found) throw twinpick::InputError(path, name, "tensor missing");
    if (stored.sizes() != tensor.sizes())
      throw twinpick::InputError(path, name, "shape " + ShapeText(stored.sizes()) + ", expected " + ShapeText(tensor.sizes()));
    tensor.copy_(stored.to(tensor.dtype()));
  }
  if (critic_found > 0 && critic_missing > 0) throw twinpick::InputError(path, first_missing_critic, "tensor missing");
  info.pose_critic = critic_found > 0;
  if (info.pose_critic) {
    c10::IValue trained;
    // A critic written but never trained (diffusion-only ablation) is not used.
    if (archive.try_read("info.pose_critic", trained) && trained.isBool()) info.pose_critic = trained.toBool();
  }
  return std::make_unique<internal::TorchGraspNetworks>(std::move(model), info);
}

void LoadWeightsIntoImpl(const std::string& path, GraspModel& model) {
  // The file read and checked as Load does, then its tensors copied in order (same architecture).
  std::unique_ptr<GraspNetworks> nets = LoadNetworksImpl(path);
  const auto& loaded = dynamic_cast<const TorchGraspNetworks&>(*nets);
  torch::NoGradGuard no_grad;
  auto from = NamedTensors(loaded.model());
  auto to = NamedTensors(model);
  for (size_t i = 0; i < to.size(); ++i) to[i].second.copy_(from.at(i).second);
}
}  // namespace internal

}  // namespace twinpick::planner::learning
