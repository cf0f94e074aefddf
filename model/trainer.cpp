#include "model/trainer.h"

#include <ATen/Parallel.h>
#include <torch/cuda.h>

#include <algorithm>
#include <map>
#include <cmath>
#include <nlohmann/json.hpp>
#include <numeric>
#include <random>
#include <sstream>

#include "core/error.h"
#include "model/checkpoint_info.h"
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
  std::int64_t permutation_epoch = -1;
  std::vector<std::size_t> permutation;

  Impl(TrainerOptions o, FeatureStats s, std::vector<IntervalFeatures> train_raw, std::vector<IntervalFeatures> dev_raw)
      : options(std::move(o)), stats(std::move(s)) {
    config.validate("config " + config.name);
    check_torch_device(options.device);
    device = torch::Device(options.device == "cuda" ? torch::kCUDA : torch::kCPU);
    for (auto& f : train_raw) normalize_features(f, stats);
    for (auto& f : dev_raw) normalize_features(f, stats);
    const auto frames = static_cast<std::size_t>(config.segment_frames);
    const auto hop = static_cast<std::size_t>(config.train_hop);
    train = SegmentDataset(std::move(train_raw), frames, hop);
    dev = SegmentDataset(std::move(dev_raw), frames, frames / 2);
    if (train.size() == 0) throw Error("no training segments: every training interval is shorter than " +
                                       std::to_string(frames) + " frames");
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
    const auto content = batch_indices(step);
    std::vector<std::size_t> style(content.size());
    for (std::size_t k = 0; k < content.size(); ++k)
      style[k] = train.style_partner(content[k], mix(options.seed, mix(static_cast<std::uint64_t>(step), k)));
    torch::manual_seed(mix(options.seed, 7 + static_cast<std::uint64_t>(step)));
    Batch b = make_batch(train, content, style, device);

    StepLosses out;
    const double warm = config.warmup_steps > 0 ? std::min(1.0, static_cast<double>(step + 1) / config.warmup_steps) : 1.0;
    out.lr = config.lr * warm;
    out.lambda = std::min(config.lambda_max, config.lambda_step * static_cast<double>(step));
    set_lr(*opt_gen, out.lr);
    set_lr(*opt_dis, config.dis_lr * warm);

    auto o = model->forward(b.text, b.mel, b.style_text, b.style_mel, b.style_pose);
    const bool linear = config.fader_loss == "linear";
    const bool confusion = config.fader_loss == "confusion" || linear;
    // linear, confusion: the discriminator sees pooled h_content standardised per dimension over the
    // batch, the gradient through the statistics, so that shrinking a dimension does not hide it.
    // Each scale is floored at a tenth of the mean scale (floor detached), so that a nearly constant
    // dimension's adversarial gradient is not multiplied without bound: it would dominate the global
    // gradient-norm clip and slow the reconstruction (toy: dev L1 3.15 -> 4.53 with a 1e-4 floor).
    auto pooled = o.h_content.mean(1);
    if (confusion) {
      const auto scale = pooled.std(0, /*unbiased=*/false, /*keepdim=*/true);
      pooled = (pooled - pooled.mean(0, true)) / torch::max(scale, 0.1 * scale.mean().detach() + 1e-6);
    }

    // Discriminator: regress h_style (detached) from pooled h_content (detached).
    torch::Tensor target;
    if (confusion) {
      dis->update_target_stats(o.h_style);
      target = dis->standardise(o.h_style);
    }
    const auto dis_error = [&](const torch::Tensor& predicted) {
      return confusion ? (predicted - target).pow(2).mean() : normalised_style_error(predicted, o.h_style);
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
      const auto t = confusion ? target : o.h_style.detach();
      const auto sse = (dis_predicted.detach() - t).pow(2).sum(), sst = (t - t.mean(0, true)).pow(2).sum();
      out.dis_r2 = 1.0 - sse.item<double>() / std::max(sst.item<double>(), 1e-12);
    }

    // Generator: reconstruction + lambda * L_adv. confusion: the variance over the batch of the
    // discriminator's (standardised) predictions, which is about its R^2, is 0 exactly when it says
    // the same for every segment, and has a gradient whenever it tells segments apart.
    // paper_clamp: 1 - clamp(normalised error, 0, 1).
    opt_gen->zero_grad();
    auto l_rec = config.rec_loss == "smooth_l1" ? torch::smooth_l1_loss(o.poses, b.pose) : torch::l1_loss(o.poses, b.pose);
    const auto predicted = linear ? pooled.mm(linear_w) : dis->forward(pooled);
    auto l_adv = confusion ? (predicted - predicted.mean(0, true)).pow(2).mean()
                           : 1.0 - torch::clamp(normalised_style_error(predicted, o.h_style), 0.0, 1.0);
    auto total = l_rec + out.lambda * l_adv;
    total.backward();
    torch::nn::utils::clip_grad_norm_(model->parameters(), config.grad_clip);
    opt_gen->step();

    out.l_rec = l_rec.item<double>();
    out.l_adv = l_adv.item<double>();
    out.l_dis = l_dis.item<double>();
    ++step;
    return out;
  }

  // Runs the model over segments in batches; calls visit(batch content indices, output).
  template <typename Visit>
  void over_segments(const SegmentDataset& data, Visit visit, bool self_style = false) {
    torch::NoGradGuard no_grad;
    model->eval();
    const std::size_t bs = 64;
    for (std::size_t first = 0; first < data.size(); first += bs) {
      std::vector<std::size_t> content, style;
      for (std::size_t i = first; i < std::min(data.size(), first + bs); ++i) {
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
    double sum = 0, count = 0;
    auto scale = pose_scale();
    over_segments(dev, [&](const Batch& b, const ZsmstmImpl::Output& o) {
      sum += ((o.poses - b.pose).abs() * scale).sum().item<double>();
      count += static_cast<double>(b.pose.numel());
    });
    return sum / count;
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
    return j.dump(1);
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
}

Trainer Trainer::resume(const std::string& checkpoint, const ModelConfig& expected_config,
                        std::vector<IntervalFeatures> train, std::vector<IntervalFeatures> dev, const std::string& device) {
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
  options.manifest_json = meta.at("manifest").dump();
  auto impl = std::make_unique<Impl>(std::move(options), info.stats, std::move(train), std::move(dev));
  impl->load_weights(file.weights, file.optimizer_state, checkpoint);
  impl->step = info.steps;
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
