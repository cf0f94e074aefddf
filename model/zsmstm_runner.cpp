#include "model/zsmstm_runner.h"

#include <algorithm>

#include "core/error.h"
#include "model/trainer.h"
#include "model/zsmstm_modules.h"

namespace zsm {

struct ZsmstmRunner::Impl {
  CheckpointInfo info;
  torch::Device device{torch::kCPU};
  Zsmstm model{nullptr};

  torch::Tensor tensor(const Array2D<float>& a) const {
    return torch::from_blob(const_cast<float*>(a.values.data()),
                            {1, static_cast<std::int64_t>(a.rows), static_cast<std::int64_t>(a.cols)}, torch::kFloat32)
        .clone()
        .to(device);
  }

  // (B, rows, cols) from B arrays of equal shape.
  torch::Tensor batch(const std::vector<const Array2D<float>*>& arrays) const {
    const auto rows = static_cast<std::int64_t>(arrays.front()->rows), cols = static_cast<std::int64_t>(arrays.front()->cols);
    auto out = torch::empty({static_cast<std::int64_t>(arrays.size()), rows, cols}, torch::kFloat32);
    float* dst = out.data_ptr<float>();
    for (const auto* a : arrays) dst = std::copy(a->values.begin(), a->values.end(), dst);
    return out.to(device);
  }

  IntervalFeatures normalised(const IntervalFeatures& f) const {
    if (f.frames() != static_cast<std::size_t>(info.config.segment_frames) || f.text.rows != f.frames() || f.mel.rows != f.frames())
      throw Error("ZS-MSTM inputs must have " + std::to_string(info.config.segment_frames) + " frames, got " +
                  std::to_string(f.frames()) + " (" + f.path + ")");
    IntervalFeatures n = f;
    normalize_features(n, info.stats);
    return n;
  }
};

ZsmstmRunner::ZsmstmRunner(const std::string& checkpoint, const std::string& device) : impl_(std::make_unique<Impl>()) {
  check_torch_device(device);
  impl_->device = torch::Device(device == "cuda" ? torch::kCUDA : torch::kCPU);
  const CheckpointFile file = read_checkpoint_file(checkpoint);
  impl_->info.path = checkpoint;
  impl_->info.content_hash = file.content_hash;
  parse_checkpoint_metadata(file.metadata_json, checkpoint, impl_->info);
  impl_->model = Zsmstm(impl_->info.config, impl_->info.style_modalities);
  try {
    torch::serialize::InputArchive root, m;
    root.load_from(file.weights.data(), file.weights.size(), impl_->device);
    root.read("model", m);
    load_module_strict(*impl_->model, m, checkpoint);
  } catch (const c10::Error& e) {
    throw InputError(checkpoint, std::string("checkpoint weights do not fit its config: ") + e.what_without_backtrace());
  }
  impl_->model->to(impl_->device);
  impl_->model->eval();
}

ZsmstmRunner::~ZsmstmRunner() = default;
ZsmstmRunner::ZsmstmRunner(ZsmstmRunner&&) noexcept = default;
ZsmstmRunner& ZsmstmRunner::operator=(ZsmstmRunner&&) noexcept = default;

const CheckpointInfo& ZsmstmRunner::info() const { return impl_->info; }
std::size_t ZsmstmRunner::style_dim() const { return static_cast<std::size_t>(impl_->info.config.style_dim()); }

std::vector<float> ZsmstmRunner::segment_style(const IntervalFeatures& segment) const {
  torch::NoGradGuard no_grad;
  const IntervalFeatures n = impl_->normalised(segment);
  auto s = impl_->model->style(impl_->tensor(n.text), impl_->tensor(n.mel), impl_->tensor(n.pose)).to(torch::kCPU).contiguous();
  return std::vector<float>(s.data_ptr<float>(), s.data_ptr<float>() + s.numel());
}

std::vector<float> ZsmstmRunner::style_embedding(const std::vector<IntervalFeatures>& segments) const {
  if (segments.empty()) throw Error("style_embedding: no segments given");
  std::vector<float> mean(style_dim(), 0.f);
  for (const auto& seg : segments) {
    const auto s = segment_style(seg);
    for (std::size_t k = 0; k < mean.size(); ++k) mean[k] += s[k] / static_cast<float>(segments.size());
  }
  return mean;
}

std::vector<std::vector<float>> ZsmstmRunner::segment_styles(const std::vector<IntervalFeatures>& segments) const {
  if (segments.empty()) return {};
  torch::NoGradGuard no_grad;
  std::vector<IntervalFeatures> n;
  n.reserve(segments.size());
  for (const auto& s : segments) n.push_back(impl_->normalised(s));
  std::vector<const Array2D<float>*> text, mel, pose;
  for (const auto& f : n) {
    text.push_back(&f.text);
    mel.push_back(&f.mel);
    pose.push_back(&f.pose);
  }
  auto s = impl_->model->style(impl_->batch(text), impl_->batch(mel), impl_->batch(pose)).to(torch::kCPU).contiguous();
  const auto dim = static_cast<std::size_t>(s.size(1));
  std::vector<std::vector<float>> out(segments.size());
  for (std::size_t b = 0; b < out.size(); ++b) out[b].assign(s.data_ptr<float>() + b * dim, s.data_ptr<float>() + (b + 1) * dim);
  return out;
}

std::vector<Array2D<float>> ZsmstmRunner::generate_batch(const std::vector<IntervalFeatures>& contents,
                                                         const std::vector<std::vector<float>>& styles) const {
  if (contents.size() != styles.size())
    throw Error("generate_batch: " + std::to_string(contents.size()) + " contents but " + std::to_string(styles.size()) + " styles");
  if (contents.empty()) return {};
  for (const auto& style : styles)
    if (style.size() != style_dim())
      throw Error("style vector has " + std::to_string(style.size()) + " values, this checkpoint's style has " +
                  std::to_string(style_dim()));
  torch::NoGradGuard no_grad;
  std::vector<IntervalFeatures> n;
  n.reserve(contents.size());
  for (const auto& c : contents) n.push_back(impl_->normalised(c));
  std::vector<const Array2D<float>*> text, mel;
  for (const auto& f : n) {
    text.push_back(&f.text);
    mel.push_back(&f.mel);
  }
  auto h_content = impl_->model->content(impl_->batch(text), impl_->batch(mel));
  auto h_style = torch::empty({static_cast<std::int64_t>(styles.size()), static_cast<std::int64_t>(style_dim())}, torch::kFloat32);
  float* dst = h_style.data_ptr<float>();
  for (const auto& style : styles) dst = std::copy(style.begin(), style.end(), dst);
  auto poses = impl_->model->generator->forward(h_content, h_style.to(impl_->device)).to(torch::kCPU).contiguous();
  const auto rows = static_cast<std::size_t>(poses.size(1)), cols = static_cast<std::size_t>(poses.size(2));
  std::vector<Array2D<float>> out;
  out.reserve(contents.size());
  for (std::size_t b = 0; b < contents.size(); ++b) {
    Array2D<float> p(rows, cols);
    std::copy(poses.data_ptr<float>() + b * rows * cols, poses.data_ptr<float>() + (b + 1) * rows * cols, p.values.begin());
    out.push_back(denormalize_pose(p, impl_->info.stats));
  }
  return out;
}

Array2D<float> ZsmstmRunner::generate(const IntervalFeatures& content, const std::vector<float>& style) const {
  if (style.size() != style_dim())
    throw Error("style vector has " + std::to_string(style.size()) + " values, this checkpoint's style has " +
                std::to_string(style_dim()));
  torch::NoGradGuard no_grad;
  const IntervalFeatures n = impl_->normalised(content);
  auto h_content = impl_->model->content(impl_->tensor(n.text), impl_->tensor(n.mel));
  auto h_style = torch::from_blob(const_cast<float*>(style.data()), {1, static_cast<std::int64_t>(style.size())}, torch::kFloat32)
                     .clone()
                     .to(impl_->device);
  auto poses = impl_->model->generator->forward(h_content, h_style).to(torch::kCPU).contiguous();
  Array2D<float> out(static_cast<std::size_t>(poses.size(1)), static_cast<std::size_t>(poses.size(2)));
  std::copy(poses.data_ptr<float>(), poses.data_ptr<float>() + poses.numel(), out.values.begin());
  return denormalize_pose(out, impl_->info.stats);
}

}  // namespace zsm
