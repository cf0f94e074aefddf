#include "model/zsmstm_modules.h"

#include <limits>

#include "model/lstm_last_hidden.h"

namespace zsm {

namespace {

torch::Tensor self_attend(torch::nn::MultiheadAttention& attention, const torch::Tensor& seq_first) {
  return std::get<0>(attention->forward(seq_first, seq_first, seq_first, {}, /*need_weights=*/false));
}

}  // namespace

SpeechEncoderImpl::SpeechEncoderImpl(const ModelConfig& c)
    : frames(c.segment_frames),
      window(c.mel_window_frames),
      bins(c.mel_bins),
      freq_patch(c.speech_freq_patch),
      patches(c.speech_tokens_per_frame()) {
  patch_embed = register_module("patch_embed", torch::nn::Linear(window * freq_patch, c.speech_dim));
  position = register_parameter("position", torch::randn({1, 1 + frames * patches, c.speech_dim}) * 0.02);
  cls = register_parameter("cls", torch::zeros({1, 1, c.speech_dim}));
  auto layer = torch::nn::TransformerEncoderLayer(torch::nn::TransformerEncoderLayerOptions(c.speech_dim, c.speech_heads)
                                                      .dim_feedforward(c.speech_ff_dim)
                                                      .dropout(c.dropout));
  encoder = register_module("encoder", torch::nn::TransformerEncoder(torch::nn::TransformerEncoderOptions(layer, c.speech_layers)));
}

torch::Tensor SpeechEncoderImpl::tokens(const torch::Tensor& mel) {
  const auto b = mel.size(0), s = mel.size(1);
  // (B, S, W*bins) -> (B, S, W, P, fp) -> (B, S, P, W*fp): one patch per (frame, frequency band).
  auto x = mel.reshape({b, s, window, patches, freq_patch}).permute({0, 1, 3, 2, 4}).reshape({b, s * patches, window * freq_patch});
  x = patch_embed->forward(x) + position.slice(1, 1, 1 + s * patches);
  return torch::cat({(cls + position.slice(1, 0, 1)).expand({b, 1, cls.size(2)}), x}, 1).transpose(0, 1);
}

std::pair<torch::Tensor, torch::Tensor> SpeechEncoderImpl::forward(const torch::Tensor& mel) {
  const auto b = mel.size(0), s = mel.size(1);
  auto y = encoder->forward(tokens(mel)).transpose(0, 1);  // (B, 1 + S*P, D)
  auto per_frame = y.slice(1, 1).reshape({b, s, patches, y.size(2)}).mean(2);
  return {per_frame, y.select(1, 0)};
}

torch::Tensor SpeechEncoderImpl::cls_vector(const torch::Tensor& mel) {
  const auto& layers = *encoder->layers;
  auto& last = *layers[layers.size() - 1]->as<torch::nn::TransformerEncoderLayer>();
  if (!c10::get_if<torch::enumtype::kReLU>(&last.options.activation()) || !encoder->norm.is_empty())
    return forward(mel).second;  // a layout the [CLS]-only layer below does not replicate
  auto x = tokens(mel);  // (1 + S*P, B, D)
  for (std::size_t l = 0; l + 1 < layers.size(); ++l) x = layers[l]->as<torch::nn::TransformerEncoderLayer>()->forward(x);
  // The last layer as torch::nn::TransformerEncoderLayerImpl::forward computes it (post-norm,
  // ReLU, the shipped configs' choice and TransformerEncoderLayerOptions' default), for row 0.
  const auto query = x.slice(0, 0, 1);
  auto y = last.norm1(query + last.dropout1(std::get<0>(last.self_attn->forward(query, x, x, {}, /*need_weights=*/false))));
  y = last.norm2(y + last.dropout2(last.linear2(last.dropout(torch::relu(last.linear1(y))))));
  return y.select(0, 0);
}

ContentEncoderImpl::ContentEncoderImpl(const ModelConfig& c) {
  if (c.text_proj_dim > 0) text_proj = register_module("text_proj", torch::nn::Linear(c.text_dim, c.text_proj_dim));
  attention = register_module("attention", torch::nn::MultiheadAttention(
                                               torch::nn::MultiheadAttentionOptions(c.content_dim(), c.content_heads).dropout(c.dropout)));
  norm = register_module("norm", torch::nn::LayerNorm(torch::nn::LayerNormOptions({c.content_dim()})));
}

torch::Tensor ContentEncoderImpl::forward(const torch::Tensor& speech, const torch::Tensor& text) {
  auto t = text_proj ? text_proj->forward(text) : text;
  auto x = torch::cat({speech, t}, 2).transpose(0, 1);  // (S, B, A)
  return norm->forward(x + self_attend(attention, x)).transpose(0, 1);
}

StyleEncoderImpl::StyleEncoderImpl(const ModelConfig& c, StyleModalities m)
    : modalities(m), hidden(c.style_lstm_hidden), statistics_dim(c.style_statistics_dim()) {
  lstm = register_module("lstm", torch::nn::LSTM(torch::nn::LSTMOptions(c.pose_dim(), c.style_lstm_hidden)
                                                     .num_layers(c.style_lstm_layers)
                                                     .batch_first(true)));
  if (c.text_proj_dim > 0) text_proj = register_module("text_proj", torch::nn::Linear(c.text_dim, c.text_proj_dim));
  pose_token = register_module("pose_token", torch::nn::Linear(c.style_lstm_hidden, c.content_dim()));
  speech_token = register_module("speech_token", torch::nn::Linear(c.speech_dim, c.content_dim()));
  text_token = register_module("text_token", torch::nn::Linear(c.text_width(), c.content_dim()));
  attention = register_module("attention", torch::nn::MultiheadAttention(
                                               torch::nn::MultiheadAttentionOptions(c.content_dim(), c.style_heads).dropout(c.dropout)));
}

torch::Tensor StyleEncoderImpl::forward(const torch::Tensor& pose, const torch::Tensor& speech_cls, const torch::Tensor& text) {
  const auto b = pose.size(0);
  std::vector<torch::Tensor> tokens;
  torch::Tensor pose_vector;
  if (modalities.pose) {
    // The last layer's last hidden state (B, H); libtorch's own LSTM where the fast one does not fit
    // (a GPU, another LSTM layout).
    pose_vector = lstm_last_hidden_fits(lstm, pose) ? lstm_last_hidden(pose, lstm->all_weights())
                                                    : std::get<0>(std::get<1>(lstm->forward(pose))).select(0, -1);
    tokens.push_back(pose_token->forward(pose_vector));
  } else {
    pose_vector = torch::zeros({b, hidden}, pose.options());
  }
  if (modalities.speech) tokens.push_back(speech_token->forward(speech_cls));
  if (modalities.text) {
    auto t = text_proj ? text_proj->forward(text) : text;
    tokens.push_back(text_token->forward(t.mean(1)));
  }
  auto x = torch::stack(tokens, 0);  // (n, B, A)
  auto pooled = (x + self_attend(attention, x)).mean(0);
  if (statistics_dim == 0) return torch::cat({pooled, pose_vector}, 1);
  torch::Tensor statistics;
  if (modalities.pose) {
    statistics = torch::cat({pose.mean(1), pose.std(1, /*unbiased=*/false), pose.diff(1, 1).abs().mean(1)}, 1);
  } else {
    statistics = torch::zeros({b, statistics_dim}, pose.options());
  }
  return torch::cat({pooled, pose_vector, statistics}, 1);
}

GeneratorImpl::GeneratorImpl(const ModelConfig& c) {
  dense = register_module("dense", torch::nn::Linear(c.content_dim() + c.style_dim(), c.d_model));
  position = register_parameter("position", torch::randn({1, c.segment_frames, c.d_model}) * 0.02);
  causal_mask = register_buffer(
      "causal_mask", torch::triu(torch::full({c.segment_frames, c.segment_frames}, -std::numeric_limits<float>::infinity()), 1));
  auto layer = torch::nn::TransformerDecoderLayer(
      torch::nn::TransformerDecoderLayerOptions(c.d_model, c.decoder_heads).dim_feedforward(c.decoder_ff_dim).dropout(c.dropout));
  decoder = register_module("decoder", torch::nn::TransformerDecoder(torch::nn::TransformerDecoderOptions(layer, c.decoder_layers)));
  out = register_module("out", torch::nn::Linear(c.d_model, c.pose_dim()));
  if (c.style_pose_statistics) mean_pose_at = c.style_statistics_offset();  // the statistics start with the mean pose
  smoothing_passes = c.output_smoothing;
}

torch::Tensor GeneratorImpl::forward(const torch::Tensor& h_content, const torch::Tensor& h_style) {
  const auto b = h_content.size(0), s = h_content.size(1);
  auto style = h_style.unsqueeze(1).expand({b, s, h_style.size(1)});
  auto x = (dense->forward(torch::cat({h_content, style}, 2)) + position.slice(1, 0, s)).transpose(0, 1);
  auto mask = causal_mask.slice(0, 0, s).slice(1, 0, s);
  auto y = decoder->forward(x, x, mask, mask).transpose(0, 1);
  auto poses = out->forward(y);
  for (int k = 0; k < smoothing_passes && s > 1; ++k) {  // [1 2 1] / 4 over frames, edges repeated
    const auto before = torch::cat({poses.slice(1, 0, 1), poses.slice(1, 0, s - 1)}, 1);
    const auto after = torch::cat({poses.slice(1, 1), poses.slice(1, s - 1)}, 1);
    poses = 0.5 * poses + 0.25 * (before + after);
  }
  if (mean_pose_at < 0) return poses;
  const auto mean_pose = h_style.slice(1, mean_pose_at, mean_pose_at + out->options.out_features());
  return poses + mean_pose.unsqueeze(1);
}

FaderDiscriminatorImpl::FaderDiscriminatorImpl(const ModelConfig& c) {
  // confusion: leaky units, so that the encoders cannot silence it by driving its units below zero.
  const auto activation = [&]() -> torch::nn::AnyModule {
    if (c.fader_loss == "confusion") return torch::nn::AnyModule(torch::nn::LeakyReLU(torch::nn::LeakyReLUOptions().negative_slope(0.2)));
    return torch::nn::AnyModule(torch::nn::ReLU());
  };
  torch::nn::Sequential seq;
  seq->push_back(torch::nn::Linear(c.content_dim(), c.dis_hidden));
  seq->push_back(activation());
  seq->push_back(torch::nn::Linear(c.dis_hidden, c.dis_hidden));
  seq->push_back(activation());
  seq->push_back(torch::nn::Linear(c.dis_hidden, c.style_dim()));
  mlp = register_module("mlp", seq);
  target_mean = register_buffer("target_mean", torch::zeros({c.style_dim()}));
  target_var = register_buffer("target_var", torch::ones({c.style_dim()}));
  target_batches = register_buffer("target_batches", torch::zeros({1}));
  xtx = register_buffer("xtx", torch::zeros({c.content_dim(), c.content_dim()}));
  xty = register_buffer("xty", torch::zeros({c.content_dim(), c.style_dim()}));
}

void FaderDiscriminatorImpl::update_linear_moments(const torch::Tensor& x, const torch::Tensor& y) {
  torch::NoGradGuard no_grad;
  const auto n = static_cast<double>(x.size(0));
  const bool first = xtx.abs().sum().item<double>() == 0;
  const double momentum = first ? 1.0 : 0.05;
  xtx.mul_(1 - momentum).add_(x.detach().t().mm(x.detach()) / n, momentum);
  xty.mul_(1 - momentum).add_(x.detach().t().mm(y.detach()) / n, momentum);
}

torch::Tensor FaderDiscriminatorImpl::linear_weights(double ridge) const {
  torch::NoGradGuard no_grad;
  const auto eye = torch::eye(xtx.size(0), xtx.options());
  return at::linalg_solve(xtx + ridge * eye, xty);
}

torch::Tensor FaderDiscriminatorImpl::forward(const torch::Tensor& pooled) { return mlp->forward(pooled); }

void FaderDiscriminatorImpl::update_target_stats(const torch::Tensor& h_style) {
  torch::NoGradGuard no_grad;
  const auto x = h_style.detach();
  const auto mean = x.mean(0), var = x.var(0, /*unbiased=*/false);
  // The first batch sets them; then an exponential average over about the last 50 batches, so the
  // scale follows the style encoder as it trains.
  const double momentum = target_batches.item<double>() == 0 ? 1.0 : 0.02;
  target_mean.mul_(1 - momentum).add_(mean, momentum);
  target_var.mul_(1 - momentum).add_(var, momentum);
  target_batches.add_(1);
}

torch::Tensor FaderDiscriminatorImpl::standardise(const torch::Tensor& h_style) const {
  return (h_style.detach() - target_mean) / (target_var + 1e-6).sqrt();
}

ZsmstmImpl::ZsmstmImpl(const ModelConfig& c, StyleModalities m) {
  speech = register_module("speech", SpeechEncoder(c));
  content_encoder = register_module("content_encoder", ContentEncoder(c));
  style_encoder = register_module("style_encoder", StyleEncoder(c, m));
  generator = register_module("generator", Generator(c));
}

torch::Tensor ZsmstmImpl::content(const torch::Tensor& text, const torch::Tensor& mel) {
  return content_encoder->forward(speech->forward(mel).first, text);
}

torch::Tensor ZsmstmImpl::style(const torch::Tensor& text, const torch::Tensor& mel, const torch::Tensor& pose) {
  torch::Tensor cls;
  if (style_encoder->modalities.speech) cls = speech->cls_vector(mel);
  return style_encoder->forward(pose, cls, text);
}

ZsmstmImpl::Output ZsmstmImpl::forward(const torch::Tensor& text, const torch::Tensor& mel, const torch::Tensor& style_text,
                                       const torch::Tensor& style_mel, const torch::Tensor& style_pose) {
  Output o;
  o.h_content = content(text, mel);
  o.h_style = style(style_text, style_mel, style_pose);
  o.poses = generator->forward(o.h_content, o.h_style);
  return o;
}

}  // namespace zsm

#include "core/error.h"

namespace zsm {

void load_module_strict(torch::nn::Module& module, torch::serialize::InputArchive& archive, const std::string& path) {
  std::vector<std::pair<std::string, std::vector<std::int64_t>>> expected;
  for (const auto& p : module.named_parameters()) expected.emplace_back(p.key(), p.value().sizes().vec());
  for (const auto& b : module.named_buffers()) expected.emplace_back(b.key(), b.value().sizes().vec());
  try {
    module.load(archive);
  } catch (const c10::Error& e) {
    throw InputError(path, std::string("checkpoint weights do not fit its config: ") + e.what_without_backtrace());
  }
  std::size_t k = 0;
  auto check = [&](const std::string& name, const torch::Tensor& t) {
    const auto& [want_name, want] = expected[k++];
    if (name != want_name || t.sizes().vec() != want)
      throw InputError(path, "checkpoint weights do not fit its config: " + name + " has shape " + c10::str(t.sizes()) +
                                 ", the config gives " + c10::str(c10::IntArrayRef(want)));
  };
  for (const auto& p : module.named_parameters()) check(p.key(), p.value());
  for (const auto& b : module.named_buffers()) check(b.key(), b.value());
}

}  // namespace zsm
