#include "model/module_checks.h"

#include "model/zsmstm_modules.h"

namespace zsm {

namespace {
std::vector<std::int64_t> shape(const torch::Tensor& t) { return t.sizes().vec(); }
}  // namespace

std::map<std::string, std::vector<std::int64_t>> module_output_shapes(const ModelConfig& c, StyleModalities m, std::int64_t batch) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(1);
  Zsmstm model(c, m);
  FaderDiscriminator dis(c);
  model->eval();
  const std::int64_t s = c.segment_frames;
  auto text = torch::randn({batch, s, c.text_dim});
  auto mel = torch::randn({batch, s, c.mel_window_frames * c.mel_bins});
  auto pose = torch::randn({batch, s, c.pose_dim()});
  auto [frames, cls] = model->speech->forward(mel);
  auto o = model->forward(text, mel, text, mel, pose);
  return {{"speech_frames", shape(frames)}, {"speech_cls", shape(cls)},       {"h_content", shape(o.h_content)},
          {"h_style", shape(o.h_style)},    {"poses", shape(o.poses)},        {"discriminator", shape(dis->forward(o.h_content.mean(1)))}};
}

std::vector<float> style_statistics_of(const ModelConfig& c, StyleModalities m, const std::vector<float>& pose) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(1);
  Zsmstm model(c, m);
  model->eval();
  const std::int64_t frames = static_cast<std::int64_t>(pose.size()) / c.pose_dim();
  auto poses = torch::tensor(pose).reshape({1, frames, c.pose_dim()});
  auto h_style = model->style(torch::randn({1, frames, c.text_dim}), torch::randn({1, frames, c.mel_window_frames * c.mel_bins}), poses);
  auto statistics = h_style.slice(1, c.style_statistics_offset()).contiguous();
  return {statistics.data_ptr<float>(), statistics.data_ptr<float>() + statistics.numel()};
}

std::vector<float> generator_output_without_its_out_layer(const ModelConfig& c, const std::vector<float>& h_style) {
  torch::NoGradGuard no_grad;
  torch::manual_seed(1);
  Generator g(c);
  g->eval();
  g->out->weight.zero_();
  g->out->bias.zero_();
  auto poses = g->forward(torch::randn({1, c.segment_frames, c.content_dim()}), torch::tensor(h_style).reshape({1, -1}));
  auto first = poses.select(1, 0).contiguous();
  return {first.data_ptr<float>(), first.data_ptr<float>() + first.numel()};
}

namespace {
// A generator initialised from `seed` (eval mode) and random inputs for `batch` segments drawn
// after its weights.
struct SeededGenerator {
  Generator g;
  torch::Tensor h_content, h_style;
};
SeededGenerator seeded_generator(const ModelConfig& c, std::uint64_t seed, std::int64_t batch) {
  torch::manual_seed(seed);
  SeededGenerator s{Generator(c), {}, {}};
  s.g->eval();
  s.h_content = torch::randn({batch, c.segment_frames, c.content_dim()});
  s.h_style = torch::randn({batch, c.style_dim()});
  return s;
}
}  // namespace

std::vector<float> generator_poses(const ModelConfig& c, std::uint64_t seed) {
  torch::NoGradGuard no_grad;
  auto [g, h_content, h_style] = seeded_generator(c, seed, 1);
  auto poses = g->forward(h_content, h_style).contiguous();
  return {poses.data_ptr<float>(), poses.data_ptr<float>() + poses.numel()};
}

std::vector<double> generator_change_per_frame(const ModelConfig& c, int frame, std::uint64_t seed) {
  torch::NoGradGuard no_grad;
  auto [g, h_content, h_style] = seeded_generator(c, seed, 2);
  auto before = g->forward(h_content, h_style);
  auto changed = h_content.clone();
  changed.select(1, frame).add_(torch::randn({2, c.content_dim()}) * 3.0);
  auto diff = (g->forward(changed, h_style) - before).abs().amax({0, 2}).to(torch::kFloat64).contiguous();
  return {diff.data_ptr<double>(), diff.data_ptr<double>() + diff.numel()};
}

}  // namespace zsm
