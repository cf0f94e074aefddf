#pragma once
// ZS-MSTM training (torch-free facade; the torch code is in trainer.cpp). One step = one
// discriminator update then one generator update: Adam (beta1, beta2 from the config), linear
// warm-up of the learning rate, adversarial weight lambda = min(lambda_max, lambda_step * step),
// global gradient-norm clipping. Everything that decides a step (batch order, style partners,
// dropout) is a function of (seed, step), so a run resumed from a checkpoint continues exactly.
//
// Data-parallel (TrainerOptions::group, model/data_parallel_group.h): every rank holds the same
// weights (broadcast from rank 0 at the start) and takes a contiguous part of every global batch
// (the config's batch size; when it does not divide, the first batch_size % world_size ranks take
// one sample more). The reconstruction loss of a rank is its mean weighted by its share of the
// batch, so the all-reduced (summed) gradients are those of the global batch's mean. The
// statistics over the batch (the fader's standardisation of pooled h_content, its target
// statistics and running moments, L_adv, the discriminator's steps) are computed by every rank on
// the gathered global batch of pooled h_content and h_style vectors, so the discriminator and its
// running state are identical on every rank without being all-reduced, and the gradient of L_adv
// reaches each rank's own samples. With dropout 0 a run at any world size follows the single
// process run to float rounding; with dropout, each rank draws its own masks (seed, step, rank).
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "model/interval_features.h"
#include "model/model_config.h"
#include "model/style_modalities.h"

namespace zsm {

class DataParallelGroup;

struct TrainerOptions {
  ModelConfig config = ModelConfig::cpu();
  StyleModalities style_modalities;
  std::uint64_t seed = 1;
  std::string device = "cpu";           // cpu | cuda
  std::string manifest_json = "{}";     // stored in the checkpoint as "manifest"
  std::shared_ptr<DataParallelGroup> group;  // null: one process, no network
};

// Where a step's time went (seconds, this rank): the forward pass with the fader's discriminator,
// the backward pass, the collectives (gathers of the batch's vectors and the gradients' all-reduce,
// waiting for slower ranks included; 0 in one process), gradient clipping and the Adam step.
struct StepSeconds {
  double forward = 0, backward = 0, all_reduce = 0, optimiser = 0;
};

struct StepLosses {
  double l_rec = 0, l_adv = 0, l_dis = 0, lambda = 0, lr = 0;
  double l_motion = 0;  // the motion loss (normalised units; 0 with motion_loss 0)
  double dis_r2 = 0;  // the discriminator's R^2 on this batch: 1 - its normalised error
  StepSeconds seconds;
};

// Fader check: ridge regressors fitted on the training segments to predict the speaker's style
// (the mean h_style of the speaker's training segments) from a segment's pooled h_content, and from
// its h_style; R^2 on the dev segments (on the training ones when there is no dev split).
struct FaderProbeResult {
  double r2_from_content = 0, r2_from_style = 0;
  std::size_t segments = 0, speakers = 0;
};

// Throws zsm::Error with the fix when `device` is not usable with the libtorch in use.
void check_torch_device(const std::string& device);
// "libtorch 1.13.1, CUDA: no" (for start-up logs).
std::string torch_build_summary();
// Sets libtorch's intra-op threads, and keeps freed memory in the heap for the next tensors
// (model/heap_retention.h). Every command that runs libtorch calls it first.
void set_torch_threads(int threads);

class Trainer {
 public:
  // Fresh run: normalisation statistics from `train`; both sets are normalised with them.
  Trainer(TrainerOptions options, std::vector<IntervalFeatures> train, std::vector<IntervalFeatures> dev);
  // Continues the run saved in `checkpoint`: config, modalities, seed, statistics, weights,
  // optimiser state and step come from the file. InputError when `expected_config` differs from
  // the checkpoint's config (sizes or training settings).
  static Trainer resume(const std::string& checkpoint, const ModelConfig& expected_config,
                        std::vector<IntervalFeatures> train, std::vector<IntervalFeatures> dev,
                        const std::string& device = "cpu", std::shared_ptr<DataParallelGroup> group = nullptr);
  ~Trainer();
  Trainer(Trainer&&) noexcept;
  Trainer& operator=(Trainer&&) noexcept;

  StepLosses step();
  std::int64_t steps_done() const;
  std::size_t steps_per_epoch() const;
  int epochs_done() const;  // full epochs covered by steps_done()
  std::size_t train_segments() const;
  std::size_t dev_segments() const;
  const ModelConfig& config() const;
  const FeatureStats& stats() const;

  // Mean absolute error on the dev segments in pose/normalize units (style from another dev
  // segment of the same speaker), and the same for the mean-pose baseline (the training mean).
  // Data-parallel: each rank evaluates its part of the dev segments; every rank must call it.
  double dev_l1();
  double mean_pose_dev_l1() const;
  // Of the last dev_l1(): the model's mean frame-to-frame motion on the dev segments over the true
  // poses' (1 = as much motion as the data; a regressor to the mean moves less). NaN before.
  double dev_motion_ratio() const;
  // The same for the frame-to-frame change of motion (second differences): above 1, jitter.
  double dev_acceleration_ratio() const;
  // And for third differences (jerk): above 1, motion rougher than the data's.
  double dev_jerk_ratio() const;
  FaderProbeResult fader_probe();  // this process alone (data-parallel: rank 0, after the others)

  // Writes the checkpoint (atomically); returns its content hash.
  std::string save(const std::string& path);
  // All generator-side and discriminator weights, flattened (for tests of exact resume).
  std::vector<float> flat_parameters() const;

 private:
  struct Impl;
  explicit Trainer(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace zsm
