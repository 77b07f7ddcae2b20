// The training loop on LibTorch: loss, Adam, validation, progress, checkpoints, resume, weights.
#include "planner/learning/trainer.h"


#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <map>
#include <numeric>
#include <random>
#include <sstream>

#include "planner/learning/diffusion_process.h"
#include "planner/learning/grasp_networks_impl.h"
#include "planner/learning/pose_critic.h"
#include "planner/learning/weights_file.h"
#include "twin/atomic_file.h"
#include "common/input_error.h"

namespace twinpick::planner::learning {

namespace {

using internal::GraspModel;
using Clock = std::chrono::steady_clock;
constexpr int kCheckpointVersion = 1;

// The loss terms of one batch as tensors (total carries the gradient).
struct BatchLoss {
  torch::Tensor total;
  LossTerms terms;
};

torch::Tensor Scalar(double v) { return torch::full({}, v); }

// The mirror quaternion of the hand turned by pi about z_H: q * (0, 0, 0, 1) = (-z, y, -x, w).
void MirrorQuat(const float* q, float* out) {
  out[0] = -q[3];
  out[1] = q[2];
  out[2] = -q[1];
  out[3] = q[0];
}

// A uniformly random rotation (normalised 4D Gaussian).
Eigen::Matrix3d RandomRotation(std::mt19937_64& rng) {
  std::normal_distribution<double> n01(0.0, 1.0);
  Eigen::Quaterniond q(n01(rng), n01(rng), n01(rng), n01(rng));
  if (q.norm() < 1e-9) q = Eigen::Quaterniond::Identity();
  return q.normalized().toRotationMatrix();
}

// Pose-critic examples of one scene: valid label grasps (1) against hard negatives (0): the twin's
// invalid label grasps, valid grasps backed out 5-8 cm along -z (empty hand) or slid 45-60 mm
// along the closing axis (the object outside the opening), random poses at negative points.
void CriticExamples(const TrainingScene& s, std::mt19937_64& rng, std::vector<Eigen::Isometry3d>* poses,
                    std::vector<float>* labels) {
  constexpr int kPositives = 12, kInvalid = 6, kShifted = 3, kRandom = 3;
  std::uniform_real_distribution<double> u01(0.0, 1.0);
  auto pick = [&](size_t n) { return std::uniform_int_distribution<size_t>(0, n - 1)(rng); };
  for (int i = 0; i < kPositives && !s.poses.empty(); ++i) {
    poses->push_back(s.poses[pick(s.poses.size())].X_WH);
    labels->push_back(1.0f);
  }
  for (int i = 0; i < kInvalid && !s.invalid_poses.empty(); ++i) {
    poses->push_back(s.invalid_poses[pick(s.invalid_poses.size())]);
    labels->push_back(0.0f);
  }
  for (int i = 0; i < kShifted && !s.poses.empty(); ++i) {
    Eigen::Isometry3d X = s.poses[pick(s.poses.size())].X_WH;
    const Eigen::Vector3d axis = X.linear().col(i % 2 == 0 ? 2 : 1);
    const double d = i % 2 == 0 ? -(0.05 + 0.03 * u01(rng)) : (u01(rng) < 0.5 ? -1 : 1) * (0.045 + 0.015 * u01(rng));
    X.translation() += d * axis;
    poses->push_back(X);
    labels->push_back(0.0f);
  }
  for (int i = 0; i < kRandom && !s.negative_points_W_m.empty(); ++i) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = RandomRotation(rng);
    X.translation() = s.negative_points_W_m[pick(s.negative_points_W_m.size())];
    poses->push_back(X);
    labels->push_back(0.0f);
  }
}

// The critic's input rows for a batch: features from the scene's volumes and the detector's heads
// (logits40 [B, 7, n], detached: the critic does not train the encoder).
torch::Tensor CriticInput(const std::vector<const TrainingScene*>& batch, const torch::Tensor& logits40,
                          const std::vector<std::vector<Eigen::Isometry3d>>& poses) {
  const torch::Tensor l = logits40.detach().contiguous();
  const auto acc = l.accessor<float, 3>();
  int64_t rows = 0;
  for (const auto& p : poses) rows += static_cast<int64_t>(p.size());
  torch::Tensor x = torch::empty({rows, kCriticInputSize});
  float* out = x.data_ptr<float>();
  for (size_t b = 0; b < batch.size(); ++b) {
    const TrainingScene& s = *batch[b];
    const CriticGrids grids{s.scene.data(), s.target.data(), s.origin_W_m, s.voxel_m, perception::kTsdfSide};
    for (const Eigen::Isometry3d& X : poses[b]) {
      // The heads decoded as DecodeHeads does (validness, GRS / 10 N, unit quaternion, width / 0.085 m).
      float heads[kCriticHeadFeatures] = {0, 0, 0, 0, 0, 0, 0};
      const int v = VoxelIndexAt(grids, X.translation());
      if (v >= 0) {
        heads[0] = 1.0f / (1.0f + std::exp(-acc[b][internal::kHeadValidness][v]));
        heads[1] = std::max(0.0f, acc[b][internal::kHeadGrs][v]);
        float n2 = 0.0f;
        for (int c = 0; c < 4; ++c) n2 += acc[b][internal::kHeadQuat + c][v] * acc[b][internal::kHeadQuat + c][v];
        const float inv = n2 > 1e-20f ? 1.0f / std::sqrt(n2) : 0.0f;
        for (int c = 0; c < 4; ++c) heads[2 + c] = n2 > 1e-20f ? acc[b][internal::kHeadQuat + c][v] * inv : (c == 0 ? 1.0f : 0.0f);
        heads[6] = std::clamp(acc[b][internal::kHeadWidth][v], 0.0f, 1.0f);
      }
      CriticFeatures(grids, heads, X, s.Centre_W(), out);
      out += kCriticInputSize;
    }
  }
  return x;
}

BatchLoss ComputeLoss(GraspModel& model, const std::vector<const TrainingScene*>& batch, bool joint,
                      bool bin_conditioning, double bin_dropout, int draws, std::mt19937_64& rng) {
  const int64_t B = static_cast<int64_t>(batch.size());
  const int64_t n = perception::kTsdfSide * perception::kTsdfSide * perception::kTsdfSide;
  // Volumes [B, 2, 40, 40, 40].
  torch::Tensor x = torch::empty({B, 2, perception::kTsdfSide, perception::kTsdfSide, perception::kTsdfSide});
  for (int64_t b = 0; b < B; ++b) {
    float* dst = x.data_ptr<float>() + b * 2 * n;
    std::copy(batch[b]->scene.begin(), batch[b]->scene.end(), dst);
    std::copy(batch[b]->target.begin(), batch[b]->target.end(), dst + n);
  }
  const internal::DetectorOutput out = model->detector->forward(x);
  BatchLoss loss;
  torch::Tensor total = Scalar(0.0);

  // Detector losses at the labelled voxels.
  if (joint) {
    const torch::Tensor logits40 = internal::UpsampleHeads(out.logits20).reshape({B, internal::kHeadChannels, n});
    std::vector<torch::Tensor> picked;
    std::vector<float> valid, grs, quat, quat_m, width;
    // Valid labels that share a voxel form one group: the rotation head is scored against the
    // nearest of them (a voxel holds grasps of several approach angles).
    std::vector<int64_t> group_of_label;
    int64_t groups = 0;
    for (int64_t b = 0; b < B; ++b) {
      const auto& labels = batch[b]->voxels;
      if (labels.empty()) continue;
      std::vector<int64_t> idx(labels.size());
      std::map<int, int64_t> group_of_voxel;
      for (size_t i = 0; i < labels.size(); ++i) {
        if (labels[i].valid) {
          const auto [it, inserted] = group_of_voxel.emplace(labels[i].voxel, groups);
          if (inserted) ++groups;
          group_of_label.push_back(it->second);
        } else {
          group_of_label.push_back(-1);
        }
        idx[i] = labels[i].voxel;
        valid.push_back(labels[i].valid ? 1.0f : 0.0f);
        grs.push_back(labels[i].grs_N / static_cast<float>(internal::kGrsScale_N));
        width.push_back(labels[i].width_m / static_cast<float>(internal::kWidthScale_m));
        float m[4];
        MirrorQuat(labels[i].quat_wxyz, m);
        for (int c = 0; c < 4; ++c) { quat.push_back(labels[i].quat_wxyz[c]); quat_m.push_back(m[c]); }
      }
      picked.push_back(logits40[b].index_select(1, torch::tensor(idx, torch::kLong)));
    }
    if (!picked.empty()) {
      const torch::Tensor l = torch::cat(picked, 1).t();   // [L, 7]
      const int64_t L = l.size(0);
      const torch::Tensor v = torch::tensor(valid);
      const torch::Tensor bce = torch::binary_cross_entropy_with_logits(l.select(1, internal::kHeadValidness), v,
                                                                        {}, {}, at::Reduction::None);
      // Balanced: the positives and the negatives weigh half each.
      const double npos = v.sum().item<double>(), nneg = static_cast<double>(L) - npos;
      torch::Tensor w = torch::zeros({L});
      if (npos > 0) w = w + v * (nneg > 0 ? 0.5 / npos : 1.0 / npos);
      if (nneg > 0) w = w + (1 - v) * (npos > 0 ? 0.5 / nneg : 1.0 / nneg);
      const torch::Tensor l_valid = (w * bce).sum();
      total = total + l_valid;
      loss.terms.validness = l_valid.item<double>();
      if (npos > 0) {
        const torch::Tensor pos = v.nonzero().flatten();
        const torch::Tensor lp = l.index_select(0, pos);
        const torch::Tensor l_grs = torch::smooth_l1_loss(lp.select(1, internal::kHeadGrs),
                                                          torch::tensor(grs).index_select(0, pos));
        const torch::Tensor q = torch::nn::functional::normalize(
            lp.narrow(1, internal::kHeadQuat, 4), torch::nn::functional::NormalizeFuncOptions().dim(1).eps(1e-6));
        const torch::Tensor qt = torch::tensor(quat).view({L, 4}).index_select(0, pos);
        const torch::Tensor qm = torch::tensor(quat_m).view({L, 4}).index_select(0, pos);
        const torch::Tensor e1 = 1 - (q * qt).sum(1).abs(), e2 = 1 - (q * qm).sum(1).abs();
        const torch::Tensor e = torch::minimum(e1, e2);
        // Per group: the smallest error over its labels (padded with the group's first label).
        const auto pos_acc = pos.accessor<int64_t, 1>();
        std::vector<std::vector<int64_t>> members(static_cast<size_t>(groups));
        for (int64_t j = 0; j < pos.size(0); ++j) members[group_of_label[pos_acc[j]]].push_back(j);
        size_t kmax = 1;
        for (const auto& m : members) kmax = std::max(kmax, m.size());
        std::vector<int64_t> padded;
        int64_t used = 0;
        for (const auto& m : members) {
          if (m.empty()) continue;
          ++used;
          for (size_t k = 0; k < kmax; ++k) padded.push_back(k < m.size() ? m[k] : m[0]);
        }
        const torch::Tensor l_rot =
            e.index_select(0, torch::tensor(padded, torch::kLong)).view({used, static_cast<int64_t>(kmax)}).amin(1).mean();
        const torch::Tensor l_width = torch::mse_loss(lp.select(1, internal::kHeadWidth),
                                                      torch::tensor(width).index_select(0, pos));
        total = total + l_grs + l_rot + l_width;
        loss.terms.grs = l_grs.item<double>();
        loss.terms.rotation = l_rot.item<double>();
        loss.terms.width = l_width.item<double>();
      }
    }
  }

  // Pose critic: hard negatives against valid grasps, balanced BCE (joint training only).
  if (joint) {
    const torch::Tensor logits40 = internal::UpsampleHeads(out.logits20.detach()).reshape({B, internal::kHeadChannels, n});
    std::vector<std::vector<Eigen::Isometry3d>> poses(static_cast<size_t>(B));
    std::vector<float> labels;
    for (int64_t b = 0; b < B; ++b) CriticExamples(*batch[b], rng, &poses[b], &labels);
    if (!labels.empty()) {
      const torch::Tensor y = torch::tensor(labels);
      const torch::Tensor logit = model->critic->forward(CriticInput(batch, logits40, poses));
      const torch::Tensor bce = torch::binary_cross_entropy_with_logits(logit, y, {}, {}, at::Reduction::None);
      const double npos = y.sum().item<double>(), nneg = static_cast<double>(labels.size()) - npos;
      torch::Tensor w = torch::zeros({static_cast<int64_t>(labels.size())});
      if (npos > 0) w = w + y * (nneg > 0 ? 0.5 / npos : 1.0 / npos);
      if (nneg > 0) w = w + (1 - y) * (npos > 0 ? 0.5 / nneg : 1.0 / nneg);
      const torch::Tensor l_critic = (w * bce).sum();
      total = total + l_critic;
      loss.terms.critic = l_critic.item<double>();
    }
  }

  // Diffusion loss: noisy poses of the valid grasps, displacement targets.
  std::vector<float> poses, targets, condition_bins;
  std::vector<int> ks;
  std::vector<int64_t> scene_of;
  for (int64_t b = 0; b < B; ++b) {
    const auto& P = batch[b]->poses;
    if (P.empty()) continue;
    std::uniform_int_distribution<size_t> pick(0, P.size() - 1);
    std::uniform_real_distribution<double> u01(0.0, 1.0);
    for (int d = 0; d < draws; ++d) {
      const PoseLabel& pose = P[pick(rng)];
      const NoisyPose s = SampleNoisyPose(pose.X_WH, batch[b]->Centre_W(), rng);
      float enc[kPoseEncodingSize], tgt[kDiffusionOutputSize];
      EncodePose(s.X_Wk, batch[b]->Centre_W(), enc);
      DisplacementToOutput(s.target_D, tgt);
      poses.insert(poses.end(), enc, enc + kPoseEncodingSize);
      targets.insert(targets.end(), tgt, tgt + kDiffusionOutputSize);
      float bins[kGrsBinInputs] = {0, 0, 0};
      if (bin_conditioning && u01(rng) >= bin_dropout) bins[pose.grs_bin] = 1.0f;
      condition_bins.insert(condition_bins.end(), bins, bins + kGrsBinInputs);
      ks.push_back(s.k);
      scene_of.push_back(b);
    }
  }
  if (!ks.empty()) {
    const int64_t N = static_cast<int64_t>(ks.size());
    const torch::Tensor p = torch::tensor(poses).view({N, kPoseEncodingSize});
    const torch::Tensor cond = torch::cat({torch::tensor(condition_bins).view({N, kGrsBinInputs}),
                                           out.embedding.index_select(0, torch::tensor(scene_of, torch::kLong))}, 1);
    const torch::Tensor input = internal::DiffusionInput(p, ks, model->diffusion->fourier_w, cond);
    const torch::Tensor pred = model->diffusion->forward(input);
    const torch::Tensor l_diff = torch::mse_loss(pred, torch::tensor(targets).view({N, kDiffusionOutputSize}));
    total = total + l_diff;
    loss.terms.diffusion = l_diff.item<double>();
  }
  loss.total = total;
  loss.terms.total = total.item<double>();
  return loss;
}

void Accumulate(LossTerms& sum, const LossTerms& t, double w) {
  sum.validness += w * t.validness;
  sum.critic += w * t.critic;
  sum.grs += w * t.grs;
  sum.rotation += w * t.rotation;
  sum.width += w * t.width;
  sum.diffusion += w * t.diffusion;
  sum.total += w * t.total;
}

LossTerms Losses(GraspModel& model, const std::vector<const TrainingScene*>& scenes, bool joint, bool bin_conditioning,
                 std::uint64_t seed, int batch_scenes) {
  torch::NoGradGuard no_grad;
  model->eval();
  std::mt19937_64 rng(seed);
  LossTerms sum;
  int batches = 0;
  for (size_t i = 0; i < scenes.size(); i += batch_scenes) {
    std::vector<const TrainingScene*> batch(scenes.begin() + i,
                                            scenes.begin() + std::min(scenes.size(), i + batch_scenes));
    Accumulate(sum, ComputeLoss(model, batch, joint, bin_conditioning, 0.0, 16, rng).terms, 1.0);
    ++batches;
  }
  model->train();
  if (batches > 0) {
    LossTerms mean;
    Accumulate(mean, sum, 1.0 / batches);
    return mean;
  }
  return sum;
}

std::string TermsText(const LossTerms& t, bool joint) {
  std::ostringstream s;
  s << std::fixed << std::setprecision(4) << "loss " << t.total;
  if (joint)
    s << " (valid " << t.validness << " grs " << t.grs << " rot " << t.rotation << " width " << t.width << " critic "
      << t.critic << " diff " << t.diffusion << ")";
  else
    s << " (diff " << t.diffusion << ")";
  return s.str();
}

std::string Duration(double s) {
  std::ostringstream o;
  const int total = static_cast<int>(std::max(0.0, s));
  if (total >= 3600) o << total / 3600 << "h";
  o << (total % 3600) / 60 << "m" << std::setw(2) << std::setfill('0') << total % 60 << "s";
  return o.str();
}

// Checkpoint: model, optimiser, position, split, options that must not change, history.
struct Checkpoint {
  int epoch = 0;         // completed epochs
  int batch = 0;         // next batch inside epoch `epoch`
  std::vector<std::string> train_scenes, val_scenes;
  bool joint = true, bin_conditioning = true;
  std::vector<EpochRecord> history;
};

std::string JoinLines(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& x : v) s += x + "\n";
  return s;
}
std::vector<std::string> SplitLines(const std::string& s) {
  std::vector<std::string> out;
  std::istringstream in(s);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) out.push_back(line);
  return out;
}
std::string HistoryText(const std::vector<EpochRecord>& h) {
  std::ostringstream s;
  s << std::setprecision(10);
  for (const auto& e : h) {
    s << e.epoch << " " << e.wall_s;
    for (const LossTerms* t : {&e.train, &e.val})
      s << " " << t->validness << " " << t->grs << " " << t->rotation << " " << t->width << " " << t->diffusion << " "
        << t->total << " " << t->critic;
    s << "\n";
  }
  return s.str();
}
std::vector<EpochRecord> ParseHistory(const std::string& text) {
  std::vector<EpochRecord> h;
  for (const std::string& line : SplitLines(text)) {
    std::istringstream s(line);
    EpochRecord e;
    s >> e.epoch >> e.wall_s;
    for (LossTerms* t : {&e.train, &e.val})
      s >> t->validness >> t->grs >> t->rotation >> t->width >> t->diffusion >> t->total >> t->critic;
    h.push_back(e);
  }
  return h;
}

void SaveCheckpoint(const std::string& path, GraspModel& model, torch::optim::Adam& optim, const Checkpoint& c) {
  torch::serialize::OutputArchive archive, model_archive, optim_archive;
  model->save(model_archive);
  optim.save(optim_archive);
  archive.write("checkpoint_version", c10::IValue(static_cast<int64_t>(kCheckpointVersion)));
  archive.write("model", model_archive);
  archive.write("optimizer", optim_archive);
  archive.write("epoch", c10::IValue(static_cast<int64_t>(c.epoch)));
  archive.write("batch", c10::IValue(static_cast<int64_t>(c.batch)));
  archive.write("train_scenes", c10::IValue(JoinLines(c.train_scenes)));
  archive.write("val_scenes", c10::IValue(JoinLines(c.val_scenes)));
  archive.write("joint", c10::IValue(c.joint));
  archive.write("bin_conditioning", c10::IValue(c.bin_conditioning));
  archive.write("history", c10::IValue(HistoryText(c.history)));
  const std::string temp = twin::TempSiblingName(path);
  archive.save_to(temp);
  std::filesystem::rename(temp, path);
}

c10::IValue ReadValue(torch::serialize::InputArchive& a, const std::string& path, const std::string& key) {
  c10::IValue v;
  if (!a.try_read(key, v)) throw twinpick::InputError(path, key, "missing in the checkpoint");
  return v;
}

Checkpoint LoadCheckpoint(const std::string& path, GraspModel* model, torch::optim::Adam* optim) {
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error&) {
    throw twinpick::InputError(path, "", "not a readable training checkpoint");
  }
  if (ReadValue(archive, path, "checkpoint_version").toInt() != kCheckpointVersion)
    throw twinpick::InputError(path, "checkpoint_version", "expected " + std::to_string(kCheckpointVersion));
  Checkpoint c;
  c.epoch = static_cast<int>(ReadValue(archive, path, "epoch").toInt());
  c.batch = static_cast<int>(ReadValue(archive, path, "batch").toInt());
  c.train_scenes = SplitLines(ReadValue(archive, path, "train_scenes").toStringRef());
  c.val_scenes = SplitLines(ReadValue(archive, path, "val_scenes").toStringRef());
  c.joint = ReadValue(archive, path, "joint").toBool();
  c.bin_conditioning = ReadValue(archive, path, "bin_conditioning").toBool();
  c.history = ParseHistory(ReadValue(archive, path, "history").toStringRef());
  if (model != nullptr) {
    torch::serialize::InputArchive m;
    if (!archive.try_read("model", m)) throw twinpick::InputError(path, "model", "missing in the checkpoint");
    (*model)->load(m);
  }
  if (optim != nullptr) {
    torch::serialize::InputArchive o;
    if (!archive.try_read("optimizer", o)) throw twinpick::InputError(path, "optimizer", "missing in the checkpoint");
    optim->load(o);
  }
  return c;
}

double LearningRate(const TrainOptions& opt, int epoch) {
  // Cosine from lr to 0.1 lr over the epochs.
  const double t = opt.epochs > 1 ? static_cast<double>(epoch) / (opt.epochs - 1) : 0.0;
  return opt.learning_rate * (0.1 + 0.9 * 0.5 * (1.0 + std::cos(M_PI * std::min(1.0, t))));
}

}  // namespace


namespace internal {
std::vector<std::string> CheckpointSceneNamesImpl(const std::string& checkpoint_path) {
  if (!std::filesystem::exists(checkpoint_path)) return {};
  const Checkpoint c = LoadCheckpoint(checkpoint_path, nullptr, nullptr);
  std::vector<std::string> all = c.train_scenes;
  all.insert(all.end(), c.val_scenes.begin(), c.val_scenes.end());
  return all;
}
}  // namespace internal

namespace internal {
LossTerms EvaluateLossesImpl(const GraspNetworks& nets, const std::vector<TrainingScene>& scenes, bool joint,
                             bool bin_conditioning, std::uint64_t seed) {
  const auto* impl = dynamic_cast<const internal::TorchGraspNetworks*>(&nets);
  if (impl == nullptr) throw std::logic_error("EvaluateLosses: networks not created by twinpick_learning");
  std::vector<const TrainingScene*> ptrs;
  for (const auto& s : scenes) ptrs.push_back(&s);
  return Losses(impl->model(), ptrs, joint, bin_conditioning, seed, 4);
}
}  // namespace internal

namespace internal {
TrainResult TrainImpl(const std::vector<TrainingScene>& scenes, const TrainOptions& opt, std::ostream& log,
                      const std::atomic<bool>* stop) {
  opt.Validate();
  const auto t_start = Clock::now();
  internal::SetTorchThreads(opt.threads);
  const std::string ckpt_path = opt.CheckpointPath();
  const bool resuming = opt.resume && std::filesystem::exists(ckpt_path);

  // Model and optimiser (diffusion-only: the FF heads are left out of the optimiser).
  GraspModel model = internal::MakeModel(opt.seed);
  // Fine-tuning starts from a weights file (a resumed run takes the checkpoint's model below).
  if (!resuming && !opt.init_weights.empty()) {
    internal::LoadWeightsIntoImpl(opt.init_weights, model);
    log << "initialised from " << opt.init_weights << "\n";
  }
  model->train();
  std::vector<torch::Tensor> params;
  const std::vector<torch::Tensor> heads = model->detector->HeadParameters();
  for (auto& p : model->parameters()) {
    const bool is_head = std::any_of(heads.begin(), heads.end(), [&](const torch::Tensor& h) { return h.is_same(p); });
    if (opt.joint || !is_head) params.push_back(p);
  }
  torch::optim::Adam optim(params, torch::optim::AdamOptions(opt.learning_rate));

  // Split by scene (or the checkpoint's split).
  Checkpoint state;
  state.joint = opt.joint;
  state.bin_conditioning = opt.bin_conditioning;
  std::map<std::string, const TrainingScene*> by_name;
  for (const auto& s : scenes) by_name[s.name] = &s;
  if (resuming) {
    state = LoadCheckpoint(ckpt_path, nullptr, nullptr);
    if (state.joint != opt.joint || state.bin_conditioning != opt.bin_conditioning)
      throw twinpick::InputError(ckpt_path, "joint/bin_conditioning",
                             "the checkpoint was trained with other --diffusion-only / --no-bin-conditioning flags");
    state = LoadCheckpoint(ckpt_path, &model, &optim);
    log << "resuming from " << ckpt_path << " at epoch " << state.epoch + 1 << " batch " << state.batch << "\n";
  } else {
    std::vector<size_t> order(scenes.size());
    std::iota(order.begin(), order.end(), 0);
    std::mt19937_64 split_rng(opt.seed ^ 0x5b117ULL);
    std::shuffle(order.begin(), order.end(), split_rng);
    const size_t n_val = scenes.size() < 2 ? 0 : std::max<size_t>(1, std::lround(opt.val_fraction * scenes.size()));
    for (size_t i = 0; i < order.size(); ++i)
      (i < n_val ? state.val_scenes : state.train_scenes).push_back(scenes[order[i]].name);
  }
  std::vector<const TrainingScene*> train, val;
  for (const auto* names : {&state.train_scenes, &state.val_scenes})
    for (const std::string& name : *names) {
      const auto it = by_name.find(name);
      if (it == by_name.end()) throw twinpick::InputError(ckpt_path, "train_scenes", "scene '" + name + "' is not in the data");
      (names == &state.train_scenes ? train : val).push_back(it->second);
    }
  if (train.empty()) throw twinpick::InputError("--data", "", "no training scenes");
  TrainResult result;
  result.train_scenes = state.train_scenes;
  result.val_scenes = state.val_scenes;
  for (const auto* s : train) result.train_poses += static_cast<std::int64_t>(s->poses.size());
  log << "training on " << train.size() << " scenes (" << result.train_poses << " valid grasps), validating on "
      << val.size() << "; " << (opt.joint ? "joint loss" : "diffusion only")
      << (opt.bin_conditioning ? "" : ", no bin conditioning") << "; " << opt.threads << " threads\n";

  // Epochs of shuffled batches.
  const int batches_all = static_cast<int>((train.size() + opt.batch_scenes - 1) / opt.batch_scenes);
  const int batches = opt.max_batches_per_epoch > 0 ? std::min(batches_all, opt.max_batches_per_epoch) : batches_all;
  double batch_time_sum = 0;
  int batch_time_n = 0;
  for (int epoch = state.epoch; epoch < opt.epochs; ++epoch) {
    const auto t_epoch = Clock::now();
    for (auto& g : optim.param_groups())
      static_cast<torch::optim::AdamOptions&>(g.options()).lr(LearningRate(opt, epoch));
    std::vector<const TrainingScene*> order = train;
    std::mt19937_64 order_rng(opt.seed * 1000003ULL + static_cast<std::uint64_t>(epoch));
    std::shuffle(order.begin(), order.end(), order_rng);
    LossTerms sum;
    int done = 0;
    for (int b = state.batch; b < batches; ++b) {
      const auto t_batch = Clock::now();
      std::vector<const TrainingScene*> batch(order.begin() + b * opt.batch_scenes,
                                              order.begin() + std::min<size_t>(order.size(), (b + 1) * opt.batch_scenes));
      std::mt19937_64 rng(opt.seed ^ (static_cast<std::uint64_t>(epoch) * 1000000ULL + b + 17));
      optim.zero_grad();
      const BatchLoss loss = ComputeLoss(model, batch, opt.joint, opt.bin_conditioning, opt.bin_dropout, opt.poses_per_scene, rng);
      loss.total.backward();
      optim.step();
      Accumulate(sum, loss.terms, 1.0);
      ++done;
      batch_time_sum += std::chrono::duration<double>(Clock::now() - t_batch).count();
      ++batch_time_n;
      // Progress line with the ETA from the mean batch time of this run.
      if ((b + 1) % opt.progress_every == 0 || b + 1 == batches) {
        const double per_batch = batch_time_sum / batch_time_n;
        const double left = per_batch * ((batches - b - 1) + static_cast<double>(opt.epochs - epoch - 1) * batches);
        LossTerms mean;
        Accumulate(mean, sum, 1.0 / done);
        log << "epoch " << epoch + 1 << "/" << opt.epochs << " batch " << b + 1 << "/" << batches << " "
            << TermsText(mean, opt.joint) << " " << std::fixed << std::setprecision(2) << per_batch << " s/batch ETA "
            << Duration(left) << std::endl;
      }
      if (stop != nullptr && stop->load()) {
        state.epoch = epoch;
        state.batch = b + 1;
        SaveCheckpoint(ckpt_path, model, optim, state);
        log << "stopped: checkpoint " << ckpt_path << " (epoch " << epoch + 1 << ", batch " << b + 1
            << "); continue with --resume\n";
        result.status = TrainStatus::kInterrupted;
        result.history = state.history;
        result.epochs_done = epoch;
        result.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
        return result;
      }
    }
    // End of epoch: validation losses with fixed noise, history, checkpoint.
    EpochRecord rec;
    rec.epoch = epoch + 1;
    if (done > 0) Accumulate(rec.train, sum, 1.0 / done);
    rec.val = Losses(model, val, opt.joint, opt.bin_conditioning, opt.seed + 99, opt.batch_scenes);
    rec.wall_s = std::chrono::duration<double>(Clock::now() - t_epoch).count();
    state.history.push_back(rec);
    state.epoch = epoch + 1;
    state.batch = 0;
    SaveCheckpoint(ckpt_path, model, optim, state);
    log << "epoch " << epoch + 1 << " done in " << Duration(rec.wall_s) << ": train " << TermsText(rec.train, opt.joint)
        << " | val " << TermsText(rec.val, opt.joint) << std::endl;
  }

  // Final weights with the card fields.
  ModelInfo info;
  info.joint_training = opt.joint;
  info.bin_conditioning = opt.bin_conditioning;
  info.epochs = opt.epochs;
  info.training_samples = static_cast<std::int64_t>(train.size());
  info.dataset = opt.dataset_id;
  info.pose_critic = opt.joint;  // the critic is trained with the detector losses only
  model->eval();
  internal::TorchGraspNetworks nets(model, info);
  SaveGraspNetworks(nets, info, opt.out_path);
  log << "wrote " << opt.out_path << std::endl;
  result.status = TrainStatus::kFinished;
  result.history = state.history;
  result.epochs_done = opt.epochs;
  result.wall_s = std::chrono::duration<double>(Clock::now() - t_start).count();
  return result;
}
}  // namespace internal

}  // namespace twinpick::planner::learning
