#include "model/trainer.h"

#include <ATen/Parallel.h>
#include <torch/cuda.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>
#include <vector>

#include "core/error.h"
#include "core/json_text.h"
#include "model/checkpoint_info.h"
#include "model/data_parallel_group.h"
#include "model/heap_retention.h"
#include "model/motion_statistics.h"
#include "model/segment_dataset.h"
#include "model/zsmstm_modules.h"

namespace zsm {

namespace {

std::uint64_t mix(std::uint64_t a, std::uint64_t b) {
  // splitmix64 of a combination: independent streams per (seed, purpose, index).
  std::uint64_t z = a * 0x9E3779B97F4A7C15ULL + b + 0x632BE59BD9B4E019ULL;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

torch::Tensor to_tensor(std::vector<float>& buffer, std::int64_t n, std::int64_t frames, const torch::Device& device) {
  const auto width = static_cast<std::int64_t>(buffer.size()) / (n * frames);
  return torch::from_blob(buffer.data(), {n, frames, width}, torch::kFloat32).clone().to(device);
}

struct Batch {
  torch::Tensor text, mel, pose, style_text, style_mel, style_pose;
};

Batch make_batch(const SegmentDataset& data, const std::vector<std::size_t>& content, const std::vector<std::size_t>& style,
                 const torch::Device& device) {
  std::vector<float> t, m, p;
  Batch b;
  const auto n = static_cast<std::int64_t>(content.size());
  const auto s = static_cast<std::int64_t>(data.segment_frames());
  data.fill(content, t, m, p);
  b.text = to_tensor(t, n, s, device);
  b.mel = to_tensor(m, n, s, device);
  b.pose = to_tensor(p, n, s, device);
  data.fill(style, t, m, p);
  b.style_text = to_tensor(t, n, s, device);
  b.style_mel = to_tensor(m, n, s, device);
  b.style_pose = to_tensor(p, n, s, device);
  return b;
}

// Squared error of the fader regression, normalised by the batch variance of h_style.
torch::Tensor normalised_style_error(const torch::Tensor& predicted, const torch::Tensor& h_style) {
  auto target = h_style.detach();
  auto variance = (target - target.mean(0, true)).pow(2).mean();
  return (predicted - target).pow(2).mean() / (variance + 1e-6);
}

// The rows of every rank's part of the global batch, in rank order: each rank's rows are summed
// into zeros at their place (exact), so every rank holds the same global tensor. The backward
// pass hands each rank the gradient of its own rows only: every rank computes the same function
// of the global tensor, so its gradient there is already the whole one.
struct GatherRows : torch::autograd::Function<GatherRows> {
  static torch::Tensor forward(torch::autograd::AutogradContext* ctx, torch::Tensor local, DataParallelGroup* group,
                               std::int64_t first_row, std::int64_t global_rows, std::string what) {
    ctx->saved_data["first_row"] = first_row;
    ctx->saved_data["rows"] = local.size(0);
    auto all = torch::zeros({global_rows, local.size(1)}, local.options());
    all.slice(0, first_row, first_row + local.size(0)).copy_(local);
    std::vector<torch::Tensor> reduced{all};
    group->all_reduce_sum(reduced, what);
    return reduced[0];
  }
  static torch::autograd::tensor_list backward(torch::autograd::AutogradContext* ctx, torch::autograd::tensor_list grad) {
    const auto first_row = ctx->saved_data["first_row"].toInt(), rows = ctx->saved_data["rows"].toInt();
    return {grad[0].slice(0, first_row, first_row + rows), torch::Tensor(), torch::Tensor(), torch::Tensor(), torch::Tensor()};
  }
};

double seconds_since(std::chrono::steady_clock::time_point t) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - t).count();
}

torch::Tensor ridge_fit(const torch::Tensor& x, const torch::Tensor& y, double alpha) {
  auto xtx = x.t().mm(x);
  auto eye = torch::eye(x.size(1), x.options());
  return at::linalg_solve(xtx + alpha * eye, x.t().mm(y));
}

}  // namespace

void check_torch_device(const std::string& device) {
  if (device == "cpu") return;
  if (device == "cuda") {
    if (!torch::cuda::is_available())
      throw Error("--device cuda: the libtorch this program is built against has no usable CUDA (Debian's libtorch is CPU-only). "
                  "Use --device cpu, or rebuild with -DTorch_DIR pointing at a CUDA build of libtorch.");
    return;
  }
  throw Error("--device " + device + ": unknown device (use cpu or cuda)");
}

std::string torch_build_summary() {
  std::ostringstream s;
  s << "libtorch " << TORCH_VERSION_MAJOR << "." << TORCH_VERSION_MINOR << "." << TORCH_VERSION_PATCH
    << ", CUDA: " << (torch::cuda::is_available() ? "available" : "no");
  return s.str();
}

void set_torch_threads(int threads) {
  retain_freed_heap_memory();  // a training step's tensors are reused, not mapped anew (heap_retention.h)
  if (threads > 0) torch::set_num_threads(threads);
}

struct Trainer::Impl {
  TrainerOptions options;
  ModelConfig& config = options.config;
  FeatureStats stats;
  SegmentDataset train, dev;
  torch::Device device{torch::kCPU};
  Zsmstm model{nullptr};
  FaderDiscriminator dis{nullptr};
  std::unique_ptr<torch::optim::Adam> opt_gen, opt_dis;
  std::int64_t step = 0;
  // Of the last dev_l1(), per order of frame differences (velocity, acceleration, jerk): the
  // model's summed magnitude over the data's.
  static constexpr std::size_t kDevMotionOrders = 3;
  std::array<double, kDevMotionOrders> last_dev_motion_ratios{std::nan(""), std::nan(""), std::nan("")};
  std::int64_t permutation_epoch = -1;
  std::vector<std::size_t> permutation;
  std::shared_ptr<DataParallelGroup> group;  // null: one process
  int rank = 0, world_size = 1;

  Impl(TrainerOptions o, FeatureStats s, std::vector<IntervalFeatures> train_raw, std::vector<IntervalFeatures> dev_raw)
      : options(std::move(o)), stats(std::move(s)) {
    config.validate("config " + config.name);
    check_torch_device(options.device);
    group = options.group;
    if (group) {
      rank = group->rank();
      world_size = group->world_size();
    }
    // Data-parallel on GPUs: one per process of a machine (untested: this libtorch has no CUDA).
    device = options.device == "cuda" && group
                 ? torch::Device(torch::kCUDA, static_cast<c10::DeviceIndex>(
                                                  group->local_rank() % std::max(1, static_cast<int>(torch::cuda::device_count()))))
                 : torch::Device(options.device == "cuda" ? torch::kCUDA : torch::kCPU);
    for (auto& f : train_raw) normalize_features(f, stats);
    for (auto& f : dev_raw) normalize_features(f, stats);
    const auto frames = static_cast<std::size_t>(config.segment_frames);
    const auto hop = static_cast<std::size_t>(config.train_hop);
    train = SegmentDataset(std::move(train_raw), frames, hop);
    dev = SegmentDataset(std::move(dev_raw), frames, frames / 2);
    if (train.size() == 0) throw Error("no training segments: every training interval is shorter than " +
                                       std::to_string(frames) + " frames");
    if (static_cast<std::size_t>(world_size) > global_batch_size())
      throw Error("data-parallel training: world size " + std::to_string(world_size) + " is larger than the global batch (" +
                  std::to_string(global_batch_size()) + " samples): every rank needs at least one sample per step");
    torch::manual_seed(options.seed);
    model = Zsmstm(config, options.style_modalities);
    dis = FaderDiscriminator(config);
    model->to(device);
    dis->to(device);
    opt_gen = std::make_unique<torch::optim::Adam>(
        model->parameters(), torch::optim::AdamOptions(config.lr).betas({config.adam_beta1, config.adam_beta2}));
    opt_dis = std::make_unique<torch::optim::Adam>(
        dis->parameters(), torch::optim::AdamOptions(config.dis_lr).betas({config.adam_beta1, config.adam_beta2}));
  }

  std::size_t steps_per_epoch() const {
    return std::max<std::size_t>(1, train.size() / static_cast<std::size_t>(config.batch_size));
  }

  std::size_t global_batch_size() const { return std::min<std::size_t>(static_cast<std::size_t>(config.batch_size), train.size()); }

  // This rank's contiguous part [first, last) of n items: the first n % world_size ranks take one more.
  std::pair<std::size_t, std::size_t> rank_share(std::size_t n) const {
    const auto w = static_cast<std::size_t>(world_size), r = static_cast<std::size_t>(rank);
    const std::size_t base = n / w, extra = n % w;
    const std::size_t first = r * base + std::min(r, extra);
    return {first, first + base + (r < extra ? 1 : 0)};
  }

  // Data-parallel start: every rank checks that it holds the same run as rank 0 (data, step, config,
  // statistics), then takes rank 0's weights and buffers.
  void synchronise_start() {
    if (!group) return;
    const std::hash<std::string> hash;
    const std::vector<std::pair<std::string, std::int64_t>> fields = {
        {"training segments", static_cast<std::int64_t>(train.size())},
        {"dev segments", static_cast<std::int64_t>(dev.size())},
        {"steps done", step},
        {"seed", static_cast<std::int64_t>(options.seed)},
        {"config (hash)", static_cast<std::int64_t>(hash(model_config_to_json(config)) >> 1)},
        {"normalisation statistics (hash)", static_cast<std::int64_t>(hash(feature_stats_to_json(stats)) >> 1)},
        {"style modalities (hash)", static_cast<std::int64_t>(hash(style_modalities_to_string(options.style_modalities)) >> 1)}};
    auto mine = torch::empty({static_cast<std::int64_t>(fields.size())}, torch::kInt64);
    for (std::size_t i = 0; i < fields.size(); ++i) mine[static_cast<std::int64_t>(i)].fill_(fields[i].second);
    std::vector<torch::Tensor> theirs{mine.clone()};
    group->broadcast_from_rank0(theirs, "the start-up check against rank 0");
    for (std::size_t i = 0; i < fields.size(); ++i) {
      const auto at_rank0 = theirs[0][static_cast<std::int64_t>(i)].item<std::int64_t>();
      if (at_rank0 != fields[i].second)
        throw Error("data-parallel training, rank " + std::to_string(rank) + ": its " + fields[i].first + " (" +
                    std::to_string(fields[i].second) + ") differ from rank 0's (" + std::to_string(at_rank0) +
                    "): every rank must read the same catalog, config, seed and checkpoint");
    }
    std::vector<torch::Tensor> state;
    for (const auto& t : model->parameters()) state.push_back(t);
    for (const auto& t : model->buffers()) state.push_back(t);
    for (const auto& t : dis->parameters()) state.push_back(t);
    for (const auto& t : dis->buffers()) state.push_back(t);
    for (const auto& t : state)
      if (t.scalar_type() != torch::kFloat32) throw Error("data-parallel training: a model tensor is not float32");
    group->broadcast_from_rank0(state, "the initial weights from rank 0");
  }

  std::vector<std::size_t> batch_indices(std::int64_t s) {
    const auto spe = static_cast<std::int64_t>(steps_per_epoch());
    const std::int64_t epoch = s / spe, b = s % spe;
    if (epoch != permutation_epoch) {
      permutation.resize(train.size());
      std::iota(permutation.begin(), permutation.end(), 0);
      std::mt19937_64 rng(mix(options.seed, 1000 + static_cast<std::uint64_t>(epoch)));
      std::shuffle(permutation.begin(), permutation.end(), rng);
      permutation_epoch = epoch;
    }
    const auto bs = std::min<std::size_t>(static_cast<std::size_t>(config.batch_size), train.size());
    const auto begin = permutation.begin() + static_cast<std::ptrdiff_t>(static_cast<std::size_t>(b) * bs);
    return std::vector<std::size_t>(begin, begin + static_cast<std::ptrdiff_t>(bs));
  }

  static void set_lr(torch::optim::Optimizer& opt, double lr) {
    for (auto& group : opt.param_groups()) static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
  }

  StepLosses do_step() {
    model->train();
    dis->train();
    const auto started = std::chrono::steady_clock::now();
    const double communication_before = group ? group->communication_seconds() : 0.0;
    const auto global_content = batch_indices(step);
    std::vector<std::size_t> global_style(global_content.size());
    for (std::size_t k = 0; k < global_content.size(); ++k)
      global_style[k] = train.style_partner(global_content[k], mix(options.seed, mix(static_cast<std::uint64_t>(step), k)));
    // This rank's part of the global batch (all of it in one process).
    const auto [first, last] = rank_share(global_content.size());
    const std::vector<std::size_t> content(global_content.begin() + static_cast<std::ptrdiff_t>(first),
                                           global_content.begin() + static_cast<std::ptrdiff_t>(last));
    const std::vector<std::size_t> style(global_style.begin() + static_cast<std::ptrdiff_t>(first),
                                         global_style.begin() + static_cast<std::ptrdiff_t>(last));
    const std::uint64_t dropout_seed = mix(options.seed, 7 + static_cast<std::uint64_t>(step));
    torch::manual_seed(rank == 0 ? dropout_seed : mix(dropout_seed, static_cast<std::uint64_t>(rank)));
    Batch b = make_batch(train, content, style, device);
    const auto global_rows = static_cast<std::int64_t>(global_content.size());
    const auto gather = [&](const torch::Tensor& local, const char* what) {
      return GatherRows::apply(local, group.get(), static_cast<std::int64_t>(first), global_rows,
                               std::string(what) + " of step " + std::to_string(step));
    };

    StepLosses out;
    const double warm = config.warmup_steps > 0 ? std::min(1.0, static_cast<double>(step + 1) / config.warmup_steps) : 1.0;
    out.lr = config.lr * warm;
    out.lambda = std::min(config.lambda_max, config.lambda_step * static_cast<double>(step));
    set_lr(*opt_gen, out.lr);
    set_lr(*opt_dis, config.dis_lr * warm);

    auto o = model->forward(b.text, b.mel, b.style_text, b.style_mel, b.style_pose);
    // The batch statistics below are over the global batch: data-parallel, every rank gathers
    // pooled h_content (with its gradient) and h_style (a target only: detached).
    const auto h_style = group ? gather(o.h_style.detach(), "h_style") : o.h_style;
    const bool linear = config.fader_loss == "linear";
    const bool confusion = config.fader_loss == "confusion" || linear;
    // linear, confusion: the discriminator sees pooled h_content standardised per dimension over the
    // batch, the gradient through the statistics, so that shrinking a dimension does not hide it.
    // Each scale is floored at a tenth of the mean scale (floor detached), so that a nearly constant
    // dimension's adversarial gradient is not multiplied without bound: it would dominate the global
    // gradient-norm clip and slow the reconstruction (toy: dev L1 3.15 -> 4.53 with a 1e-4 floor).
    auto pooled = group ? gather(o.h_content.mean(1), "pooled h_content") : o.h_content.mean(1);
    if (confusion) {
      const auto scale = pooled.std(0, /*unbiased=*/false, /*keepdim=*/true);
      pooled = (pooled - pooled.mean(0, true)) / torch::max(scale, 0.1 * scale.mean().detach() + 1e-6);
    }

    // Discriminator: regress h_style (detached) from pooled h_content (detached).
    torch::Tensor target;
    if (confusion) {
      dis->update_target_stats(h_style);
      target = dis->standardise(h_style);
    }
    const auto dis_error = [&](const torch::Tensor& predicted) {
      return confusion ? (predicted - target).pow(2).mean() : normalised_style_error(predicted, h_style);
    };
    torch::Tensor l_dis, dis_predicted, linear_w;
    if (linear) {
      dis->update_linear_moments(pooled, target);
      linear_w = dis->linear_weights(config.fader_ridge);
      dis_predicted = pooled.detach().mm(linear_w);
      l_dis = (dis_predicted - target).pow(2).mean();
    }
    for (int k = 0; k < (linear ? 0 : config.dis_steps); ++k) {
      opt_dis->zero_grad();
      dis_predicted = dis->forward(pooled.detach());
      l_dis = dis_error(dis_predicted);
      l_dis.backward();
      torch::nn::utils::clip_grad_norm_(dis->parameters(), config.grad_clip);
      opt_dis->step();
    }
    {  // Its R^2 on this batch: how much better than the batch's own mean target it predicts.
      torch::NoGradGuard no_grad;
      const auto t = confusion ? target : h_style.detach();
      const auto sse = (dis_predicted.detach() - t).pow(2).sum(), sst = (t - t.mean(0, true)).pow(2).sum();
      out.dis_r2 = 1.0 - sse.item<double>() / std::max(sst.item<double>(), 1e-12);
    }

    // Generator: reconstruction + lambda * L_adv. confusion: the variance over the batch of the
    // discriminator's (standardised) predictions, which is about its R^2, is 0 exactly when it says
    // the same for every segment, and has a gradient whenever it tells segments apart.
    // paper_clamp: 1 - clamp(normalised error, 0, 1).
    // Data-parallel: a rank's reconstruction loss is its mean weighted by its share of the global
    // batch (the summed gradients are the global mean's); L_adv, a function of the gathered global
    // batch that every rank computes alike, counts once (GatherRows).
    opt_gen->zero_grad();
    auto l_rec = config.rec_loss == "smooth_l1" ? torch::smooth_l1_loss(o.poses, b.pose) : torch::l1_loss(o.poses, b.pose);
    if (group) l_rec = l_rec * (static_cast<double>(last - first) / static_cast<double>(global_rows));
    const auto predicted = linear ? pooled.mm(linear_w) : dis->forward(pooled);
    auto l_adv = confusion ? (predicted - predicted.mean(0, true)).pow(2).mean()
                           : 1.0 - torch::clamp(normalised_style_error(predicted, h_style), 0.0, 1.0);
    auto total = l_rec + out.lambda * l_adv;
    torch::Tensor l_motion = torch::zeros({}, l_rec.options());
    if (config.motion_loss > 0) {  // how much each segment moves (model/README.md "Motion")
      l_motion = torch::l1_loss(motion_per_segment(o.poses, config.motion_orders, config.motion_lags),
                                motion_per_segment(b.pose, config.motion_orders, config.motion_lags));
      if (group) l_motion = l_motion * (static_cast<double>(last - first) / static_cast<double>(global_rows));
      total = total + config.motion_loss * l_motion;
    }
    const auto forward_done = std::chrono::steady_clock::now();
    total.backward();
    const auto backward_done = std::chrono::steady_clock::now();
    torch::Tensor global_losses = torch::stack({l_rec.detach(), l_motion.detach()});  // summed over ranks with the gradients
    if (group) {
      std::vector<torch::Tensor> grads{global_losses};
      for (const auto& p : model->parameters())
        if (p.grad().defined()) grads.push_back(p.mutable_grad());
      group->all_reduce_sum(grads, "gradients of step " + std::to_string(step));
    }
    const auto all_reduce_done = std::chrono::steady_clock::now();
    torch::nn::utils::clip_grad_norm_(model->parameters(), config.grad_clip);
    opt_gen->step();

    const double forward_communication = group ? group->communication_seconds() - communication_before : 0.0;
    out.seconds.forward = std::chrono::duration<double>(forward_done - started).count() - forward_communication;
    out.seconds.backward = std::chrono::duration<double>(backward_done - forward_done).count();
    out.seconds.all_reduce = forward_communication + std::chrono::duration<double>(all_reduce_done - backward_done).count();
    out.seconds.optimiser = seconds_since(all_reduce_done);
    out.l_rec = global_losses[0].item<double>();
    out.l_motion = global_losses[1].item<double>();
    out.l_adv = l_adv.item<double>();
    out.l_dis = l_dis.item<double>();
    ++step;
    return out;
  }

  // Runs the model over segments in batches; calls visit(batch content indices, output).
  // Segments [begin, end) (default all).
  template <typename Visit>
  void over_segments(const SegmentDataset& data, Visit visit, bool self_style = false, std::size_t begin = 0,
                     std::size_t end = std::numeric_limits<std::size_t>::max()) {
    torch::NoGradGuard no_grad;
    model->eval();
    const std::size_t bs = 64;
    end = std::min(end, data.size());
    for (std::size_t first = begin; first < end; first += bs) {
      std::vector<std::size_t> content, style;
      for (std::size_t i = first; i < std::min(end, first + bs); ++i) {
        content.push_back(i);
        style.push_back(self_style ? i : data.style_partner(i, mix(options.seed, 0xDE7 + i)));
      }
      Batch b = make_batch(data, content, style, device);
      visit(b, model->forward(b.text, b.mel, b.style_text, b.style_mel, b.style_pose));
    }
    model->train();
  }

  torch::Tensor pose_scale() const {  // normalised -> pose/normalize units, per column
    return torch::tensor(stats.pose_std).to(device) / kFeatureStd;
  }

  double dev_l1() {
    if (dev.size() == 0) return std::nan("");
    // [0] the L1 sum, [1] its count, then per order the model's and the data's summed magnitudes.
    std::vector<double> totals(2 + 2 * kDevMotionOrders, 0.0);
    auto scale = pose_scale();
    const auto [first, last] = rank_share(dev.size());
    over_segments(
        dev,
        [&](const Batch& b, const ZsmstmImpl::Output& o) {
          totals[0] += ((o.poses - b.pose).abs() * scale).sum().item<double>();
          totals[1] += static_cast<double>(b.pose.numel());
          torch::Tensor d = o.poses, true_d = b.pose;
          for (std::size_t k = 0; k < kDevMotionOrders; ++k) {
            d = frame_differences(d);
            true_d = frame_differences(true_d);
            totals[2 + 2 * k] += (d.abs() * scale).sum().item<double>();
            totals[3 + 2 * k] += (true_d.abs() * scale).sum().item<double>();
          }
        },
        /*self_style=*/false, first, last);
    if (group) {  // each rank's part of the dev segments
      std::vector<torch::Tensor> reduced{torch::tensor(totals, torch::kFloat64)};
      group->all_reduce_sum(reduced, "dev L1 after step " + std::to_string(step));
      for (std::size_t i = 0; i < totals.size(); ++i) totals[i] = reduced[0][static_cast<std::int64_t>(i)].item<double>();
    }
    for (std::size_t k = 0; k < kDevMotionOrders; ++k)
      last_dev_motion_ratios[k] = totals[3 + 2 * k] > 0 ? totals[2 + 2 * k] / totals[3 + 2 * k] : std::nan("");
    return totals[0] / totals[1];
  }

  double mean_pose_dev_l1() const {
    if (dev.size() == 0) return std::nan("");
    // The training mean pose is 0 after normalisation; its error is |x| in pose/normalize units.
    double sum = 0, count = 0;
    for (std::size_t i = 0; i < dev.size(); ++i) {
      const auto& f = dev.interval_of(i);
      const std::size_t first = dev.segment(i).first;
      for (std::size_t t = 0; t < dev.segment_frames(); ++t)
        for (std::size_t c = 0; c < f.pose.cols; ++c) {
          sum += std::abs(f.pose.at(first + t, c)) * stats.pose_std[c] / kFeatureStd;
          count += 1;
        }
    }
    return sum / count;
  }

  struct ProbeSet {
    torch::Tensor h_content, h_style;  // (n, d_att) pooled over time, (n, style_dim); float64 on the CPU
    std::vector<std::string> speakers;
  };
  ProbeSet probe_set(const SegmentDataset& data) {
    ProbeSet p;
    std::vector<torch::Tensor> contents, styles;
    over_segments(
        data,
        [&](const Batch&, const ZsmstmImpl::Output& o) {
          contents.push_back(o.h_content.mean(1).to(torch::kCPU, torch::kFloat64));
          styles.push_back(o.h_style.to(torch::kCPU, torch::kFloat64));
        },
        /*self_style=*/true);
    p.h_content = torch::cat(contents, 0);
    p.h_style = torch::cat(styles, 0);
    for (std::size_t i = 0; i < data.size(); ++i) p.speakers.push_back(data.interval_of(i).speaker);
    return p;
  }

  // Probes fitted on the training segments, scored on the dev segments (of the same speakers): the
  // target of a segment is its speaker's style, the mean h_style of the speaker's training segments.
  FaderProbeResult fader_probe() {
    ProbeSet fit = probe_set(train);
    ProbeSet eval = dev.size() > 0 ? probe_set(dev) : fit;
    std::map<std::string, torch::Tensor> speaker_style;
    for (std::size_t i = 0; i < fit.speakers.size(); ++i) {
      auto& acc = speaker_style[fit.speakers[i]];
      acc = acc.defined() ? acc + fit.h_style[static_cast<std::int64_t>(i)] : fit.h_style[static_cast<std::int64_t>(i)].clone();
    }
    std::map<std::string, double> counts;
    for (const auto& s : fit.speakers) counts[s] += 1;
    for (auto& [s, acc] : speaker_style) acc = acc / counts[s];
    auto targets = [&](const ProbeSet& p, std::vector<std::int64_t>& keep) {
      std::vector<torch::Tensor> rows;
      for (std::size_t i = 0; i < p.speakers.size(); ++i) {
        auto it = speaker_style.find(p.speakers[i]);
        if (it == speaker_style.end()) continue;
        keep.push_back(static_cast<std::int64_t>(i));
        rows.push_back(it->second);
      }
      return rows.empty() ? torch::Tensor() : torch::stack(rows, 0);
    };
    std::vector<std::int64_t> fit_keep, eval_keep;
    FaderProbeResult none;
    none.r2_from_content = none.r2_from_style = std::nan("");
    auto yf = targets(fit, fit_keep);
    if (fit_keep.empty()) return none;
    auto ye = targets(eval, eval_keep);
    if (eval_keep.empty()) return none;
    auto fi = torch::tensor(fit_keep), ei = torch::tensor(eval_keep);
    FaderProbeResult r;
    r.segments = eval_keep.size();
    r.speakers = speaker_style.size();
    auto r2 = [&](const torch::Tensor& xf_all, const torch::Tensor& xe_all) {
      auto xf = xf_all.index_select(0, fi), xe = xe_all.index_select(0, ei);
      auto xm = xf.mean(0, true), xs = xf.std(0, true, true) + 1e-6, ym = yf.mean(0, true);
      auto w = ridge_fit((xf - xm) / xs, yf - ym, 1.0);
      auto pred = ((xe - xm) / xs).mm(w) + ym;
      auto sse = (pred - ye).pow(2).sum().item<double>();
      auto sst = (ye - ye.mean(0, true)).pow(2).sum().item<double>();
      return sst > 0 ? 1.0 - sse / sst : std::nan("");
    };
    r.r2_from_content = r2(fit.h_content, eval.h_content);
    r.r2_from_style = r2(fit.h_style, eval.h_style);
    return r;
  }

  std::string metadata_json() const {
    nlohmann::ordered_json j;
    j["format"] = "zsm-pipeline ZS-MSTM checkpoint";
    j["config"] = nlohmann::ordered_json::parse(model_config_to_json(config));
    j["joints"] = config.joints;
    j["style_modalities"] = style_modalities_to_string(options.style_modalities);
    j["normalization"] = nlohmann::ordered_json::parse(feature_stats_to_json(stats));
    j["manifest"] = nlohmann::ordered_json::parse(options.manifest_json);
    j["training_state"] = {{"steps", step},
                           {"epochs", static_cast<int>(static_cast<std::size_t>(step) / steps_per_epoch())},
                           {"seed", options.seed},
                           {"steps_per_epoch", steps_per_epoch()}};
    return json_text(j, 1);
  }

  // {weights archive (model + discriminator), optimiser archive (both Adam states)}.
  std::pair<std::string, std::string> archives() {
    torch::serialize::OutputArchive weights, optimizers, m, d, og, od;
    model->to(torch::kCPU);
    dis->to(torch::kCPU);
    model->save(m);
    dis->save(d);
    opt_gen->save(og);
    opt_dis->save(od);
    weights.write("model", m);
    weights.write("discriminator", d);
    optimizers.write("adam_generator", og);
    optimizers.write("adam_discriminator", od);
    std::ostringstream w, o;
    weights.save_to(w);
    optimizers.save_to(o);
    model->to(device);
    dis->to(device);
    return {w.str(), o.str()};
  }

  void load_weights(const std::string& bytes, const std::string& optimizer_bytes, const std::string& path) {
    try {
      torch::serialize::InputArchive root, optimizers, m, d, og, od;
      root.load_from(bytes.data(), bytes.size(), device);
      optimizers.load_from(optimizer_bytes.data(), optimizer_bytes.size(), device);
      root.read("model", m);
      load_module_strict(*model, m, path);
      root.read("discriminator", d);
      load_module_strict(*dis, d, path);
      optimizers.read("adam_generator", og);
      opt_gen->load(og);
      optimizers.read("adam_discriminator", od);
      opt_dis->load(od);
    } catch (const c10::Error& e) {
      throw InputError(path, std::string("checkpoint weights do not fit this config: ") + e.what_without_backtrace());
    }
  }
};

Trainer::Trainer(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}

Trainer::Trainer(TrainerOptions options, std::vector<IntervalFeatures> train, std::vector<IntervalFeatures> dev) {
  options.config.validate("config " + options.config.name);
  FeatureStats stats = compute_feature_stats(train, options.config.mel_bins);
  impl_ = std::make_unique<Impl>(std::move(options), std::move(stats), std::move(train), std::move(dev));
  impl_->synchronise_start();
}

Trainer Trainer::resume(const std::string& checkpoint, const ModelConfig& expected_config,
                        std::vector<IntervalFeatures> train, std::vector<IntervalFeatures> dev, const std::string& device,
                        std::shared_ptr<DataParallelGroup> group) {
  const CheckpointFile file = read_checkpoint_file(checkpoint);
  CheckpointInfo info;
  parse_checkpoint_metadata(file.metadata_json, checkpoint, info);
  // The number of epochs is how long to run, not what is trained: a resume may extend it.
  ModelConfig comparable = expected_config;
  comparable.epochs = info.config.epochs;
  const auto differences = model_config_differences(info.config, comparable);
  if (!differences.empty()) {
    std::string list;
    for (const auto& d : differences) list += (list.empty() ? "" : "; ") + d;
    throw InputError(checkpoint, "checkpoint was trained with config \"" + info.config.name + "\", which differs from the requested config \"" +
                                     expected_config.name + "\" (" + list +
                                     "): resume with the same --config, or train a new model with another --out");
  }
  const auto meta = nlohmann::ordered_json::parse(file.metadata_json);  // keeps key order: same state, same hash
  TrainerOptions options;
  options.config = info.config;
  options.config.epochs = expected_config.epochs;
  options.style_modalities = info.style_modalities;
  options.seed = meta.at("training_state").at("seed").get<std::uint64_t>();
  options.device = device;
  options.manifest_json = json_text(meta.at("manifest"));
  options.group = std::move(group);
  auto impl = std::make_unique<Impl>(std::move(options), info.stats, std::move(train), std::move(dev));
  impl->load_weights(file.weights, file.optimizer_state, checkpoint);
  impl->step = info.steps;
  impl->synchronise_start();
  return Trainer(std::move(impl));
}

Trainer::~Trainer() = default;
Trainer::Trainer(Trainer&&) noexcept = default;
Trainer& Trainer::operator=(Trainer&&) noexcept = default;

StepLosses Trainer::step() { return impl_->do_step(); }
std::int64_t Trainer::steps_done() const { return impl_->step; }
std::size_t Trainer::steps_per_epoch() const { return impl_->steps_per_epoch(); }
int Trainer::epochs_done() const { return static_cast<int>(static_cast<std::size_t>(impl_->step) / impl_->steps_per_epoch()); }
std::size_t Trainer::train_segments() const { return impl_->train.size(); }
std::size_t Trainer::dev_segments() const { return impl_->dev.size(); }
const ModelConfig& Trainer::config() const { return impl_->config; }
const FeatureStats& Trainer::stats() const { return impl_->stats; }
double Trainer::dev_l1() { return impl_->dev_l1(); }
double Trainer::mean_pose_dev_l1() const { return impl_->mean_pose_dev_l1(); }
double Trainer::dev_motion_ratio() const { return impl_->last_dev_motion_ratios[0]; }
double Trainer::dev_acceleration_ratio() const { return impl_->last_dev_motion_ratios[1]; }
double Trainer::dev_jerk_ratio() const { return impl_->last_dev_motion_ratios[2]; }
FaderProbeResult Trainer::fader_probe() { return impl_->fader_probe(); }

std::string Trainer::save(const std::string& path) {
  const auto [weights, optimizers] = impl_->archives();
  return write_checkpoint_file(path, impl_->metadata_json(), weights, optimizers);
}

std::vector<float> Trainer::flat_parameters() const {
  std::vector<float> out;
  auto add = [&](const std::vector<torch::Tensor>& params) {
    for (const auto& p : params) {
      auto c = p.detach().to(torch::kCPU).contiguous().view(-1);
      out.insert(out.end(), c.data_ptr<float>(), c.data_ptr<float>() + c.numel());
    }
  };
  add(impl_->model->parameters());
  add(impl_->dis->parameters());
  return out;
}

}  // namespace zsm
