#include "model/zsmstm_runner.h"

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
