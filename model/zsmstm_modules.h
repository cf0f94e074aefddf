#pragma once
// INTERNAL (includes torch): the ZS-MSTM modules, one TORCH_MODULE each (docs/model-spec.md).
// Only model/*.cpp include this header. Tensors are batch-first (B, S, width) at every module
// boundary; libtorch 1.13's transformer layers are sequence-first inside.
#include <torch/torch.h>

#include <array>

#include "model/model_config.h"
#include "model/style_modalities.h"

namespace zsm {

// E_speech: per-frame mel windows -> patches (mel_window_frames x speech_freq_patch) -> Linear
// -> + positional embedding -> [CLS] prepended -> transformer encoder. Returns per-frame vectors
// (mean of the frame's patch tokens) and the [CLS] vector.
struct SpeechEncoderImpl : torch::nn::Module {
  explicit SpeechEncoderImpl(const ModelConfig& config);
  // mel (B, S, window * bins) -> {(B, S, speech_dim), (B, speech_dim)}
  std::pair<torch::Tensor, torch::Tensor> forward(const torch::Tensor& mel);
  // forward(mel).second, the [CLS] vector alone, as the style path reads it: the last layer runs
  // for the [CLS] query only (its keys and values are still every token), which leaves out that
  // layer's feed-forward and output projection for the other tokens: a third of the call's time
  // with the `cpu` config's two layers (forward and backward 30 ms against 46). The same function
  // (tested against forward).
  torch::Tensor cls_vector(const torch::Tensor& mel);
  // The encoder's input: [CLS] then the patch tokens, each + its position, sequence-first.
  torch::Tensor tokens(const torch::Tensor& mel);

  int frames, window, bins, freq_patch, patches;
  torch::nn::Linear patch_embed{nullptr};
  torch::Tensor position, cls;
  torch::nn::TransformerEncoder encoder{nullptr};
};
TORCH_MODULE(SpeechEncoder);

// E_content: concat(speech_t, text_t) -> multi-head self-attention (residual + layer norm).
struct ContentEncoderImpl : torch::nn::Module {
  explicit ContentEncoderImpl(const ModelConfig& config);
  // speech (B, S, speech_dim), text (B, S, text_dim) -> h_content (B, S, d_att)
  torch::Tensor forward(const torch::Tensor& speech, const torch::Tensor& text);

  torch::nn::Linear text_proj{nullptr};  // absent (identity) when text_proj_dim == 0
  torch::nn::MultiheadAttention attention{nullptr};
  torch::nn::LayerNorm norm{nullptr};
};
TORCH_MODULE(ContentEncoder);

// E_style: pose -> LSTM -> last hidden state; with the speech [CLS] and pooled text, three tokens
// -> multi-head self-attention -> mean of the used tokens -> concat the pose vector again, and
// with style_pose_statistics the pose's per-column mean, standard deviation and mean absolute
// frame difference over the segment (zeros when the ablation leaves pose out).
struct StyleEncoderImpl : torch::nn::Module {
  StyleEncoderImpl(const ModelConfig& config, StyleModalities modalities);
  // pose (B, S, 2J), speech_cls (B, speech_dim), text (B, S, text_dim) -> h_style (B, style_dim)
  torch::Tensor forward(const torch::Tensor& pose, const torch::Tensor& speech_cls, const torch::Tensor& text);

  StyleModalities modalities;
  int hidden, statistics_dim;
  torch::nn::LSTM lstm{nullptr};
  torch::nn::Linear text_proj{nullptr}, pose_token{nullptr}, speech_token{nullptr}, text_token{nullptr};
  torch::nn::MultiheadAttention attention{nullptr};
};
TORCH_MODULE(StyleEncoder);

// G: concat(h_content[t], h_style) -> Dense(d_model) -> + positional embedding -> transformer
// decoder whose self- and cross-attention are both causal (output t sees inputs 0..t only) ->
// Linear -> `output_smoothing` passes of a [1 2 1] / 4 filter over frames (each pass lets output t
// see input t + 1) -> pose (+ the style's mean pose, from h_style, with style_pose_statistics). Training and
// inference run the same non-autoregressive pass (our reading: no pose feedback, so no exposure
// bias; see README).
struct GeneratorImpl : torch::nn::Module {
  explicit GeneratorImpl(const ModelConfig& config);
  // h_content (B, S, d_att), h_style (B, style_dim) -> poses (B, S, 2J)
  torch::Tensor forward(const torch::Tensor& h_content, const torch::Tensor& h_style);

  int mean_pose_at = -1;  // ModelConfig::style_statistics_offset() with style_pose_statistics, else -1
  int smoothing_passes = 0;  // ModelConfig::output_smoothing
  torch::nn::Linear dense{nullptr}, out{nullptr};
  torch::Tensor position, causal_mask;
  torch::nn::TransformerDecoder decoder{nullptr};
};
TORCH_MODULE(Generator);

// Dis: MLP regressing h_style from h_content pooled over time.
struct FaderDiscriminatorImpl : torch::nn::Module {
  explicit FaderDiscriminatorImpl(const ModelConfig& config);
  torch::Tensor forward(const torch::Tensor& h_content_pooled);
  // Running per-dimension mean and variance of its target h_style (the "confusion" fader regresses
  // the target standardised by them); buffers, so a checkpoint resumes them exactly.
  void update_target_stats(const torch::Tensor& h_style);
  torch::Tensor standardise(const torch::Tensor& h_style) const;
  // "linear" fader: a ridge regression from (batch-standardised) pooled h_content to the
  // standardised target, fitted in closed form to running second moments of the recent batches.
  void update_linear_moments(const torch::Tensor& x, const torch::Tensor& y);
  torch::Tensor linear_weights(double ridge) const;
  torch::nn::Sequential mlp{nullptr};
  torch::Tensor target_mean, target_var, target_batches, xtx, xty;
};
TORCH_MODULE(FaderDiscriminator);

// The whole generator side (everything but Dis), so that it saves and loads as one module.
struct ZsmstmImpl : torch::nn::Module {
  ZsmstmImpl(const ModelConfig& config, StyleModalities modalities);

  struct Output {
    torch::Tensor poses, h_content, h_style;
  };
  // Content from (text, mel) of the source segment; style from (text, mel, pose) of the target's.
  Output forward(const torch::Tensor& text, const torch::Tensor& mel, const torch::Tensor& style_text,
                 const torch::Tensor& style_mel, const torch::Tensor& style_pose);
  torch::Tensor content(const torch::Tensor& text, const torch::Tensor& mel);
  torch::Tensor style(const torch::Tensor& text, const torch::Tensor& mel, const torch::Tensor& pose);

  SpeechEncoder speech{nullptr};
  ContentEncoder content_encoder{nullptr};
  StyleEncoder style_encoder{nullptr};
  Generator generator{nullptr};
};
TORCH_MODULE(Zsmstm);

}  // namespace zsm

namespace zsm {
// Module::load replaces tensors whatever their shape; this loads and then checks every parameter
// and buffer kept the shape the config gave it. InputError naming `path` otherwise.
void load_module_strict(torch::nn::Module& module, torch::serialize::InputArchive& archive, const std::string& path);
}  // namespace zsm
